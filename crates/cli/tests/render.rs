//! `vitrail render` end to end: every course scene through the built binary, decoded and
//! checked for size and non-trivial content; frame sequences; exit codes.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn out_dir(name: &str) -> PathBuf {
    let d = root().join("target/test-out/render").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn vitrail(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vitrail"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run vitrail")
}

fn check_ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Size, distinct colours, and the centre pixel against the clear colour.
fn content(png: &Path) -> (u32, u32, usize, [u8; 4], [u8; 4]) {
    let img = image::open(png)
        .unwrap_or_else(|e| panic!("{}: {e}", png.display()))
        .to_rgba8();
    let (w, h) = img.dimensions();
    let colours: HashSet<[u8; 4]> = img.pixels().map(|p| p.0).collect();
    (
        w,
        h,
        colours.len(),
        img.get_pixel(w / 2, h / 2).0,
        img.get_pixel(0, 0).0,
    )
}

const COURSE: &[(&str, usize)] = &[
    // (scene, minimum distinct colours): flat-coloured scenes have few by nature.
    ("couleurs", 100),
    ("essai", 2),
    ("gouraud", 50),
    ("phong", 50),
    ("dilatation", 20),
    ("dilatation_sphere", 20),
    ("texture", 3),
    ("jour_nuit", 50),
];

#[test]
fn every_course_scene_renders() {
    let dir = out_dir("course");
    let listed: HashSet<&str> = COURSE.iter().map(|c| c.0).collect();
    for e in std::fs::read_dir(root().join("shaders/course")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let stem = p.file_stem().unwrap().to_str().unwrap().to_owned();
            assert!(
                listed.contains(stem.as_str()),
                "course scene {stem} is not checked here"
            );
        }
    }
    for (name, min_colours) in COURSE {
        let png = dir.join(format!("{name}.png"));
        let o = vitrail(&[
            "render",
            &format!("shaders/course/{name}.toml"),
            "-o",
            png.to_str().unwrap(),
            "--threads",
            "2",
        ]);
        check_ok(&o);
        let (w, h, colours, centre, corner) = content(&png);
        assert_eq!((w, h), (256, 256), "{name}");
        assert!(
            colours >= *min_colours,
            "{name}: only {colours} distinct colours"
        );
        assert_ne!(
            centre, corner,
            "{name}: the centre pixel is the clear colour"
        );
    }
}

#[test]
fn square_corners_have_the_course_colours() {
    let png = out_dir("square").join("couleurs.png");
    check_ok(&vitrail(&[
        "render",
        "shaders/course/couleurs.toml",
        "-o",
        png.to_str().unwrap(),
        "--size",
        "64x32",
    ]));
    let img = image::open(&png).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (64, 32));
    // Window y up: vertex (-1,-1) red is the image's bottom-left, (1,1) yellow its top-right.
    let bl = img.get_pixel(0, 31).0;
    let tr = img.get_pixel(63, 0).0;
    assert!(
        bl[0] > 200 && bl[1] < 40 && bl[2] < 40,
        "bottom-left {bl:?}"
    );
    assert!(tr[0] > 200 && tr[1] > 200 && tr[2] < 40, "top-right {tr:?}");
}

