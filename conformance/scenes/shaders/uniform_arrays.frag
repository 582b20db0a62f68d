// Uniform arrays and a mat3 uniform: a palette indexed by texcoord bands, recoloured.
uniform vec3 palette[4];
uniform mat3 recolor;
uniform int bands;
void main() {
    int k = int(floor(gl_TexCoord[0].s * float(bands)));
    vec3 c = palette[0];
    if (k == 1) c = palette[1];
    if (k == 2) c = palette[2];
    if (k >= 3) c = palette[3];
    gl_FragColor = vec4(recolor * c * (0.5 + 0.5 * gl_TexCoord[0].t), 1.0);
}
