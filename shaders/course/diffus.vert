#version 110

varying vec4 couleur;

void main() {
    float intensiteDiffus;

    vec3 N,L;

    N=gl_NormalMatrix*gl_Normal;

    // Source supposée directionnelle ici :
    L=gl_LightSource[0].position.xyz; // déjà exprimé dans le repère Eye

    L=normalize(L);
    N=normalize(N);

    intensiteDiffus=max(dot(N,L),0.0);

    couleur=intensiteDiffus*gl_FrontMaterial.diffuse;

    gl_Position=gl_ProjectionMatrix*gl_ModelViewMatrix*gl_Vertex;
}
