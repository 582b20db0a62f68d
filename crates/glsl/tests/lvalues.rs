//! Swizzled and matrix-column l-values (GLSL 1.10 §5.5, §5.8) reach naga in forms it can
//! store through, and `?:` statements with void operands (§5.9) become `if`s; the expected
//! texts are written by hand.

use vitrail_glsl::{Options, SourceUnit, Stage, compile_stage};

fn lowered(stage: Stage, text: &str) -> String {
    let u = SourceUnit {
        name: "t".into(),
        text: text.into(),
    };
    let opts = Options {
        strict: true,
        ..Options::default()
    };
    let (m, _) = compile_stage(stage, &[u], &opts).unwrap_or_else(|d| panic!("{text}\n{d}"));
    // The user's part (the prelude is on line 1 before `prelude_len`).
    m.lowered[m.prelude_len..].replace(' ', "")
}

#[test]
fn swizzle_of_a_swizzle_is_composed() {
    // .xy.x is x; .zyx.yx is (y of zyx = y, x of zyx = z) = yz.
    let l = lowered(
        Stage::Vertex,
        "void main() { vec4 c = vec4(0.1); c.xy.x = 1.0; c.zyx.yx = vec2(2.0); gl_Position = c; }\n",
    );
    assert!(l.contains("c.x=1.0"), "{l}");
    assert!(l.contains("c.yz=vec2(2.0)"), "{l}");
}

#[test]
fn indexed_swizzle_becomes_a_component_or_a_table_lookup() {
    let l = lowered(
        Stage::Fragment,
        "uniform int zero;\nvoid main() { gl_FragColor = vec4(1.0); gl_FragColor.wzyx[2] = 1.0; gl_FragColor.wzyx[zero + 3] = 0.0; }\n",
    );
    // wzyx[2] is y; wzyx[e] is component (3, 2, 1, 0)[e].
    assert!(l.contains("gl_FragColor.y=1.0"), "{l}");
    assert!(
        l.contains("gl_FragColor[int[4](3,2,1,0)[zero+3]]=0.0"),
        "{l}"
    );
}

#[test]
fn matrix_column_component_is_indexed() {
    let l = lowered(
        Stage::Vertex,
        "uniform mat2 m[2];\nvoid main() { mat2 a = m[0]; a[0].x = 0.0; a[1].y = a[0].x; gl_Position = vec4(a[0], a[1]); }\n",
    );
    assert!(l.contains("a[0][0]=0.0"), "{l}");
    assert!(l.contains("a[1][1]=a[0][0]"), "{l}");
}

#[test]
fn struct_members_named_like_swizzles_are_left_alone() {
    let l = lowered(
        Stage::Vertex,
        "struct S { vec4 xy; };\nvoid main() { S s; s.xy = vec4(1.0); s.xy.x = 2.0; gl_Position = s.xy; }\n",
    );
    assert!(l.contains("s.xy.x=2.0"), "{l}");
}

#[test]
fn void_ternary_statement_becomes_an_if() {
    let l = lowered(
        Stage::Fragment,
        "uniform float f;\nvoid good(void) { gl_FragColor = vec4(0.0, 1.0, 0.0, 1.0); }\n\
         void bad(void) { gl_FragColor = vec4(1.0); }\nvoid main() { f > 0.5 ? good() : bad(); }\n",
    );
    assert!(l.contains("if(f>0.5){good();}else{bad();}"), "{l}");
    // A `?:` value in an assignment is left to naga.
    let l = lowered(
        Stage::Fragment,
        "uniform float f;\nvoid main() { float x = 0.0; x = f > 0.5 ? 1.0 : 0.5; gl_FragColor = vec4(x); }\n",
    );
    assert!(l.contains("x=f>0.5?1.0:0.5;"), "{l}");
}
