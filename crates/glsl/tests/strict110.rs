//! GLSL 1.10 rules checked on tokens (piglit's glslparsertest cases): each source here is
//! valid GLSL 4.50 that naga would accept, and GLSL 1.10 rejects at the named place.

use vitrail_glsl::{Options, Severity, SourceUnit, Stage, compile_unit};

fn compile(stage: Stage, text: &str, strict: bool) -> Result<Vec<String>, Vec<(String, u32, u32)>> {
    let u = SourceUnit {
        name: "t".into(),
        text: text.into(),
    };
    let opts = Options {
        strict,
        ..Options::default()
    };
    match compile_unit(stage, &u, &opts) {
        Ok(w) => Ok(w.into_iter().map(|d| d.message).collect()),
        Err(d) => Err(d
            .items
            .into_iter()
            .filter(|d| d.severity == Severity::Error)
            .map(|d| {
                let (l, c) = d.location.map_or((0, 0), |l| (l.line, l.column));
                (d.message, l, c)
            })
            .collect()),
    }
}

/// The first error is at `line:col` and its message contains `needle`.
fn rejects(stage: Stage, text: &str, needle: &str, line: u32, col: u32) {
    let e = compile(stage, text, true).expect_err(text);
    assert!(
        e.iter()
            .any(|(m, l, c)| m.contains(needle) && (*l, *c) == (line, col)),
        "{text}: {e:?}"
    );
}

#[test]
fn attribute_arrays_and_initialised_varyings_are_errors() {
    rejects(
        Stage::Vertex,
        "attribute vec4 i[10];\nvoid main() { gl_Position = vec4(1.0); }\n",
        "cannot be an array",
        1,
        16,
    );
    rejects(
        Stage::Fragment,
        "varying vec4 v = gl_TexCoord[0];\nvoid main() { }\n",
        "cannot have an initialiser",
        1,
        14,
    );
}

