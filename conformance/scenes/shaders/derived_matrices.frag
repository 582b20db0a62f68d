varying vec3 n1;
varying vec3 n2;
varying vec3 p_back;
void main() {
    vec3 a = normalize(n1) * 0.5 + 0.5;
    vec3 b = normalize(n2) * 0.5 + 0.5;
    gl_FragColor = vec4(mix(a, b, 0.5) * 0.8 + 0.2 * (p_back * 0.5 + 0.5), 1.0);
}
