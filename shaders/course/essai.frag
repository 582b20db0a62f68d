#version 110

void main() {
    // affectation avec du vert (i.e. vec4 interprété comme (rouge,vert,bleu,alpha)).
    gl_FragColor=vec4(0.0,1.0,0.0,0.0);
}
