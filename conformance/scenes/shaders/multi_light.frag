// Blinn-Phong from gl_LightSource[0..2]: point lights with attenuation and spots
// (GL 2.1 §2.14.1 equations, evaluated per pixel).
varying vec3 n_eye;
varying vec3 p_eye;
void main() {
    vec3 n = normalize(n_eye);
    vec3 v = normalize(-p_eye);
    vec4 c = gl_FrontLightModelProduct.sceneColor;
    for (int i = 0; i < 3; i++) {
        vec3 d = gl_LightSource[i].position.xyz - p_eye * gl_LightSource[i].position.w;
        float dist = length(d);
        vec3 l = d / dist;
        float att = 1.0;
        if (gl_LightSource[i].position.w != 0.0) {
            att = 1.0 / (gl_LightSource[i].constantAttenuation
                + gl_LightSource[i].linearAttenuation * dist
                + gl_LightSource[i].quadraticAttenuation * dist * dist);
        }
        if (gl_LightSource[i].spotCutoff <= 90.0) {
            float s = dot(-l, normalize(gl_LightSource[i].spotDirection));
            att *= s >= gl_LightSource[i].spotCosCutoff
                ? pow(max(s, 0.0), gl_LightSource[i].spotExponent) : 0.0;
        }
        float ndl = max(dot(n, l), 0.0);
        vec3 h = normalize(l + v);
        float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), gl_FrontMaterial.shininess) : 0.0;
        c += att * (gl_FrontLightProduct[i].ambient
            + ndl * gl_FrontLightProduct[i].diffuse
            + spec * gl_FrontLightProduct[i].specular);
    }
    gl_FragColor = vec4(c.rgb, 1.0);
}
