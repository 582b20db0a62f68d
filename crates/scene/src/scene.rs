//! A scene ready to draw: the parsed file with its meshes, textures and shader sources loaded,
//! plus the implicit scenes of the command line (a lone `.frag`, a `.vert` + `.frag` pair).

use std::path::{Path, PathBuf};

use toml::Spanned;

use crate::error::{Location, SceneError, SourceMap};
use crate::mesh::{self, Mesh, MeshParams};
use crate::model::{Arrays, ObjectDesc, Projection, SceneDesc, TextureDesc};
use crate::texture::{self, TextureImage};

/// A shader stage's source: its name in diagnostics (the path as given) and text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderSource {
    pub name: String,
    pub text: String,
}

/// A texture entry with its image loaded.
#[derive(Clone, Debug)]
pub struct SceneTexture {
    pub desc: TextureDesc,
    pub unit: u32,
    pub image: TextureImage,
}

/// An object with its mesh and textures loaded.
#[derive(Clone, Debug)]
pub struct SceneObject {
    pub desc: ObjectDesc,
    pub mesh: Mesh,
    pub textures: Vec<SceneTexture>,
}

/// A uniform value given outside the scene file (`--uniform`), highest precedence.
#[derive(Clone, Debug)]
pub struct CliUniform {
    pub name: String,
    pub value: toml::Value,
}

/// A loaded scene.
#[derive(Clone, Debug)]
pub struct Scene {
    pub desc: SceneDesc,
    /// The scene file, when there is one; relative paths in it resolve from its directory.
    pub path: Option<PathBuf>,
    pub(crate) map: Option<SourceMap>,
    pub vertex: Option<ShaderSource>,
    pub fragment: Option<ShaderSource>,
    pub objects: Vec<SceneObject>,
    pub cli_uniforms: Vec<CliUniform>,
    /// Located warnings found while loading (e.g. a mesh parameter the mesh does not take).
    pub warnings: Vec<String>,
}

