//! vitrail-scene: scene files, built-in meshes and textures → GL 2.1 calls.
//!
//! The last stage before the user: a TOML scene whose keys map one-to-one onto GL 2.1 state
//! ([`model`], GL's defaults for everything left out) is parsed with located errors, its meshes
//! ([`mesh`], [`obj`]) and textures ([`texture`]) loaded, and [`load`] issues the calls a course
//! C program would make — through [`GlTarget`], which `vitrail_gl::Context` implements — so the
//! shaders see the same `gl_*` state. The CLI (`vitrail render`) is this crate's main user.
//! Feature `context` adds `impl GlTarget for vitrail_gl::Context`; without it the crate needs
//! only the front end's types, so it builds and tests while the GL crate is in flux.

pub mod earth;
pub mod error;
#[cfg(feature = "context")]
mod gl_context;
pub mod load;
pub mod mesh;
pub mod model;
pub mod obj;
pub mod scene;
pub mod shadertoy;
pub mod target;
pub mod texture;
pub mod uniforms;

pub use error::{Location, SceneError};
pub use load::{Loaded, RenderError, draw, init, render};
pub use mesh::{DrawStyle, Mesh, Primitive};
pub use model::SceneDesc;
pub use scene::{Scene, ShaderSource};
pub use shadertoy::FrameTime;
pub use target::{GlTarget, ProgramInfo, ShaderError};
pub use uniforms::{UniformDecl, UniformValue};
