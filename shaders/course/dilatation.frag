#version 110

// Étage fragment complété par vitrail : le cours ne donne que le vertex shader de la
// dilatation ; celui-ci reprend simplement la couleur diffuse interpolée (même style que
// l'exemple d'interpolation des couleurs). N, L et V sont déclarés comme dans le vertex.

varying vec4 couleurDiffus;
varying vec3 N,L,V;

void main() {
    gl_FragColor=couleurDiffus;
}
