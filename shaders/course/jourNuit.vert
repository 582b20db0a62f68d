varying vec2 texCoord;
varying vec3 normal;
varying vec3 L;

void main() {
    texCoord=gl_MultiTexCoord0.st;

    // Source supposée directionnelle ici :
    L=gl_LightSource[0].position.xyz; // déjà exprimé dans le repère Eye

    normal=gl_NormalMatrix*gl_Normal;

    gl_Position = gl_ProjectionMatrix*gl_ModelViewMatrix*gl_Vertex;
}
