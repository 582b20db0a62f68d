#version 110

varying vec4 couleur;

void main() {
    gl_FragColor=couleur;
}
