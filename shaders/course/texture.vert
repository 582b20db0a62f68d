varying vec2 coordTex;

void main() {
    coordTex=gl_MultiTexCoord0.st; // accès premier jeu de coordonnees

    gl_Position = gl_ProjectionMatrix*gl_ModelViewMatrix*gl_Vertex;
}
