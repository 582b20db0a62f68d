// Front faces orange, back faces blue (gl_FrontFacing, GLSL 1.10 §7.2).
varying vec3 n_eye;
varying vec3 p_eye;
void main() {
    float d = abs(normalize(n_eye).z);
    vec3 c = gl_FrontFacing ? vec3(1.0, 0.5, 0.1) : vec3(0.2, 0.4, 1.0);
    gl_FragColor = vec4(c * (0.3 + 0.7 * d), 1.0);
}
