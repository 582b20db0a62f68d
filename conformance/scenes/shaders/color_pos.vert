// Colour and position passed on (GL 2.1 §2.15): the built-in colour varying is the one
// glShadeModel(GL_FLAT) acts on.
void main() {
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
    gl_FrontColor = gl_Color;
}
