#version 110

// Shader complété par vitrail : le cours décrit l'interpolation de Phong (« on prend les
// vecteurs L, V, N interpolés linéairement […] variables L, V, N définies comme varying »)
// sans en donner le listing ; ce vertex shader reprend le calcul de L, V, N du vertex shader
// de la dilatation, sans le déplacement.

varying vec3 N,L,V;

void main() {
    vec4 vertexEye;

    vertexEye=gl_ModelViewMatrix*gl_Vertex;

    V=-vertexEye.xyz/vertexEye.w;
    L=gl_LightSource[0].position.xyz-vertexEye.xyz/vertexEye.w;
    N=gl_NormalMatrix*gl_Normal;

    gl_Position=gl_ProjectionMatrix*vertexEye;
}
