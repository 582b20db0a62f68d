//! Procedural texel values against the spec formulas, image flipping, uniform typing.

use vitrail_glsl::GlslType;
use vitrail_scene::texture::{load_image, procedural};
use vitrail_scene::uniforms::{UniformData, UniformDecl, typed_value, value_from_cli};

#[test]
fn checker_texels() {
    let t = procedural("checker:8:2").unwrap();
    assert_eq!((t.width, t.height, t.texels.len()), (8, 8, 64));
    for j in 0..8 {
        for i in 0..8 {
            let want = if (i / 2 + j / 2) % 2 == 0 {
                [255, 255, 255, 255]
            } else {
                [0, 0, 0, 255]
            };
            assert_eq!(t.texel(i, j), want, "texel ({i}, {j})");
        }
    }
    let c = procedural("checker:4:1:255,0,0:0,0,255").unwrap();
    assert_eq!(c.texel(0, 0), [255, 0, 0, 255]);
    assert_eq!(c.texel(1, 0), [0, 0, 255, 255]);
    assert_eq!(c.texel(1, 1), [255, 0, 0, 255]);
    assert_eq!(c.texel(3, 2), [0, 0, 255, 255]);
    // Row order: texel (i, j) is at j * width + i.
    assert_eq!(c.bytes()[4 * 4..4 * 4 + 4], [0, 0, 255, 255]);
}

#[test]
fn gradient_and_solid_texels() {
    let g = procedural("gradient:4:3").unwrap();
    assert_eq!(g.texel(0, 0), [0, 0, 128, 255]);
    assert_eq!(g.texel(1, 2), [85, 255, 128, 255]);
    assert_eq!(g.texel(3, 1), [255, 127, 128, 255]);
    let s = procedural("solid:10,20,30").unwrap();
    assert_eq!(
        (s.width, s.height, s.texel(0, 0)),
        (1, 1, [10, 20, 30, 255])
    );
}

#[test]
fn bad_specs_name_the_field() {
    for (spec, offset) in [
        ("checker:0:1", 8),
        ("checker:8:2:1,2", 0),
        ("checker:8:2:1,2,3:4,5,300", 18),
        ("plaid:3", 0),
        ("gradient:4", 0),
    ] {
        let e = procedural(spec).expect_err(spec);
        assert_eq!(e.offset, offset, "{spec}: {}", e.message);
    }
}

#[test]
fn images_are_flipped_so_the_top_row_is_t_one() {
    let dir = std::env::temp_dir().join(format!("vitrail-scene-img-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("two_rows.png");
    let mut img = image::RgbaImage::new(2, 2);
    img.put_pixel(0, 0, image::Rgba([255, 0, 0, 255])); // top-left of the file
    img.put_pixel(1, 1, image::Rgba([0, 0, 255, 255])); // bottom-right
    img.save(&path).unwrap();
    let t = load_image(&path).unwrap();
    assert_eq!(
        t.texel(0, 1),
        [255, 0, 0, 255],
        "the file's top row is t = 1"
    );
    assert_eq!(t.texel(1, 0), [0, 0, 255, 255]);
    assert!(load_image(&dir.join("none.png")).is_err());
    std::fs::write(dir.join("junk.png"), b"not a png").unwrap();
    assert!(load_image(&dir.join("junk.png")).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

fn decl(name: &str, ty: GlslType, array_len: Option<u32>) -> UniformDecl {
    UniformDecl {
        name: name.into(),
        ty,
        array_len,
        declared_at: None,
    }
}

#[test]
fn uniform_values_take_the_declared_type() {
    let v: toml::Value = toml::Value::Integer(1);
    let f = typed_value(&v, &decl("facteur", GlslType::Float, None)).unwrap();
    assert_eq!(f.data, UniformData::Float(vec![1.0]));
    let i = typed_value(&v, &decl("n", GlslType::Int, None)).unwrap();
    assert_eq!(i.data, UniformData::Int(vec![1]));
    let vec3 = value_from_cli("1,0.5,2").unwrap();
    assert_eq!(
        typed_value(&vec3, &decl("l", GlslType::Vec3, None))
            .unwrap()
            .data,
        UniformData::Float(vec![1.0, 0.5, 2.0])
    );
    let e = typed_value(&vec3, &decl("l", GlslType::Vec2, None)).unwrap_err();
    assert!(e.contains("2 component") && e.contains("found 3"), "{e}");
    assert!(typed_value(&toml::Value::Float(0.5), &decl("n", GlslType::Int, None)).is_err());
    let m: toml::Value =
        toml::from_str::<toml::Table>("m = [[1, 0], [0, 2]]").unwrap()["m"].clone();
    let mat = typed_value(
        &m,
        &decl(
            "m",
            GlslType::Mat {
                columns: 2,
                rows: 2,
            },
            None,
        ),
    )
    .unwrap();
    assert_eq!(mat.data, UniformData::Float(vec![1.0, 0.0, 0.0, 2.0]));
    let arr: toml::Value =
        toml::from_str::<toml::Table>("a = [[1, 2], [3, 4]]").unwrap()["a"].clone();
    let a = typed_value(&arr, &decl("a", GlslType::Vec2, Some(4))).unwrap();
    assert_eq!(
        (a.count, a.data),
        (2, UniformData::Float(vec![1.0, 2.0, 3.0, 4.0]))
    );
    assert!(typed_value(&arr, &decl("a", GlslType::Vec2, Some(1))).is_err());
    let b = typed_value(
        &toml::Value::Boolean(true),
        &decl("b", GlslType::Bool, None),
    )
    .unwrap();
    assert_eq!(b.data, UniformData::Int(vec![1]));
    assert!(value_from_cli("1,x").is_err());
}
