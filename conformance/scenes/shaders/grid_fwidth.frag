// Anti-aliased grid lines from screen-space derivatives (GLSL 1.10 §8.8 fwidth).
void main() {
    vec2 g = gl_TexCoord[0].st * 8.0;
    vec2 w = fwidth(g);
    vec2 f = abs(fract(g - 0.5) - 0.5) / w;
    float line = 1.0 - min(min(f.x, f.y), 1.0);
    gl_FragColor = vec4(mix(vec3(0.15, 0.15, 0.2), vec3(1.0, 0.9, 0.3), line), 1.0);
}
