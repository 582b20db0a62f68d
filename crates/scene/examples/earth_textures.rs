//! Writes the day/night earth maps used by `shaders/course/jour_nuit.toml`:
//! `cargo run -p vitrail-scene --example earth_textures -- shaders/textures`.

use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "shaders/textures".into()),
    );
    std::fs::create_dir_all(&dir)?;
    for (name, img) in [
        ("earth_day.png", vitrail_scene::earth::day(256, 128)),
        ("earth_night.png", vitrail_scene::earth::night(256, 128)),
    ] {
        // Rows are stored t = 0 first; a PNG's first row is its top (t = 1).
        let mut out = image::RgbaImage::new(img.width, img.height);
        for j in 0..img.height {
            for i in 0..img.width {
                out.put_pixel(i, img.height - 1 - j, image::Rgba(img.texel(i, j)));
            }
        }
        out.save(dir.join(name))?;
        println!("wrote {}", dir.join(name).display());
    }
    Ok(())
}
