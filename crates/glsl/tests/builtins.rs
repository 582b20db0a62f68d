//! Every GLSL 1.10 built-in (§7 variables and state, §8 legacy functions) is declared by the
//! prelude and reaches naga validation.

use vitrail_glsl::{Options, SourceUnit, link_program};

const VS: &str = r#"
uniform sampler1D s1; uniform sampler2D s2; uniform sampler3D s3; uniform samplerCube sc;
uniform sampler1DShadow z1; uniform sampler2DShadow z2;
void main() {
    vec4 p = ftransform();
    p += gl_ModelViewMatrix * gl_Vertex + gl_ProjectionMatrix * gl_Vertex + gl_ModelViewProjectionMatrix * gl_Vertex;
    p += gl_TextureMatrix[1] * gl_MultiTexCoord0 + gl_ModelViewMatrixInverse[0] + gl_ProjectionMatrixInverse[0]
       + gl_ModelViewProjectionMatrixInverse[0] + gl_TextureMatrixInverse[0][0] + gl_ModelViewMatrixTranspose[0]
       + gl_ProjectionMatrixTranspose[0] + gl_ModelViewProjectionMatrixTranspose[0] + gl_TextureMatrixTranspose[0][0]
       + gl_ModelViewMatrixInverseTranspose[0] + gl_ProjectionMatrixInverseTranspose[0]
       + gl_ModelViewProjectionMatrixInverseTranspose[0] + gl_TextureMatrixInverseTranspose[0][0];
    vec3 n = gl_NormalMatrix * gl_Normal * gl_NormalScale;
    float f = gl_DepthRange.near + gl_DepthRange.far + gl_DepthRange.diff + gl_Point.size + gl_Point.sizeMin
        + gl_Point.sizeMax + gl_Point.fadeThresholdSize + gl_Point.distanceConstantAttenuation
        + gl_Point.distanceLinearAttenuation + gl_Point.distanceQuadraticAttenuation + gl_FogCoord;
    p += gl_ClipPlane[0] + gl_FrontMaterial.emission + gl_BackMaterial.ambient + gl_FrontMaterial.shininess;
    p += gl_LightSource[gl_MaxLights - 1].halfVector + vec4(gl_LightSource[0].spotDirection, gl_LightSource[0].spotCosCutoff);
    p += gl_LightModel.ambient + gl_FrontLightModelProduct.sceneColor + gl_BackLightModelProduct.sceneColor;
    p += gl_FrontLightProduct[0].diffuse + gl_BackLightProduct[0].specular + gl_TextureEnvColor[0];
    p += gl_EyePlaneS[0] + gl_EyePlaneT[0] + gl_EyePlaneR[0] + gl_EyePlaneQ[0];
    p += gl_ObjectPlaneS[0] + gl_ObjectPlaneT[0] + gl_ObjectPlaneR[0] + gl_ObjectPlaneQ[0];
    p += gl_Fog.color * (gl_Fog.density + gl_Fog.start + gl_Fog.end + gl_Fog.scale);
    p += gl_Color + gl_SecondaryColor + gl_MultiTexCoord1 + gl_MultiTexCoord2 + gl_MultiTexCoord3
       + gl_MultiTexCoord4 + gl_MultiTexCoord5 + gl_MultiTexCoord6 + gl_MultiTexCoord7;
    p += texture1DLod(s1, 0.5, 0.0) + texture1DProjLod(s1, vec2(0.5, 1.0), 0.0) + texture2DLod(s2, vec2(0.5), 0.0)
       + texture2DProjLod(s2, vec4(0.5), 0.0) + texture3DLod(s3, vec3(0.5), 0.0) + textureCubeLod(sc, vec3(1.0), 0.0)
       + shadow1DLod(z1, vec3(0.5), 0.0) + shadow2DProjLod(z2, vec4(0.5), 0.0) + texture2D(s2, vec2(0.5));
    int k = gl_MaxClipPlanes + gl_MaxTextureUnits + gl_MaxTextureCoords + gl_MaxVertexAttribs
        + gl_MaxVertexUniformComponents + gl_MaxVaryingFloats + gl_MaxVertexTextureImageUnits
        + gl_MaxCombinedTextureImageUnits + gl_MaxTextureImageUnits + gl_MaxFragmentUniformComponents + gl_MaxDrawBuffers;
    gl_FrontColor = p; gl_BackColor = p; gl_FrontSecondaryColor = p; gl_BackSecondaryColor = p;
    gl_TexCoord[0] = p; gl_FogFragCoord = f + float(k) + n.x; gl_ClipVertex = p; gl_PointSize = 1.0;
    gl_Position = p + noise4(p) + vec4(noise1(f), noise2(f), noise3(f).x);
}
"#;

