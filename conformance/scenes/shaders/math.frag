// Built-in functions (GLSL 1.10 §8.1-8.3) on a full-screen ramp: sin, exp2, smoothstep, step.
void main() {
    vec2 p = gl_TexCoord[0].st;
    float r = 0.5 + 0.5 * sin(p.x * 12.0);
    float g = exp2(-4.0 * p.y);
    float b = smoothstep(0.3, 0.7, p.x) * step(0.5, p.y);
    gl_FragColor = vec4(r, g, b, 1.0);
}
