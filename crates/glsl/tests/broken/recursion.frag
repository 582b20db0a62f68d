#version 110

float fact(float n) {
    if (n <= 1.0) return 1.0;
    return n*fact(n-1.0);
}

void main() {
    gl_FragColor=vec4(fact(3.0));
}
