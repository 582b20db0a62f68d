// A user mat4 uniform in the vertex stage (GL 2.1 §2.15.3 glUniformMatrix4fv, column-major).
uniform mat4 model;
varying vec3 n_eye;
varying vec3 p_eye;
void main() {
    vec4 p = model * gl_Vertex;
    n_eye = gl_NormalMatrix * mat3(model[0].xyz, model[1].xyz, model[2].xyz) * gl_Normal;
    p_eye = vec3(gl_ModelViewMatrix * p);
    gl_TexCoord[0] = gl_MultiTexCoord0;
    gl_Position = gl_ModelViewProjectionMatrix * p;
}
