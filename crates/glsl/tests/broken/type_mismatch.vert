#version 110

void main() {
    vec3 position=gl_Vertex;
    gl_Position=gl_ModelViewProjectionMatrix*gl_Vertex;
}
