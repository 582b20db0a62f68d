#version 110

varying vec4 couleur;

void main() {
    couleur=gl_Color; // gl_Color est alimenté par le buffer d'attribut GL_COLOR_ARRAY
    gl_Position=gl_ProjectionMatrix*gl_ModelViewMatrix*gl_Vertex;
}
