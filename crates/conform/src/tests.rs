//! Parser tests on hand-written `.shader_test` fragments; expected models are written out by
//! hand from FORMAT.md, not produced by the parser.

use crate::model::*;
use crate::parse::{parse_command, parse_float, parse_int};
use crate::parse_shader_test;

const SAMPLE: &str = "\
# comment before any section
[require]
GLSL >= 1.10
SIZE 20 20
  GL_MAX_VARYING_COMPONENTS >= 12
depthbuffer
some free text piglit ignores

[vertex shader passthrough]

[fragment shader]
void main() { gl_FragColor = vec4(0.0, 1.0, 0.0, 1.0); }

[vertex data]
vertex/float/3 foo/float/1 # trailing comment
0.0 0.0 0.0    1.0
1 2 3 4

[test]
clear color 0.0 0.0 1.0 0.0

clear
# a comment
draw rect -1 -1 2 2
probe rgb 1 2 0.0 1.0 0.0 9 9
relative probe rgba (0.5, 1.0) (0, 1, 0, 1)
probe rect rgba (0, 4, 4, 4) (0.0, 1.0, 0.0, 1.0)
uniform mat2x2 m 1 2 3 4
uniform ivec2 v 0x10 -010
texture checkerboard 1 0 (8, 8) (0.0, 0.0, 0.0, 0.0) (1.0, 0.0, 0.0, 0.0)
";

#[test]
fn parses_every_section() {
    let t = parse_shader_test(SAMPLE).unwrap();
    let reqs: Vec<(u32, Require)> = t
        .requires
        .iter()
        .map(|r| (r.line, r.item.clone()))
        .collect();
    assert_eq!(
        reqs,
        vec![
            (3, Require::Glsl(110)),
            (
                4,
                Require::Size {
                    width: 20,
                    height: 20
                }
            ),
            (
                5,
                Require::Limit {
                    limit: Limit::MaxVaryingComponents,
                    op: CmpOp::Ge,
                    value: 12
                }
            ),
            (6, Require::DepthBuffer),
        ]
    );
    assert_eq!(t.window_size(), (20, 20));
    assert_eq!(t.shaders.len(), 2);
    assert_eq!(t.shaders[0].kind, ShaderKind::VertexPassthrough);
    assert_eq!(t.shaders[1].kind, ShaderKind::Fragment);
    assert_eq!(t.shaders[1].header_line, 11);
    assert_eq!(
        t.shaders[1].source,
        "void main() { gl_FragColor = vec4(0.0, 1.0, 0.0, 1.0); }\n\n"
    );
    let vd = &t.vertex_data.as_ref().unwrap().item;
    assert_eq!(
        vd.columns[0],
        Column {
            name: "vertex".into(),
            location: None,
            components: 3
        }
    );
    assert_eq!(vd.columns[1].components, 1);
    assert_eq!(
        vd.rows,
        vec![vec![0.0, 0.0, 0.0, 1.0], vec![1.0, 2.0, 3.0, 4.0]]
    );
    let cmds = t.commands.unwrap();
    let lines: Vec<u32> = cmds.iter().map(|c| c.line).collect();
    assert_eq!(lines, vec![20, 22, 24, 25, 26, 27, 28, 29, 30]);
    assert_eq!(cmds[0].item, Command::ClearColor([0.0, 0.0, 1.0, 0.0]));
    assert_eq!(cmds[1].item, Command::Clear);
    assert_eq!(
        cmds[2].item,
        Command::DrawRect {
            space: RectSpace::Object,
            rect: [-1.0, -1.0, 2.0, 2.0],
            tex: None
        }
    );
    assert_eq!(
        cmds[3].item,
        Command::Probe(ColorProbe {
            region: ProbeRegion::Pixel { x: 1, y: 2 },
            channels: Channels::Rgb,
            expected: [0.0, 1.0, 0.0, 0.0],
            warn: false
        })
    );
    assert_eq!(
        cmds[4].item,
        Command::Probe(ColorProbe {
            region: ProbeRegion::Relative { fx: 0.5, fy: 1.0 },
            channels: Channels::Rgba,
            expected: [0.0, 1.0, 0.0, 1.0],
            warn: false
        })
    );
    assert!(matches!(
        cmds[5].item,
        Command::Probe(ColorProbe {
            region: ProbeRegion::Rect {
                x: 0,
                y: 4,
                w: 4,
                h: 4
            },
            ..
        })
    ));
    assert_eq!(
        cmds[6].item,
        Command::Uniform {
            ty: UniformType::Mat(2, 2),
            name: "m".into(),
            values: UniformValues::Floats(vec![1.0, 2.0, 3.0, 4.0])
        }
    );
    assert_eq!(
        cmds[7].item,
        Command::Uniform {
            ty: UniformType::Int(2),
            name: "v".into(),
            values: UniformValues::Ints(vec![16, -8])
        }
    );
    assert_eq!(
        cmds[8].item,
        Command::Texture {
            unit: 1,
            image: TextureImage::Checkerboard {
                level: 0,
                width: 8,
                height: 8,
                color1: [0.0; 4],
                color2: [1.0, 0.0, 0.0, 0.0]
            }
        }
    );
}