const FS: &str = r#"
uniform sampler1D s1; uniform sampler2D s2; uniform sampler3D s3; uniform samplerCube sc;
uniform sampler1DShadow z1; uniform sampler2DShadow z2;
void main() {
    vec4 c = gl_Color + gl_SecondaryColor + gl_TexCoord[7] + vec4(gl_FogFragCoord) + gl_FragCoord;
    c += texture1D(s1, 0.5) + texture1D(s1, 0.5, 1.0) + texture1DProj(s1, vec2(0.5, 1.0)) + texture1DProj(s1, vec4(0.5), 1.0);
    c += texture2D(s2, vec2(0.5), 1.0) + texture2DProj(s2, vec3(0.5)) + texture2DProj(s2, vec4(0.5), 1.0);
    c += texture3D(s3, vec3(0.5)) + texture3D(s3, vec3(0.5), 1.0) + texture3DProj(s3, vec4(0.5));
    c += textureCube(sc, vec3(1.0)) + textureCube(sc, vec3(1.0), 1.0);
    c += shadow1D(z1, vec3(0.5)) + shadow1D(z1, vec3(0.5), 1.0) + shadow1DProj(z1, vec4(0.5));
    c += shadow2D(z2, vec3(0.5)) + shadow2DProj(z2, vec4(0.5), 1.0);
    mat2 m = matrixCompMult(mat2(1.0), mat2(2.0));
    mat3 m3 = matrixCompMult(mat3(1.0), mat3(2.0));
    mat4 m4 = matrixCompMult(mat4(1.0), mat4(2.0));
    c += vec4(m[0], m3[1].xy) + m4[2];
    if (gl_FrontFacing) c *= 0.5;
    gl_FragData[1] = c;
    gl_FragDepth = c.x;
}
"#;

#[test]
fn every_builtin_reaches_naga() {
    let v = SourceUnit {
        name: "all.vert".into(),
        text: VS.into(),
    };
    let f = SourceUnit {
        name: "all.frag".into(),
        text: FS.into(),
    };
    let p = link_program(&[v], &[f], &Options::default()).unwrap_or_else(|d| panic!("{d}"));
    let t = &p.interface;
    // Sampler kinds come from the GLSL type, not from naga's image type.
    let kinds: Vec<String> = t
        .uniforms
        .iter()
        .map(|u| format!("{}:{}", u.name, u.ty.glsl_name()))
        .collect();
    assert_eq!(
        kinds,
        vec![
            "s1:sampler1D",
            "s2:sampler2D",
            "s3:sampler3D",
            "sc:samplerCube",
            "z1:sampler1DShadow",
            "z2:sampler2DShadow"
        ]
    );
    let builtin_attrs = t.attributes.iter().filter(|a| a.builtin).count();
    assert_eq!(builtin_attrs, 13, "{:?}", t.attributes);
    let written: Vec<&str> = t
        .varyings
        .iter()
        .filter(|v| v.builtin && v.written_by_vertex)
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        written,
        vec![
            "gl_FrontColor",
            "gl_BackColor",
            "gl_FrontSecondaryColor",
            "gl_BackSecondaryColor",
            "gl_FogFragCoord",
            "gl_ClipVertex",
            "gl_TexCoord"
        ]
    );
}
