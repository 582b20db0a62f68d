// gl_FragDepth (GLSL 1.10 §7.2) from window x: one object's depth rises left to right, the
// other's falls (`rising`), so the depth test makes them swap in the middle.
uniform bool rising;
uniform vec3 tint;
void main() {
    float t = gl_FragCoord.x / 128.0;
    gl_FragDepth = rising ? t : 1.0 - t;
    gl_FragColor = vec4(tint * (0.5 + 0.5 * gl_FragCoord.y / 128.0), 1.0);
}
