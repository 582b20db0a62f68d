// Faceted shading: the face normal from dFdx/dFdy of the eye position (GLSL 1.10 §8.8).
varying vec3 n_eye;
varying vec3 p_eye;
void main() {
    vec3 n = normalize(cross(dFdx(p_eye), dFdy(p_eye)));
    float d = abs(n.z);
    gl_FragColor = vec4(vec3(0.9, 0.5, 0.2) * (0.2 + 0.8 * d), 1.0);
}
