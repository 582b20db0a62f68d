// A vertex shader only (the fragment stage stays fixed function): position, colour and
// texcoord 0 passed on, the texcoord scaled so the texture repeats 2x2.
void main() {
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
    gl_FrontColor = gl_Color;
    gl_TexCoord[0] = vec4(2.0 * gl_MultiTexCoord0.xy, 0.0, 1.0);
}
