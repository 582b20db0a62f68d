// Derived built-in state (GLSL 1.10 §7.5): inverse, transpose and inverse-transpose matrices
// and gl_NormalScale, under a non-uniform scale. Colour = the eye normal computed three ways.
varying vec3 n1;
varying vec3 n2;
varying vec3 p_back;
void main() {
    n1 = (gl_ModelViewMatrixInverseTranspose * vec4(gl_Normal, 0.0)).xyz;
    n2 = gl_NormalScale * (vec4(gl_Normal, 0.0) * gl_ModelViewMatrixInverse).xyz;
    vec4 clip = gl_ProjectionMatrix * gl_ModelViewMatrix * gl_Vertex;
    // Back to object space through the inverses: equals gl_Vertex.
    p_back = (gl_ModelViewMatrixInverse * (gl_ProjectionMatrixInverse * clip)).xyz;
    gl_Position = gl_ModelViewProjectionMatrixTranspose[0] * 0.0
        + gl_ModelViewProjectionMatrix * gl_Vertex;
}
