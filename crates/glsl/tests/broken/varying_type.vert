#version 110

varying vec3 couleur;

void main() {
    couleur=gl_Color.rgb;
    gl_Position=ftransform();
}
