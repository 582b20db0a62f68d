// Linear fog by eye distance from gl_Fog-free uniforms (GL 2.1 §3.10 equation, by shader).
uniform float fog_start;
uniform float fog_end;
uniform vec3 fog_color;
varying vec3 n_eye;
varying vec3 p_eye;
void main() {
    float d = max(dot(normalize(n_eye), normalize(-p_eye)), 0.0);
    vec3 c = vec3(0.9, 0.3, 0.3) * (0.2 + 0.8 * d);
    float f = clamp((fog_end - length(p_eye)) / (fog_end - fog_start), 0.0, 1.0);
    gl_FragColor = vec4(mix(fog_color, c, f), 1.0);
}
