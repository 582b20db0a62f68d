// gl_FragData[0] instead of gl_FragColor (GLSL 1.10 §7.2; draw buffer 0).
void main() {
    gl_FragData[0] = vec4(gl_TexCoord[0].st, 0.5, 1.0);
}
