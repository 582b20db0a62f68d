// texture2D with an explicit LOD bias (GLSL 1.10 §8.7): a coarser level than λ alone picks.
uniform sampler2D tex;
void main() {
    gl_FragColor = texture2D(tex, gl_TexCoord[0].st, 1.5);
}
