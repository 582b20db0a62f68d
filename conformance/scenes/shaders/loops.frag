// Control flow and user functions (GLSL 1.10 §6): a bounded escape-time loop with break,
// an `out` parameter, a function called from a loop.
vec3 palette(float t) {
    return 0.5 + 0.5 * cos(6.28318 * (vec3(0.0, 0.33, 0.67) + t));
}
void step_z(inout vec2 z, vec2 c, out float m) {
    z = vec2(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y) + c;
    m = dot(z, z);
}
void main() {
    vec2 c = (gl_TexCoord[0].st - vec2(0.7, 0.5)) * 2.6;
    vec2 z = vec2(0.0);
    float m = 0.0;
    int n = 0;
    for (int i = 0; i < 48; i++) {
        step_z(z, c, m);
        if (m > 4.0)
            break;
        n++;
    }
    gl_FragColor = n == 48 ? vec4(0.0, 0.0, 0.0, 1.0) : vec4(palette(float(n) / 48.0), 1.0);
}