impl Scene {
    /// Reads and loads a scene file.
    pub fn from_file(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::new(format!("cannot read scene `{}`: {e}", path.display())))?;
        Scene::from_str(path, &text)
    }

    /// Parses `text` as the scene file `path` and loads what it names.
    pub fn from_str(path: &Path, text: &str) -> Result<Scene, SceneError> {
        let map = SourceMap::new(path, text);
        let desc: SceneDesc = toml::from_str(text).map_err(|e| {
            let msg = e.message().trim().to_owned();
            match e.span() {
                Some(span) => map.error(span, msg),
                None => SceneError::new(format!("{}: {msg}", path.display())),
            }
        })?;
        let mut scene = Scene {
            desc,
            path: Some(path.to_path_buf()),
            map: Some(map),
            vertex: None,
            fragment: None,
            objects: Vec::new(),
            cli_uniforms: Vec::new(),
            warnings: Vec::new(),
        };
        scene.check_values()?;
        if let Some(v) = scene.desc.shaders.vertex.clone() {
            scene.vertex = Some(scene.read_shader(&v)?);
        }
        if let Some(f) = scene.desc.shaders.fragment.clone() {
            scene.fragment = Some(scene.read_shader(&f)?);
        }
        for o in scene.desc.object.clone() {
            scene.warn_unused_params(&o);
            let obj = scene.load_object(o)?;
            scene.objects.push(obj);
        }
        Ok(scene)
    }

    /// The scene of `vitrail render a.vert a.frag` without a scene file: a sphere in front of the
    /// default camera, GL's default light, material and colour state.
    pub fn default_3d() -> Scene {
        let desc = SceneDesc::default();
        let mut scene = Scene::bare(desc);
        let obj = scene
            .load_object(builtin_object("sphere"))
            .expect("the built-in sphere loads");
        scene.objects.push(obj);
        scene
    }

    /// The scene of a lone fragment shader: the course square as a full-screen quad in clip
    /// space (identity projection and view), no depth test.
    pub fn fragment_only() -> Scene {
        let mut desc = SceneDesc::default();
        desc.camera.projection = Projection::Identity;
        desc.render.depth_test = false;
        let mut scene = Scene::bare(desc);
        let obj = scene
            .load_object(builtin_object("square"))
            .expect("the built-in square loads");
        scene.objects.push(obj);
        scene.vertex = Some(ShaderSource {
            name: "<full-screen quad>".into(),
            text: FULLSCREEN_VERT.into(),
        });
        scene
    }

    fn bare(desc: SceneDesc) -> Scene {
        Scene {
            desc,
            path: None,
            map: None,
            vertex: None,
            fragment: None,
            objects: Vec::new(),
            cli_uniforms: Vec::new(),
            warnings: Vec::new(),
        }
    }

    /// Replaces a stage's source with a file (the CLI's positional shaders override the scene's).
    pub fn set_shader_file(&mut self, path: &Path) -> Result<(), SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            SceneError::new(format!("cannot read shader `{}`: {e}", path.display()))
        })?;
        let src = ShaderSource {
            name: path.display().to_string(),
            text,
        };
        match shader_stage(path) {
            Some(StageKind::Vertex) => self.vertex = Some(src),
            Some(StageKind::Fragment) => self.set_fragment_source(src),
            None => {
                return Err(SceneError::new(format!(
                    "`{}`: cannot tell the stage (expected .vert/.vs or .frag/.fs)",
                    path.display()
                )));
            }
        }
        Ok(())
    }

    /// Sets the fragment stage; a Shadertoy `mainImage` without `main` is wrapped (see
    /// [`crate::shadertoy`]).
    pub fn set_fragment_source(&mut self, src: ShaderSource) {
        let text = crate::shadertoy::wrap(&src.text);
        self.fragment = Some(ShaderSource {
            name: src.name,
            text,
        });
    }

    /// Replaces every object's mesh (`--mesh NAME|PATH`).
    pub fn set_mesh(&mut self, name: &str) -> Result<(), SceneError> {
        for i in 0..self.objects.len() {
            let mut desc = self.objects[i].desc.clone();
            desc.mesh = Spanned::new(0..0, name.to_owned());
            self.objects[i].mesh = self.load_mesh(&desc, true)?;
            self.objects[i].desc = desc;
        }
        Ok(())
    }

    /// Adds a texture file to every object (`--texture [SAMPLER=]FILE`), on the next free unit.
    pub fn add_texture(&mut self, sampler: Option<&str>, file: &Path) -> Result<(), SceneError> {
        let image = texture::load_image(file).map_err(SceneError::new)?;
        for o in &mut self.objects {
            // Same sampler named again: the command line replaces the scene's entry.
            if let Some(s) = sampler {
                o.textures
                    .retain(|t| t.desc.sampler.as_ref().map(|x| x.get_ref().as_str()) != Some(s));
            }
            let unit = (0..)
                .find(|u| o.textures.iter().all(|t| t.unit != *u))
                .unwrap_or(0);
            let desc = TextureDesc {
                unit: Some(unit),
                sampler: sampler.map(|s| Spanned::new(0..0, s.to_owned())),
                file: Some(Spanned::new(0..0, file.display().to_string())),
                procedural: None,
                min_filter: crate::model::MinFilter::LinearMipmapLinear,
                mag_filter: crate::model::MagFilter::Linear,
                wrap: crate::model::Wrap::Repeat,
                env: crate::model::TexEnvMode::Modulate,
                env_color: crate::model::Color([0.0; 4]),
            };
            o.textures.push(SceneTexture {
                desc,
                unit,
                image: image.clone(),
            });
        }
        Ok(())
    }

    /// The scene's location of a span, when the value came from the scene file.
    pub(crate) fn location(&self, span: std::ops::Range<usize>) -> Option<Location> {
        match &self.map {
            Some(m) if span != (0..0) => Some(m.location(span.start)),
            _ => None,
        }
    }

    pub(crate) fn error_at(
        &self,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> SceneError {
        match self.location(span) {
            Some(l) => SceneError::at(l, message),
            None => SceneError::new(message),
        }
    }

    fn resolve(&self, rel: &str) -> PathBuf {
        let p = Path::new(rel);
        match self.path.as_ref().and_then(|s| s.parent()) {
            Some(dir) if p.is_relative() => dir.join(p),
            _ => p.to_path_buf(),
        }
    }

    fn read_shader(&self, rel: &Spanned<String>) -> Result<ShaderSource, SceneError> {
        let path = self.resolve(rel.get_ref());
        let text = std::fs::read_to_string(&path).map_err(|e| {
            self.error_at(
                rel.span(),
                format!("cannot read shader `{}`: {e}", path.display()),
            )
        })?;
        Ok(ShaderSource {
            name: path.display().to_string(),
            text,
        })
    }

    /// Checks that serde cannot express: positive sizes, sane camera.
    fn check_values(&self) -> Result<(), SceneError> {
        let d = &self.desc;
        let [w, h] = d.render.size;
        if w == 0 || h == 0 || w > 16384 || h > 16384 {
            return Err(SceneError::new(format!(
                "[render] size = [{w}, {h}] must be within 1..=16384"
            )));
        }
        if d.light.len() > 8 {
            return Err(SceneError::new(format!(
                "{} [[light]] entries; GL 2.1 has 8 lights (GL_MAX_LIGHTS)",
                d.light.len()
            )));
        }
        // GL 2.1 §2.14.2: INVALID_VALUE outside these ranges, so say it here with the place.
        for (i, l) in d.light.iter().enumerate() {
            if let Some(c) = l.spot_cutoff
                && !((0.0..=90.0).contains(&c) || c == 180.0)
            {
                return Err(SceneError::new(format!(
                    "[[light]] {i}: spot_cutoff = {c} must be in 0..=90 or 180"
                )));
            }
            if let Some(e) = l.spot_exponent
                && !(0.0..=128.0).contains(&e)
            {
                return Err(SceneError::new(format!(
                    "[[light]] {i}: spot_exponent = {e} must be in 0..=128"
                )));
            }
        }
        for (i, o) in d.object.iter().enumerate() {
            for m in [&o.material, &o.back_material].into_iter().flatten() {
                if !(0.0..=128.0).contains(&m.shininess) {
                    return Err(SceneError::new(format!(
                        "[[object]] {i} (mesh `{}`): shininess = {} must be in 0..=128",
                        o.mesh.get_ref(),
                        m.shininess
                    )));
                }
            }
        }
        // GL 2.1 §3.3, §3.4: glPointSize / glLineWidth with a size ≤ 0 is INVALID_VALUE.
        for (i, o) in d.object.iter().enumerate() {
            for (key, v) in [("point_size", o.point_size), ("line_width", o.line_width)] {
                if let Some(v) = v
                    && !(v > 0.0 && v.is_finite())
                {
                    return Err(self.error_at(
                        o.mesh.span(),
                        format!(
                            "[[object]] {i} (mesh `{}`): {key} = {v} must be a positive number",
                            o.mesh.get_ref()
                        ),
                    ));
                }
            }
        }
        let c = &d.camera;
        if c.projection == Projection::Perspective
            && !(c.near > 0.0 && c.far > c.near && c.fovy > 0.0 && c.fovy < 180.0)
        {
            return Err(SceneError::new(format!(
                "[camera] needs 0 < near < far and 0 < fovy < 180 (near = {}, far = {}, fovy = {})",
                c.near, c.far, c.fovy
            )));
        }
        Ok(())
    }

    /// Parameters the object's mesh does not take are ignored; say so (students copy scenes).
    fn warn_unused_params(&mut self, o: &ObjectDesc) {
        let name = o.mesh.get_ref().as_str();
        let takes = |p: &str| match name {
            "sphere" => matches!(p, "stacks" | "slices"),
            "torus" => matches!(p, "stacks" | "slices" | "major_radius" | "minor_radius"),
            "plane" => p == "subdivisions",
            _ => false,
        };
        let given = [
            ("stacks", o.stacks.is_some()),
            ("slices", o.slices.is_some()),
            ("major_radius", o.major_radius.is_some()),
            ("minor_radius", o.minor_radius.is_some()),
            ("subdivisions", o.subdivisions.is_some()),
        ];
        for (p, set) in given {
            if set && !takes(p) {
                let at = self
                    .location(o.mesh.span())
                    .map(|l| format!("{l}: "))
                    .unwrap_or_default();
                self.warnings.push(format!(
                    "{at}warning: mesh `{name}` takes no `{p}`; ignored"
                ));
            }
        }
    }

    fn load_object(&self, desc: ObjectDesc) -> Result<SceneObject, SceneError> {
        let mesh = self.load_mesh(&desc, false)?;
        let mut textures = Vec::new();
        for (k, t) in desc.texture.iter().enumerate() {
            let unit = t.unit.unwrap_or(k as u32);
            let at = t
                .file
                .as_ref()
                .or(t.procedural.as_ref())
                .map_or(0..0, |s| s.span());
            if unit >= 8 {
                return Err(self.error_at(
                    at,
                    format!("texture unit {unit} is past GL_MAX_TEXTURE_UNITS (8)"),
                ));
            }
            if textures.iter().any(|x: &SceneTexture| x.unit == unit) {
                return Err(
                    self.error_at(at, format!("two textures of this object on unit {unit}"))
                );
            }
            let image = match (&t.file, &t.procedural) {
                (Some(f), None) => {
                    let path = self.resolve(f.get_ref());
                    texture::load_image(&path).map_err(|m| self.error_at(f.span(), m))?
                }
                (None, Some(p)) => texture::procedural(p.get_ref()).map_err(|e| {
                    // +1 skips the opening quote of the TOML string.
                    let span = p.span();
                    let at = if span == (0..0) {
                        span
                    } else {
                        span.start + 1 + e.offset..span.end
                    };
                    self.error_at(at, e.message)
                })?,
                _ => {
                    return Err(SceneError::new(
                        "a [[object.texture]] needs exactly one of `file` and `procedural`",
                    ));
                }
            };
            textures.push(SceneTexture {
                desc: t.clone(),
                unit,
                image,
            });
        }
        Ok(SceneObject {
            desc,
            mesh,
            textures,
        })
    }

    fn load_mesh(&self, desc: &ObjectDesc, from_cli: bool) -> Result<Mesh, SceneError> {
        let name = desc.mesh.get_ref();
        let params = MeshParams::from_object(desc);
        if let Some(m) =
            mesh::builtin(name, &params).map_err(|m| self.error_at(desc.mesh.span(), m))?
        {
            return Ok(m);
        }
        if name.ends_with(".obj") || name.contains('/') {
            let path = if from_cli {
                PathBuf::from(name)
            } else {
                self.resolve(name)
            };
            return crate::obj::load_obj(&path).map_err(|m| self.error_at(desc.mesh.span(), m));
        }
        Err(self.error_at(
            desc.mesh.span(),
            format!(
                "unknown mesh `{name}` (built-ins: {}; or a path to a .obj file)",
                mesh::BUILTIN_NAMES.join(", ")
            ),
        ))
    }
}

/// An `[[object]]` with everything defaulted.
fn builtin_object(mesh: &str) -> ObjectDesc {
    ObjectDesc {
        mesh: Spanned::new(0..0, mesh.to_owned()),
        stacks: None,
        slices: None,
        major_radius: None,
        minor_radius: None,
        subdivisions: None,
        transform: Vec::new(),
        spin: None,
        color: None,
        material: None,
        back_material: None,
        uniforms: Default::default(),
        texture: Vec::new(),
        arrays: Arrays::Vbo,
        primitive: None,
        point_size: None,
        line_width: None,
    }
}

/// The vertex stage of the lone-fragment mode: vertices are already in clip space.
pub const FULLSCREEN_VERT: &str = "\
void main() {
    gl_TexCoord[0] = gl_MultiTexCoord0;
    gl_FrontColor = gl_Color;
    gl_Position = gl_Vertex;
}
";

/// A shader's stage from its file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StageKind {
    Vertex,
    Fragment,
}

pub fn shader_stage(path: &Path) -> Option<StageKind> {
    match path.extension()?.to_str()? {
        "vert" | "vs" => Some(StageKind::Vertex),
        "frag" | "fs" => Some(StageKind::Fragment),
        _ => None,
    }
}
