#version 110

void main() {
    vec4 couleur=vec4(0.0,1.0,0.0,1.0)
    gl_FragColor=couleur;
}
