uniform sampler2D uneTexture; // stock l'unité de texture
// affecter par l'application OpenGL
varying vec2 coordTex;

void main() {
    vec4 couleur;
    couleur=texture2D(uneTexture,coordTex);
    gl_FragColor = couleur;
}
