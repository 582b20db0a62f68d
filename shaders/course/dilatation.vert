#version 110

uniform float facteur;

varying vec4 couleurDiffus;
varying vec3 N,L,V;

void main() {
    float intensite;
    vec4 vertexLocal;
    vec4 vertexEye;

    // déplacement du sommet
    vertexLocal=facteur*vec4(gl_Normal,0)+gl_Vertex;

    // transformation & lighting
    vertexEye=gl_ModelViewMatrix*vertexLocal;

    V=vec3(-gl_ModelViewMatrix*gl_Vertex);
    L=gl_LightSource[0].position.xyz-vertexEye.xyz/vertexEye.w;
    N=gl_NormalMatrix*gl_Normal;

    L=normalize(L);
    V=normalize(V);
    N=normalize(N);

    intensite=dot(N,L);

    couleurDiffus=gl_FrontMaterial.diffuse*intensite;

    gl_Position=gl_ProjectionMatrix*vertexEye;
}
