// Derived light state (GLSL 1.10 §7.5): gl_LightSource[0].halfVector for the specular term,
// front or back material products chosen by gl_FrontFacing with the normal flipped for backs.
varying vec3 n_eye;
varying vec3 p_eye;
void main() {
    vec3 n = normalize(n_eye);
    vec3 l = normalize(gl_LightSource[0].position.xyz);
    vec3 h = normalize(gl_LightSource[0].halfVector.xyz);
    vec4 c;
    if (gl_FrontFacing) {
        c = gl_FrontLightModelProduct.sceneColor + gl_FrontLightProduct[0].ambient
            + max(dot(n, l), 0.0) * gl_FrontLightProduct[0].diffuse
            + pow(max(dot(n, h), 0.0), gl_FrontMaterial.shininess) * gl_FrontLightProduct[0].specular;
    } else {
        n = -n;
        c = gl_BackLightModelProduct.sceneColor + gl_BackLightProduct[0].ambient
            + max(dot(n, l), 0.0) * gl_BackLightProduct[0].diffuse
            + pow(max(dot(n, h), 0.0), gl_BackMaterial.shininess) * gl_BackLightProduct[0].specular;
    }
    gl_FragColor = vec4(c.rgb, 1.0);
}
