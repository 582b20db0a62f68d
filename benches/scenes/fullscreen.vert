#version 110

// The square mesh is already in clip space (camera projection = "identity").
varying vec2 uv;

void main() {
    uv = gl_MultiTexCoord0.st;
    gl_Position = gl_Vertex;
}
