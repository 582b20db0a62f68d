//! Mesa llvmpipe as a [`Renderer`]: an EGL surfaceless display, one compatibility context per
//! scene with an RGBA8 + DEPTH24 framebuffer object, driven by `vitrail-refgen`'s `GlTarget`
//! so both sides receive the same
//! call sequence from `vitrail_scene`. Unlike `vitrail_refgen::mesa::Mesa::render`, the context
//! lives across frames: steady-state frame times need it.
//!
//! llvmpipe reads `LP_NUM_THREADS` when its screen is created, so the process environment must
//! hold it before [`Llvmpipe::open`]; `vitrail bench` re-executes itself to set it.

use std::time::{Duration, Instant};

use khronos_egl as egl;
use vitrail_scene::{Loaded, Scene};

use crate::glfns::{Gl, enums as e};
use crate::harness::{Renderer, frame_time};
use crate::lines::Side;
use crate::refgen_target::MesaGl;

/// An initialised EGL display on Mesa.
pub struct Llvmpipe {
    egl: egl::DynamicInstance<egl::EGL1_5>,
    display: egl::Display,
    config: egl::Config,
}

impl Llvmpipe {
    /// Loads libEGL and initialises the surfaceless display.
    pub fn open() -> Result<Llvmpipe, String> {
        let (egl, display, config) = vitrail_refgen::mesa::open_surfaceless()?;
        Ok(Llvmpipe {
            egl,
            display,
            config,
        })
    }

    /// A renderer with its own context (made at `first_frame`).
    pub fn renderer(&self) -> LlvmpipeRenderer<'_> {
        LlvmpipeRenderer {
            mesa: self,
            ctx: None,
            target: None,
            loaded: None,
            size: [0, 0],
            rows: Vec::new(),
            version: String::new(),
            renderer: String::new(),
        }
    }
}

impl Drop for Llvmpipe {
    fn drop(&mut self) {
        let _ = self.egl.terminate(self.display);
    }
}

/// One llvmpipe context, current on the creating thread while it lives.
pub struct LlvmpipeRenderer<'a> {
    mesa: &'a Llvmpipe,
    ctx: Option<egl::Context>,
    target: Option<MesaGl>,
    loaded: Option<Loaded>,
    size: [u32; 2],
    rows: Vec<u8>,
    /// GL_VERSION and GL_RENDERER of the context (after `first_frame`).
    pub version: String,
    pub renderer: String,
}

fn gl_string(gl: &Gl, name: u32) -> String {
    // SAFETY: a context is current; glGetString returns NULL or a static NUL-terminated string.
    unsafe {
        let p = (gl.GetString)(name);
        if p.is_null() {
            return String::new();
        }
        std::ffi::CStr::from_ptr(p.cast())
            .to_string_lossy()
            .into_owned()
    }
}