#[test]
fn gl_names_are_reserved_for_locals_and_functions() {
    rejects(
        Stage::Fragment,
        "void main()\n{\n    int gl_int;\n}\n",
        "`gl_int`",
        3,
        9,
    );
    rejects(
        Stage::Vertex,
        "float gl_Vertex(float x) { return x; }\nvoid main() { gl_Position = vec4(gl_Vertex(2.0)); }\n",
        "reserved",
        1,
        7,
    );
    // Using built-ins is fine.
    compile(
        Stage::Vertex,
        "void main() { vec4 p = gl_Vertex; gl_Position = p; }\n",
        true,
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
}

#[test]
fn non_square_matrices_and_matrix_from_matrix_are_glsl_120() {
    rejects(
        Stage::Vertex,
        "void main()\n{\n    mat2x4 m;\n    gl_Position = vec4(0.0);\n}\n",
        "non-square",
        3,
        5,
    );
    let src =
        "uniform mat3 a;\nvoid main() { mat2 m = mat2(a); gl_Position = vec4(m[0], m[1]); }\n";
    rejects(Stage::Vertex, src, "from the matrix `a`", 2, 24);
    // Lenient mode accepts the 1.20 form with a portability warning.
    let w = compile(Stage::Vertex, src, false).unwrap_or_else(|e| panic!("{e:?}"));
    assert!(w.iter().any(|m| m.contains("GLSL 1.20")), "{w:?}");
    // With `#version 120` both are legal.
    compile(
        Stage::Vertex,
        "#version 120\nuniform mat3 a;\nvoid main() { mat2x4 n = mat2x4(1.0); mat2 m = mat2(a); gl_Position = n * m[0]; }\n",
        true,
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
    // Matrices from scalars and vectors stay legal in 1.10.
    compile(
        Stage::Vertex,
        "uniform vec2 c;\nvoid main() { mat2 m = mat2(c, c); gl_Position = vec4(m[0], m[1]); }\n",
        true,
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
}

#[test]
fn function_definition_rules() {
    // No `return` in a non-void function.
    rejects(
        Stage::Vertex,
        "vec4 foo(float x)\n{\n  vec4 v;\n  v.x = x;\n}\nvoid main() { gl_Position = foo(2.0); }\n",
        "no `return`",
        1,
        6,
    );
    // A parameter of a definition without a name.
    rejects(
        Stage::Vertex,
        "float a(float x, float )\n{\n  return x;\n}\nvoid main() { gl_Position = vec4(a(1.0, 2.0)); }\n",
        "has no name",
        1,
        18,
    );
    // A parameter redeclared in the body's outer block (an inner block may hide it).
    rejects(
        Stage::Vertex,
        "void a(float x, float y)\n{\n\tfloat x;\n\tx = y;\n}\nvoid main() { gl_Position = vec4(0.0); }\n",
        "redeclares a parameter",
        3,
        8,
    );
    compile(
        Stage::Vertex,
        "float a(float x) { { float x = 2.0; return x; } }\nvoid main() { gl_Position = vec4(a(1.0)); }\n",
        true,
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
    // Prototype and definition disagree on `const`.
    rejects(
        Stage::Fragment,
        "void f(const in int i);\nvoid main() { int i; f(i); }\nvoid f(in int i) { i = 3; }\n",
        "differ from its prototype",
        3,
        6,
    );
}

#[test]
fn global_struct_and_function_names_clash_but_a_local_struct_does_not() {
    let f = "vec4 foo(vec4 a, vec4 b) { return vec4(dot(a, b)); }\n";
    let clash =
        format!("{f}struct foo {{ float f; }};\nvoid main() {{ gl_Position = gl_Vertex; }}\n");
    rejects(Stage::Vertex, &clash, "name of a structure", 1, 6);
    let local =
        format!("{f}void main() {{ struct foo {{ float f; }}; gl_Position = gl_Vertex; }}\n");
    compile(Stage::Vertex, &local, true).unwrap_or_else(|e| panic!("{e:?}"));
}

#[test]
fn array_length_method_is_glsl_120() {
    rejects(
        Stage::Fragment,
        "void main()\n{\n   float a[5];\n   gl_FragColor = vec4(float(a.length()));\n}\n",
        "`.length()`",
        4,
        32,
    );
}

#[test]
fn const_initialisers_cannot_call_functions_in_110() {
    rejects(
        Stage::Fragment,
        "#version 110\nvoid main() {\n   const float one = abs(-1.0);\n}\n",
        "calls `abs`",
        3,
        22,
    );
    // Constructors of literals are constant expressions.
    compile(
        Stage::Fragment,
        "void main() { const vec4 c = vec4(1.0, 0.0, 0.0, 1.0); gl_FragColor = c; }\n",
        true,
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
}

#[test]
fn arrays_of_arrays_out_arrays_and_void_operands_are_errors() {
    rejects(
        Stage::Fragment,
        "void main()\n{\n    int array[2][2];\n}\n",
        "array of arrays",
        3,
        9,
    );
    rejects(
        Stage::Vertex,
        "#version 110\nvoid f(out float x[2])\n{\n}\nvoid main() { gl_Position = vec4(0.0); }\n",
        "`out` or `inout` parameter",
        2,
        8,
    );
    rejects(
        Stage::Vertex,
        "void f(void)\n{}\nvoid main()\n{\n    +f();\n    gl_Position = vec4(0.0);\n}\n",
        "void result of `f`",
        5,
        5,
    );
    // Indexing a matrix array twice is fine.
    compile(
        Stage::Vertex,
        "uniform mat2 m[2];\nvoid main() { gl_Position = vec4(m[1][0][1]); }\n",
        true,
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
}

#[test]
fn disabled_texture_rectangle_extension_rejects_its_samplers() {
    rejects(
        Stage::Fragment,
        "#extension GL_ARB_texture_rectangle: disable\nuniform sampler2DRect s;\nvoid main() { gl_FragColor = vec4(1.0); }\n",
        "GL_ARB_texture_rectangle",
        2,
        9,
    );
}

#[test]
fn qualified_return_types_are_errors() {
    rejects(
        Stage::Fragment,
        "const float one()\n{\n   return 1.0;\n}\nvoid main() { gl_FragColor = vec4(one()); }\n",
        "return type cannot be qualified with `const`",
        1,
        1,
    );
}

#[test]
fn arrays_without_a_size_take_only_constant_indices() {
    rejects(
        Stage::Vertex,
        "uniform int n;\nvoid main()\n{\n\tgl_TexCoord[n] = vec4(0.5);\n\tgl_Position = vec4(0.0);\n}\n",
        "no declared size",
        4,
        2,
    );
    rejects(
        Stage::Vertex,
        "uniform int i;\nvarying vec4 color;\nvoid main()\n{\n\tfloat a[];\n\ta[1] = 1.0;\n\tcolor = vec4(a[i]);\n\tgl_Position = vec4(0.0);\n}\n",
        "`a` has no declared size",
        7,
        15,
    );
    // Redeclared with a size, gl_TexCoord takes any index; constant indices are always fine.
    compile(
        Stage::Vertex,
        "uniform int n;\nvarying vec4 gl_TexCoord[4];\nvoid main() { gl_TexCoord[n] = vec4(0.5); gl_TexCoord[1 + 1] = vec4(1.0); gl_Position = vec4(0.0); }\n",
        true,
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
}

#[test]
fn non_square_matrix_names_are_identifiers_in_110() {
    compile(
        Stage::Fragment,
        "void main()\n{\n\tfloat mat4x2 = 1.0;\n\tgl_FragColor = vec4(0.0, mat4x2, 0.0, 0.0);\n}\n",
        true,
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
}
