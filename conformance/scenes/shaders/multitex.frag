// Two units combined: base × 0.6 + detail × 0.4 (GL 2.1 §3.8.16 multitexture, by shader).
uniform sampler2D base;
uniform sampler2D detail;
void main() {
    vec4 a = texture2D(base, gl_TexCoord[0].st);
    vec4 b = texture2D(detail, gl_TexCoord[0].st * 4.0);
    gl_FragColor = mix(a, b, 0.4);
}