impl LlvmpipeRenderer<'_> {
    fn make_context(&mut self, size: [u32; 2]) -> Result<(), String> {
        let m = self.mesa;
        let attribs = [
            egl::CONTEXT_MAJOR_VERSION,
            2,
            egl::CONTEXT_MINOR_VERSION,
            1,
            egl::CONTEXT_OPENGL_PROFILE_MASK,
            egl::CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
            egl::NONE,
        ];
        let ctx = m
            .egl
            .create_context(m.display, m.config, None, &attribs)
            .map_err(|err| format!("eglCreateContext (compatibility profile): {err}"))?;
        self.ctx = Some(ctx);
        m.egl
            .make_current(m.display, None, None, Some(ctx))
            .map_err(|err| format!("eglMakeCurrent (surfaceless): {err}"))?;
        let gl = Gl::load(|name| m.egl.get_proc_address(name))?;
        let (w, h) = (size[0] as i32, size[1] as i32);
        // SAFETY: the context `gl` was loaded from is current on this thread; names passed are
        // the ones GL just generated.
        unsafe {
            let (mut fbo, mut color, mut depth) = (0, 0, 0);
            (gl.GenFramebuffers)(1, &mut fbo);
            (gl.BindFramebuffer)(e::FRAMEBUFFER, fbo);
            (gl.GenRenderbuffers)(1, &mut color);
            (gl.BindRenderbuffer)(e::RENDERBUFFER, color);
            (gl.RenderbufferStorage)(e::RENDERBUFFER, e::RGBA8, w, h);
            (gl.FramebufferRenderbuffer)(
                e::FRAMEBUFFER,
                e::COLOR_ATTACHMENT0,
                e::RENDERBUFFER,
                color,
            );
            (gl.GenRenderbuffers)(1, &mut depth);
            (gl.BindRenderbuffer)(e::RENDERBUFFER, depth);
            (gl.RenderbufferStorage)(e::RENDERBUFFER, e::DEPTH_COMPONENT24, w, h);
            (gl.FramebufferRenderbuffer)(
                e::FRAMEBUFFER,
                e::DEPTH_ATTACHMENT,
                e::RENDERBUFFER,
                depth,
            );
            let status = (gl.CheckFramebufferStatus)(e::FRAMEBUFFER);
            if status != e::FRAMEBUFFER_COMPLETE {
                return Err(format!(
                    "llvmpipe: framebuffer {w}x{h} incomplete: status {status:#06x}"
                ));
            }
            (gl.PixelStorei)(e::PACK_ALIGNMENT, 1);
            (gl.PixelStorei)(e::UNPACK_ALIGNMENT, 4);
        }
        self.version = gl_string(&gl, e::VERSION);
        self.renderer = gl_string(&gl, e::RENDERER);
        self.size = size;
        self.rows = vec![0; (size[0] * size[1] * 4) as usize];
        self.target = Some(MesaGl { gl });
        Ok(())
    }

    fn read_back(&mut self) -> Result<(), String> {
        let gl = &self.target.as_ref().ok_or("llvmpipe: no context")?.gl;
        let [w, h] = self.size;
        // SAFETY: the context is current; `rows` holds w × h × 4 bytes and PACK_ALIGNMENT is 1.
        let err = unsafe {
            (gl.Finish)();
            (gl.ReadPixels)(
                0,
                0,
                w as i32,
                h as i32,
                e::RGBA,
                e::UNSIGNED_BYTE,
                self.rows.as_mut_ptr().cast(),
            );
            (gl.GetError)()
        };
        match err {
            0 => Ok(()),
            e => Err(format!("llvmpipe: GL error {e:#06x}")),
        }
    }
}

impl Renderer for LlvmpipeRenderer<'_> {
    fn side(&self) -> Side {
        Side::Llvmpipe
    }

    fn first_frame(&mut self, scene: &Scene) -> Result<Duration, String> {
        self.make_context(scene.desc.render.size)?;
        let target = self.target.as_mut().ok_or("llvmpipe: no context")?;
        let t0 = Instant::now();
        let loaded = vitrail_scene::init(scene, target).map_err(|e| e.to_string())?;
        vitrail_scene::draw(scene, &loaded, target, vitrail_scene::FrameTime::still());
        self.loaded = Some(loaded);
        self.read_back()?;
        Ok(t0.elapsed())
    }

    fn frame(&mut self, scene: &Scene, k: u32) -> Result<Duration, String> {
        let (Some(target), Some(loaded)) = (self.target.as_mut(), self.loaded.as_ref()) else {
            return Err("llvmpipe: frame before first_frame".into());
        };
        let t0 = Instant::now();
        vitrail_scene::draw(scene, loaded, target, frame_time(scene, k));
        self.read_back()?;
        Ok(t0.elapsed())
    }

    fn pixels(&self) -> &[u8] {
        &self.rows
    }
}

impl Drop for LlvmpipeRenderer<'_> {
    fn drop(&mut self) {
        let m = self.mesa;
        let _ = m.egl.make_current(m.display, None, None, None);
        if let Some(ctx) = self.ctx.take() {
            let _ = m.egl.destroy_context(m.display, ctx);
        }
    }
}
