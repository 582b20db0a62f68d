// Vertex colours pushed out of [0, 1]: GL 2.1 §2.14.6 clamps gl_FrontColor per vertex before
// interpolation, so the gradients stop short of the corners' overshoot.
void main() {
    gl_FrontColor = gl_Color * 3.0 - 1.0;
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
