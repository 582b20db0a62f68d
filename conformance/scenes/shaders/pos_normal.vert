// Eye-space position and normal for per-pixel lighting (GLSL 1.10 §7.5 built-in uniforms).
varying vec3 n_eye;
varying vec3 p_eye;
void main() {
    n_eye = gl_NormalMatrix * gl_Normal;
    p_eye = vec3(gl_ModelViewMatrix * gl_Vertex);
    gl_TexCoord[0] = gl_MultiTexCoord0;
    gl_Position = ftransform();
}
