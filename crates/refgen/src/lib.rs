//! vitrail-refgen: reference images for the conformance path. The same scene files `vitrail
//! render` reads are loaded by `vitrail_scene` and issued, call for call, to a real OpenGL —
//! Mesa llvmpipe via EGL surfaceless ([`mesa`]) — instead of `vitrail_gl::Context`; the PNGs and
//! their sidecars ([`Sidecar`]) go to `conformance/reference/`, where CI compares vitrail's
//! renders with them (with `vitrail_compare`) without needing Mesa.
#![allow(
    unsafe_code,
    reason = "GL entry points loaded with eglGetProcAddress are called through raw pointers"
)]

pub mod glfns;
pub mod mesa;
pub mod target;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use vitrail_compare::Tolerance;

/// FNV-1a 64 (stable across Rust versions and platforms, unlike std's `DefaultHasher`).
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a64(u64);

impl Default for Fnv1a64 {
    fn default() -> Self {
        Fnv1a64(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a64 {
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    pub fn finish(self) -> u64 {
        self.0
    }
}

/// The files a scene's image depends on: the scene file, its shaders, `.obj` meshes and texture
/// files, each with the path as the scene writes it. Built-in meshes and procedural textures
/// are described by the scene text itself.
pub fn scene_inputs(scene_path: &Path) -> Result<Vec<(String, PathBuf)>, String> {
    let text = std::fs::read_to_string(scene_path)
        .map_err(|e| format!("cannot read `{}`: {e}", scene_path.display()))?;
    let desc: vitrail_scene::SceneDesc =
        toml::from_str(&text).map_err(|e| format!("{}: {e}", scene_path.display()))?;
    let dir = scene_path.parent().unwrap_or(Path::new("."));
    let name = scene_path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let mut out = vec![(name, scene_path.to_path_buf())];
    let mut add = |rel: &str| {
        if !out.iter().any(|(r, _)| r == rel) {
            out.push((rel.to_owned(), dir.join(rel)));
        }
    };
    for s in [&desc.shaders.vertex, &desc.shaders.fragment]
        .into_iter()
        .flatten()
    {
        add(s.get_ref());
    }
    for o in &desc.object {
        let m = o.mesh.get_ref();
        if m.ends_with(".obj") || m.contains('/') {
            add(m);
        }
        for t in &o.texture {
            if let Some(f) = &t.file {
                add(f.get_ref());
            }
        }
    }
    Ok(out)
}

/// `fnv1a64:` + 16 hex digits over every input: its relative path, its length, its bytes.
pub fn inputs_hash(inputs: &[(String, PathBuf)]) -> Result<String, String> {
    let mut h = Fnv1a64::default();
    for (rel, path) in inputs {
        let bytes =
            std::fs::read(path).map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
        h.write(rel.as_bytes());
        h.write(&[0]);
        h.write(&(bytes.len() as u64).to_le_bytes());
        h.write(&bytes);
    }
    Ok(format!("fnv1a64:{:016x}", h.finish()))
}

/// `NAME.json` beside `NAME.png`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sidecar {
    pub scene: String,
    pub size: [u32; 2],
    pub gl_version: String,
    pub gl_renderer: String,
    /// "22.3.6" from GL_VERSION's "Mesa 22.3.6".
    pub mesa_version: Option<String>,
    /// "15.0.6" from GL_RENDERER's "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub llvm_version: Option<String>,
    /// `LP_NUM_THREADS` as it was when generating (unset: llvmpipe's default).
    pub lp_num_threads: Option<String>,
    pub inputs: Vec<String>,
    pub inputs_hash: String,
    pub generator: String,
}

/// The word after `key` in `s` (`"Mesa 22.3.6"` → `"22.3.6"`), trailing `,)` trimmed.
pub fn version_after(s: &str, key: &str) -> Option<String> {
    let at = s.find(key)? + key.len();
    let v: String = s[at..]
        .trim_start()
        .chars()
        .take_while(|c| !c.is_whitespace() && *c != ',' && *c != ')')
        .collect();
    (!v.is_empty()).then_some(v)
}

/// The scene's name: its file stem.
pub fn scene_name(path: &Path) -> String {
    path.file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
}

/// Whether `NAME.json` under `reference_dir` still matches the scene's inputs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Freshness {
    Fresh,
    Missing(String),
    Stale { recorded: String, now: String },
}

pub fn check_reference(scene_path: &Path, reference_dir: &Path) -> Result<Freshness, String> {
    let name = scene_name(scene_path);
    let now = inputs_hash(&scene_inputs(scene_path)?)?;
    let json = reference_dir.join(format!("{name}.json"));
    let png = reference_dir.join(format!("{name}.png"));
    if !png.exists() {
        return Ok(Freshness::Missing(png.display().to_string()));
    }
    let Ok(text) = std::fs::read_to_string(&json) else {
        return Ok(Freshness::Missing(json.display().to_string()));
    };
    let side: Sidecar =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", json.display()))?;
    Ok(if side.inputs_hash == now {
        Freshness::Fresh
    } else {
        Freshness::Stale {
            recorded: side.inputs_hash,
            now,
        }
    })
}

/// `conformance/reference/overrides.toml`: per scene, either a wider tolerance for genuine GL
/// latitude, or a known vitrail failure (an expectation, Mesa-CI style: an unexpected pass
/// fails too). Every entry needs a non-empty `reason`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Overrides {
    #[serde(default)]
    pub tolerance: BTreeMap<String, ToleranceOverride>,
    #[serde(default)]
    pub known_failure: BTreeMap<String, KnownFailure>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceOverride {
    pub max_delta: Option<u8>,
    /// Fraction of unforgiven pixels allowed (0.001 = 0.1 %).
    pub max_unforgiven: Option<f64>,
    pub reason: String,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KnownFailure {
    pub reason: String,
}

impl Overrides {
    /// Reads the file; absent means no overrides.
    pub fn load(path: &Path) -> Result<Overrides, String> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Overrides::default()),
            Err(e) => return Err(format!("cannot read `{}`: {e}", path.display())),
        };
        let o: Overrides = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        for (name, reason) in o
            .tolerance
            .iter()
            .map(|(n, t)| (n, &t.reason))
            .chain(o.known_failure.iter().map(|(n, k)| (n, &k.reason)))
        {
            if reason.trim().is_empty() {
                return Err(format!(
                    "{}: the override for `{name}` needs a `reason`",
                    path.display()
                ));
            }
        }
        Ok(o)
    }

    /// The tolerance for `scene`: DESIGN.md's default, widened where an override says so.
    pub fn tolerance_for(&self, scene: &str) -> Tolerance {
        let mut t = Tolerance::default();
        if let Some(o) = self.tolerance.get(scene) {
            if let Some(d) = o.max_delta {
                t.max_delta = d;
            }
            if let Some(u) = o.max_unforgiven {
                t.max_unforgiven = u;
            }
        }
        t
    }
}

