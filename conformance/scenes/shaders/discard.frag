// Holes: discard (GLSL 1.10 §6.4) where a 6x6 cell pattern of the texcoords is odd.
varying vec3 n_eye;
varying vec3 p_eye;
void main() {
    vec2 cell = floor(gl_TexCoord[0].st * 6.0);
    if (mod(cell.x + cell.y, 2.0) > 0.5)
        discard;
    float d = max(dot(normalize(n_eye), vec3(0.0, 0.0, 1.0)), 0.0);
    gl_FragColor = vec4(vec3(0.2, 0.6, 0.9) * (0.3 + 0.7 * d), 1.0);
}