#[test]
fn located_errors() {
    let e = parse_shader_test("[require]\nGLSL >= 1.10\n[geometry shader]\n").unwrap_err();
    assert_eq!(
        (e.line, e.message.as_str()),
        (3, "unknown section `[geometry shader]`")
    );
    let e = parse_shader_test("[test]\nclear\nfrobnicate 1 2\n").unwrap_err();
    assert_eq!(
        (e.line, e.message.as_str()),
        (3, "unknown command `frobnicate 1 2`")
    );
    let e = parse_shader_test("[test]\nprobe rgba 1 2 0 1\n").unwrap_err();
    assert_eq!(e.line, 2);
    assert!(
        e.message.contains("needs 6 numbers, found 4"),
        "{}",
        e.message
    );
    let e = parse_shader_test("[vertex data]\na/float/2\n1 2 3\n").unwrap_err();
    assert_eq!(
        (e.line, e.message.as_str()),
        (3, "vertex data row has 3 values, the header needs 2")
    );
    let e = parse_shader_test("[require]\nGLSL < 1.30\n").unwrap_err();
    assert_eq!(e.line, 2);
}

#[test]
fn no_test_section_is_none() {
    let t = parse_shader_test("[require]\nGLSL >= 1.10\n[vertex shader]\nvoid main(){}\n").unwrap();
    assert!(t.commands.is_none());
    // A `[` line inside [test] is a command, not a section (FORMAT.md §1.1: [test] is last).
    assert!(parse_shader_test("[test]\n[vertex shader]\n").is_err());
}

#[test]
fn numbers_follow_strtod_and_strtol() {
    assert_eq!(
        parse_float("0x7f000000").unwrap(),
        f32::from_bits(0x7f00_0000)
    );
    assert_eq!(parse_float("1.00000005e-20").unwrap(), 1.00000005e-20);
    assert_eq!(parse_float("2.").unwrap(), 2.0);
    assert_eq!(parse_float("-.5").unwrap(), -0.5);
    assert!(parse_float("abc").is_err());
    assert_eq!(parse_int("0x1F").unwrap(), 31);
    assert_eq!(parse_int("017").unwrap(), 15);
    assert_eq!(parse_int("-12").unwrap(), -12);
    assert_eq!(parse_int("0").unwrap(), 0);
}

