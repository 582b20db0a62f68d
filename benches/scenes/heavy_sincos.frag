#version 110

// 64 dependent iterations of sin and cos: transcendental throughput per pixel.
varying vec2 uv;

void main() {
    vec2 p = uv * 6.0;
    float a = 0.0;
    for (int i = 0; i < 64; i++) {
        a += sin(p.x + a) * cos(p.y - a);
        p = p.yx * 1.01;
    }
    gl_FragColor = vec4(0.5 + 0.5 * sin(a), 0.5 + 0.5 * cos(a), 0.5, 1.0);
}