#[test]
fn frames_and_gif() {
    let dir = out_dir("frames");
    let frag = dir.join("t.frag");
    std::fs::write(&frag, "uniform float u_time;\nuniform vec2 u_resolution;\nvoid main() {\n  gl_FragColor = vec4(gl_FragCoord.xy / u_resolution, fract(u_time), 1.0);\n}\n").unwrap();
    let gif = dir.join("t.gif");
    let pattern = dir.join("f_%03d.png");
    let o = vitrail(&[
        "render",
        frag.to_str().unwrap(),
        "--size",
        "16x16",
        "--frames",
        "3",
        "--fps",
        "4",
        "--gif",
        gif.to_str().unwrap(),
        "-o",
        pattern.to_str().unwrap(),
    ]);
    check_ok(&o);
    use image::AnimationDecoder;
    let dec = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
        std::fs::File::open(&gif).unwrap(),
    ))
    .unwrap();
    let frames = dec.into_frames().collect_frames().unwrap();
    assert_eq!(frames.len(), 3);
    for k in 0..3 {
        let (w, h, colours, _, _) = content(&dir.join(format!("f_{k:03}.png")));
        assert_eq!((w, h), (16, 16));
        assert!(colours > 16, "frame {k}: {colours} colours");
    }
    // u_time = k / 4: the blue channel differs between frames.
    let b = |k: u32| {
        image::open(dir.join(format!("f_{k:03}.png")))
            .unwrap()
            .to_rgba8()
            .get_pixel(8, 8)
            .0[2]
    };
    assert!(b(0) < b(1) && b(1) < b(2), "{} {} {}", b(0), b(1), b(2));
    // Several frames to a single file is a usage error.
    let o = vitrail(&[
        "render",
        frag.to_str().unwrap(),
        "--frames",
        "2",
        "-o",
        dir.join("x.png").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn shadertoy_main_image_renders() {
    let dir = out_dir("shadertoy");
    let frag = dir.join("toy.frag");
    std::fs::write(
        &frag,
        "void mainImage(out vec4 c, in vec2 p) {\n  c = vec4(p / iResolution.xy, 0.5, 1.0);\n}\n",
    )
    .unwrap();
    let png = dir.join("toy.png");
    check_ok(&vitrail(&[
        "render",
        frag.to_str().unwrap(),
        "--size",
        "32x32",
        "-o",
        png.to_str().unwrap(),
    ]));
    let img = image::open(&png).unwrap().to_rgba8();
    let px = img.get_pixel(31, 31).0; // bottom-right: x high, y low
    assert!(px[0] > 240 && px[1] < 10 && px[3] == 255, "{px:?}");
}

#[test]
fn vertex_and_fragment_without_scene_draw_the_default_sphere() {
    let png = out_dir("pair").join("diffus.png");
    let o = vitrail(&[
        "render",
        "shaders/course/diffus.vert",
        "shaders/course/diffus.frag",
        "--size",
        "64x64",
        "-o",
        png.to_str().unwrap(),
    ]);
    check_ok(&o);
    let (_, _, colours, centre, corner) = content(&png);
    assert!(colours > 10);
    assert_ne!(centre, corner);
}

#[test]
fn exit_codes() {
    let dir = out_dir("errors");
    let bad = dir.join("bad.frag");
    std::fs::write(&bad, "void main() {\n  gl_FragColor = vec4(1.0) +;\n}\n").unwrap();
    let o = vitrail(&[
        "render",
        bad.to_str().unwrap(),
        "-o",
        dir.join("bad.png").to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("bad.frag"),
        "diagnostics name the file"
    );

    let scene = dir.join("s.toml");
    std::fs::write(&scene, "[render]\nsize = [8, 8]\ncolour = 1\n").unwrap();
    let o = vitrail(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        dir.join("s.png").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("s.toml:3:1"), "{err}");

    assert_eq!(vitrail(&["render", "nope.toml"]).status.code(), Some(2));
    assert_eq!(
        vitrail(&["render", "--size", "0x3", "x.frag"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(vitrail(&["render"]).status.code(), Some(2));
}

#[test]
fn png_to_stdout() {
    let o = vitrail(&[
        "render",
        "shaders/course/essai.toml",
        "--size",
        "8x8",
        "-o",
        "-",
    ]);
    check_ok(&o);
    let img = image::load_from_memory(&o.stdout).unwrap();
    assert_eq!((img.width(), img.height()), (8, 8));
}

/// Pixels of the middle row that differ from the top-left (clear) pixel.
fn middle_row_coverage(png: &Path) -> usize {
    let img = image::open(png).unwrap().to_rgba8();
    let bg = img.get_pixel(0, 0).0;
    (0..img.width())
        .filter(|&x| img.get_pixel(x, img.height() / 2).0 != bg)
        .count()
}

#[test]
fn uniform_flag_overrides_the_scene_typed_by_the_declaration() {
    let dir = out_dir("uniform");
    let cover = |facteur: &str| {
        let png = dir.join(format!("f{facteur}.png"));
        let o = vitrail(&[
            "render",
            "shaders/course/dilatation_sphere.toml",
            "--size",
            "64x64",
            "--uniform",
            &format!("facteur={facteur}"),
            "-o",
            png.to_str().unwrap(),
        ]);
        check_ok(&o);
        middle_row_coverage(&png)
    };
    // `facteur=0` is written as an integer and still sets the float; a bigger factor dilates.
    let (none, some) = (cover("0"), cover("0.4"));
    assert!(some > none + 4, "facteur 0: {none} px, 0.4: {some} px");
    let o = vitrail(&[
        "render",
        "shaders/course/dilatation_sphere.toml",
        "--size",
        "8x8",
        "--uniform",
        "facteur=1,2",
        "-o",
        dir.join("bad.png").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("uniform float facteur") && err.contains("dilatation.vert:3"),
        "{err}"
    );
}

#[test]
fn essai_is_a_green_square() {
    let png = out_dir("essai").join("essai.png");
    check_ok(&vitrail(&[
        "render",
        "shaders/course/essai.toml",
        "--size",
        "32x32",
        "-o",
        png.to_str().unwrap(),
    ]));
    let img = image::open(&png).unwrap().to_rgba8();
    assert_eq!(
        img.get_pixel(16, 16).0,
        [0, 255, 0, 255],
        "alpha 0 in gl_FragColor, opaque in the image"
    );
    assert_ne!(
        img.get_pixel(0, 0).0,
        [0, 255, 0, 255],
        "scaled by 0.8: the corner is the clear colour"
    );
}

#[test]
fn fragment_only_scene_uses_the_fixed_function_vertex_stage() {
    let dir = out_dir("fixed_vertex");
    std::fs::write(
        dir.join("teinte.frag"),
        "uniform vec3 teinte;\nvoid main() { gl_FragColor = vec4(teinte, 1.0); }\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("s.toml"),
        "[render]\nsize = [16, 16]\n[shaders]\nfragment = \"teinte.frag\"\n[camera]\nprojection = \"identity\"\n[uniforms]\nteinte = [1, 0, 1]\n[[object]]\nmesh = \"square\"\n",
    )
    .unwrap();
    let png = dir.join("s.png");
    let o = vitrail(&[
        "render",
        dir.join("s.toml").to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
    ]);
    check_ok(&o);
    assert!(
        !String::from_utf8_lossy(&o.stderr).contains("no active uniform"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(
        image::open(&png).unwrap().to_rgba8().get_pixel(8, 8).0,
        [255, 0, 255, 255]
    );
}

#[test]
fn mesh_and_texture_flags() {
    let dir = out_dir("flags");
    // A quad facing the camera, as an OBJ without normals (generated smooth).
    let obj = dir.join("quad.obj");
    std::fs::write(&obj, "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n").unwrap();
    let tex = dir.join("two.png");
    let mut img = image::RgbaImage::from_pixel(2, 2, image::Rgba([0, 0, 255, 255]));
    img.put_pixel(0, 0, image::Rgba([255, 0, 0, 255])); // the file's top-left
    img.put_pixel(1, 0, image::Rgba([255, 0, 0, 255]));
    img.save(&tex).unwrap();
    let vert = dir.join("t.vert");
    let frag = dir.join("t.frag");
    std::fs::write(&vert, "varying vec2 st;\nvoid main() { st = gl_MultiTexCoord0.st; gl_Position = ftransform(); }\n").unwrap();
    std::fs::write(&frag, "uniform sampler2D img;\nvarying vec2 st;\nvoid main() { gl_FragColor = texture2D(img, st); }\n").unwrap();
    let png = dir.join("out.png");
    let o = vitrail(&[
        "render",
        vert.to_str().unwrap(),
        frag.to_str().unwrap(),
        "--mesh",
        obj.to_str().unwrap(),
        "--texture",
        &format!("img={}", tex.display()),
        "--size",
        "32x32",
        "-o",
        png.to_str().unwrap(),
    ]);
    check_ok(&o);
    let out = image::open(&png).unwrap().to_rgba8();
    // The image appears upright: red on top, blue at the bottom.
    // (Bilinear magnification of a 2x2 image: compare channels rather than expect pure colours.)
    let (top, bottom) = (out.get_pixel(16, 8).0, out.get_pixel(16, 24).0);
    assert!(
        top[0] > 150 && top[0] as u32 > 2 * top[2] as u32,
        "top {top:?}"
    );
    assert!(
        bottom[2] > 150 && bottom[2] as u32 > 2 * bottom[0] as u32,
        "bottom {bottom:?}"
    );
    let o = vitrail(&[
        "render",
        vert.to_str().unwrap(),
        frag.to_str().unwrap(),
        "--mesh",
        "teacup",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn output_is_identical_for_any_thread_count() {
    let dir = out_dir("threads");
    let render = |n: &str| {
        let png = dir.join(format!("t{n}.png"));
        check_ok(&vitrail(&[
            "render",
            "shaders/course/jour_nuit.toml",
            "--size",
            "96x64",
            "--threads",
            n,
            "-o",
            png.to_str().unwrap(),
        ]));
        image::open(&png).unwrap().to_rgba8().into_raw()
    };
    assert!(render("1") == render("2"), "--threads 1 and 2 differ");
}