#[test]
fn commands() {
    assert_eq!(parse_command("ortho").unwrap(), Command::Ortho(None));
    assert_eq!(
        parse_command("ortho 0 1 2 3").unwrap(),
        Command::Ortho(Some([0.0, 1.0, 2.0, 3.0]))
    );
    assert_eq!(
        parse_command("draw rect ortho 4 8 4 4").unwrap(),
        Command::DrawRect {
            space: RectSpace::Pixels,
            rect: [4.0, 8.0, 4.0, 4.0],
            tex: None
        }
    );
    assert_eq!(
        parse_command("draw rect tex -1 -1 2 2 0 0 1 1").unwrap(),
        Command::DrawRect {
            space: RectSpace::Object,
            rect: [-1.0, -1.0, 2.0, 2.0],
            tex: Some([0.0, 0.0, 1.0, 1.0])
        }
    );
    assert_eq!(
        parse_command("draw arrays GL_TRIANGLE_FAN 0 3").unwrap(),
        Command::DrawArrays {
            mode: PrimMode::TriangleFan,
            first: 0,
            count: 3
        }
    );
    assert_eq!(
        parse_command("enable GL_CLIP_PLANE3").unwrap(),
        Command::Enable(Cap::ClipPlane(3), true)
    );
    assert!(parse_command("enable GL_BLEND").is_err());
    assert_eq!(
        parse_command("clip plane 0 0.0 0.0 -1.0 -1.75").unwrap(),
        Command::ClipPlane {
            plane: 0,
            equation: [0.0, 0.0, -1.0, -1.75]
        }
    );
    assert_eq!(
        parse_command("shade model flat").unwrap(),
        Command::ShadeFlat(true)
    );
    assert!(matches!(
        parse_command("probe warn all rgba 0.0 1.0 0.0 1.0").unwrap(),
        Command::Probe(ColorProbe {
            region: ProbeRegion::All,
            warn: true,
            ..
        })
    ));
    assert_eq!(
        parse_command("probe depth 10 0 0.5").unwrap(),
        Command::ProbeDepth {
            x: 10,
            y: 0,
            depth: 0.5
        }
    );
    assert_eq!(
        parse_command("texture rgbw 1D 0").unwrap(),
        Command::Texture {
            unit: 0,
            image: TextureImage::Rgbw1d
        }
    );
    assert_eq!(
        parse_command("texture shadow1D 0 (32)").unwrap(),
        Command::Texture {
            unit: 0,
            image: TextureImage::Shadow1d { width: 32 }
        }
    );
    assert_eq!(
        parse_command("texparameter 2D depth_mode alpha").unwrap(),
        Command::TexParameter {
            target: TexTarget::Tex2d,
            param: TexParam::DepthMode(DepthMode::Alpha)
        }
    );
    assert_eq!(
        parse_command("uniform uint use_discard 1").unwrap(),
        Command::Uniform {
            ty: UniformType::Int(1),
            name: "use_discard".into(),
            values: UniformValues::Ints(vec![1])
        }
    );
    assert_eq!(parse_command("link error").unwrap(), Command::LinkError);
}

/// Every file of the piglit set parses (compiler tests: their [config] block) — the parser
/// must know every construct the set uses.
#[test]
fn whole_piglit_set_parses() {
    let root =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/conformance/piglit");
    if !root.is_dir() {
        eprintln!("skipped: no piglit directory at {}", root.display());
        return;
    }
    let mut bad = Vec::new();
    let tests = crate::discover(&root).unwrap();
    for rel in &tests {
        let text = std::fs::read_to_string(root.join(rel)).unwrap();
        let r = match crate::TestKind::of(rel) {
            Some(crate::TestKind::Compiler) => crate::parse_config(&text).map(|_| ()),
            _ => parse_shader_test(&text)
                .map(|_| ())
                .map_err(|e| e.to_string()),
        };
        if let Err(e) = r {
            bad.push(format!("{rel}: {e}"));
        }
    }
    assert!(tests.len() > 1800, "found only {} tests", tests.len());
    assert!(
        bad.is_empty(),
        "{} files do not parse:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

#[test]
fn select_from_list_and_filter() {
    let root = std::path::Path::new("/nonexistent");
    let list = "# comment\na/x.shader_test\n\nb/y.frag  # trailing\na/z.vert\n";
    assert_eq!(
        crate::select(root, Some(list), None).unwrap(),
        vec!["a/x.shader_test", "b/y.frag", "a/z.vert"]
    );
    assert_eq!(
        crate::select(root, Some(list), Some("a/")).unwrap(),
        vec!["a/x.shader_test", "a/z.vert"]
    );
    assert!(
        crate::select(root, None, None)
            .unwrap_err()
            .starts_with("cannot list /nonexistent")
    );
}
