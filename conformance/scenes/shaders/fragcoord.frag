// Window-space stripes and a ramp from gl_FragCoord (GLSL 1.10 §7.2); centres at .5.
void main() {
    float stripe = mod(floor(gl_FragCoord.x / 8.0) + floor(gl_FragCoord.y / 8.0), 2.0);
    gl_FragColor = vec4(gl_FragCoord.x / 128.0, gl_FragCoord.y / 128.0, stripe, 1.0);
}
