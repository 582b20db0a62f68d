// One spot light evaluated per vertex (Gouraud), GL 2.1 §2.14.1: diffuse × spot factor.
void main() {
    vec3 n = normalize(gl_NormalMatrix * gl_Normal);
    vec3 p = vec3(gl_ModelViewMatrix * gl_Vertex);
    vec3 l = normalize(gl_LightSource[0].position.xyz - p);
    float s = dot(-l, normalize(gl_LightSource[0].spotDirection));
    float spot = s >= gl_LightSource[0].spotCosCutoff
        ? pow(max(s, 0.0), gl_LightSource[0].spotExponent) : 0.0;
    gl_FrontColor = gl_FrontLightModelProduct.sceneColor
        + spot * max(dot(n, l), 0.0) * gl_FrontLightProduct[0].diffuse;
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
