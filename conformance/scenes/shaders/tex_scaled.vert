// Texture coordinates stretched to [offset, offset + scale] so wrap modes show (GL 2.1 §3.8.7).
uniform float scale;
uniform float offset;
void main() {
    gl_TexCoord[0] = vec4(gl_MultiTexCoord0.st * scale + offset, 0.0, 1.0);
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
