#version 110

varying vec4 couleur;

vec4 eclairer(vec3 n);

void main() {
    couleur=eclairer(gl_NormalMatrix*gl_Normal);
    gl_Position=ftransform();
}