/// The scene files (`*.toml`) of a directory, sorted.
pub fn scenes_in(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("cannot list `{}`: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_known_vectors() {
        // Published FNV-1a 64 test vectors (Fowler/Noll/Vo).
        let h = |s: &[u8]| {
            let mut f = Fnv1a64::default();
            f.write(s);
            f.finish()
        };
        assert_eq!(h(b""), 0xcbf29ce484222325);
        assert_eq!(h(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(h(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn versions_from_mesa_strings() {
        assert_eq!(
            version_after("4.5 (Compatibility Profile) Mesa 22.3.6", "Mesa").as_deref(),
            Some("22.3.6")
        );
        assert_eq!(
            version_after("llvmpipe (LLVM 15.0.6, 256 bits)", "LLVM").as_deref(),
            Some("15.0.6")
        );
        assert_eq!(version_after("softpipe", "LLVM"), None);
    }

    #[test]
    fn check_reports_missing_fresh_and_stale() {
        let dir = std::env::temp_dir().join(format!("refgen-check-{}", std::process::id()));
        let refs = dir.join("ref");
        std::fs::create_dir_all(&refs).unwrap();
        let scene = dir.join("s.toml");
        std::fs::write(&scene, "[shaders]\nfragment = \"f.frag\"\n").unwrap();
        std::fs::write(
            dir.join("f.frag"),
            "void main() { gl_FragColor = vec4(1.0); }\n",
        )
        .unwrap();
        assert!(matches!(
            check_reference(&scene, &refs),
            Ok(Freshness::Missing(_))
        ));
        let inputs = scene_inputs(&scene).unwrap();
        let names: Vec<&str> = inputs.iter().map(|(r, _)| r.as_str()).collect();
        assert_eq!(names, ["s.toml", "f.frag"]);
        let side = Sidecar {
            scene: "s.toml".into(),
            size: [1, 1],
            gl_version: String::new(),
            gl_renderer: String::new(),
            mesa_version: None,
            llvm_version: None,
            lp_num_threads: None,
            inputs: names.iter().map(|s| s.to_string()).collect(),
            inputs_hash: inputs_hash(&inputs).unwrap(),
            generator: String::new(),
        };
        std::fs::write(refs.join("s.json"), serde_json::to_string(&side).unwrap()).unwrap();
        std::fs::write(refs.join("s.png"), b"").unwrap();
        assert_eq!(check_reference(&scene, &refs), Ok(Freshness::Fresh));
        // Editing the shader (not the scene file) makes the reference stale.
        std::fs::write(
            dir.join("f.frag"),
            "void main() { gl_FragColor = vec4(0.5); }\n",
        )
        .unwrap();
        assert!(matches!(
            check_reference(&scene, &refs),
            Ok(Freshness::Stale { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn overrides_need_reasons() {
        let dir = std::env::temp_dir().join(format!("refgen-ov-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("o.toml");
        std::fs::write(&p, "[tolerance.a]\nmax_delta = 6\nreason = \"\"\n").unwrap();
        assert!(
            Overrides::load(&p)
                .unwrap_err()
                .contains("`a` needs a `reason`")
        );
        std::fs::write(&p, "[tolerance.a]\nmax_delta = 6\nreason = \"λ\"\n").unwrap();
        let o = Overrides::load(&p).unwrap();
        assert_eq!(o.tolerance_for("a").max_delta, 6);
        assert_eq!(o.tolerance_for("b"), Tolerance::default());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
