//! Mesa llvmpipe through EGL surfaceless (EGL_MESA_platform_surfaceless) with a GL
//! compatibility-profile context and an RGBA8 + DEPTH24 framebuffer object of the scene's size.
//! libEGL is opened at run time (`dlopen`), so nothing links against Mesa.

use khronos_egl as egl;
use vitrail_compare::Image;
use vitrail_scene::{FrameTime, Scene};

use crate::glfns::{Gl, enums as e};
use crate::target::MesaGl;

/// EGL_PLATFORM_SURFACELESS_MESA (EGL_MESA_platform_surfaceless).
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;

/// An initialised EGL display on Mesa.
pub struct Mesa {
    egl: egl::DynamicInstance<egl::EGL1_5>,
    display: egl::Display,
    config: egl::Config,
}

/// One reference rendering.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// Rows top to bottom, alpha forced to 255 like `vitrail render`.
    pub image: Image,
    pub gl_version: String,
    pub gl_renderer: String,
}

/// Loads libEGL and initialises the surfaceless display with a config that renders OpenGL
/// (also used by the benchmarks, whose contexts live across frames).
pub fn open_surfaceless()
-> Result<(egl::DynamicInstance<egl::EGL1_5>, egl::Display, egl::Config), String> {
    // SAFETY: libEGL.so.1 is the Khronos EGL library; its symbols have the EGL 1.5
    // prototypes khronos-egl declares.
    let egl = unsafe { egl::DynamicInstance::<egl::EGL1_5>::load_required() }.map_err(|err| {
        format!(
            "cannot load libEGL ({err}); install Mesa: apt-get install -y libegl-mesa0 libegl-dev libgl1-mesa-dri"
        )
    })?;
    // SAFETY: the surfaceless platform takes EGL_DEFAULT_DISPLAY as its native display.
    let display = unsafe {
        egl.get_platform_display(
            PLATFORM_SURFACELESS_MESA,
            egl::DEFAULT_DISPLAY,
            &[egl::ATTRIB_NONE],
        )
    }
    .map_err(|err| format!("eglGetPlatformDisplay(SURFACELESS_MESA): {err}"))?;
    egl.initialize(display)
        .map_err(|err| format!("eglInitialize: {err}"))?;
    egl.bind_api(egl::OPENGL_API)
        .map_err(|err| format!("eglBindAPI(EGL_OPENGL_API): {err}"))?;
    let config = egl
        .choose_first_config(
            display,
            // SURFACE_TYPE defaults to WINDOW_BIT (EGL 1.5 table 3.4), which surfaceless lacks.
            &[
                egl::SURFACE_TYPE,
                egl::PBUFFER_BIT,
                egl::RENDERABLE_TYPE,
                egl::OPENGL_BIT,
                egl::NONE,
            ],
        )
        .map_err(|err| format!("eglChooseConfig: {err}"))?
        .ok_or("eglChooseConfig: no config renders OpenGL")?;
    Ok((egl, display, config))
}

impl Mesa {
    /// Loads libEGL and initialises the surfaceless display.
    ///
    /// Sets Mesa's driconf option `allow_glsl_120_subset_in_110` (unless the environment sets
    /// it): vitrail's default lenient mode accepts what that option accepts (DESIGN.md), and the
    /// course shaders rely on it (`1-eclaire`). Call it before other threads exist.
    pub fn open() -> Result<Mesa, String> {
        if std::env::var_os("allow_glsl_120_subset_in_110").is_none() {
            // SAFETY: called at start-up before any thread is spawned (the binary's first
            // action; the documented contract for library users), so no concurrent getenv.
            unsafe { std::env::set_var("allow_glsl_120_subset_in_110", "true") };
        }
        let (egl, display, config) = open_surfaceless()?;
        Ok(Mesa {
            egl,
            display,
            config,
        })
    }

    /// Renders frame 0 of `scene` in a fresh context (so no state leaks between scenes).
    pub fn render(&self, scene: &Scene) -> Result<Rendered, String> {
        // A 2.1-or-later compatibility profile: every GL 2.1 entry point is there.
        let attribs = [
            egl::CONTEXT_MAJOR_VERSION,
            2,
            egl::CONTEXT_MINOR_VERSION,
            1,
            egl::CONTEXT_OPENGL_PROFILE_MASK,
            egl::CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
            egl::NONE,
        ];
        let ctx = self
            .egl
            .create_context(self.display, self.config, None, &attribs)
            .map_err(|err| format!("eglCreateContext (compatibility profile): {err}"))?;
        let result = self
            .egl
            .make_current(self.display, None, None, Some(ctx))
            .map_err(|err| format!("eglMakeCurrent (surfaceless): {err}"))
            .and_then(|()| {
                let gl = Gl::load(|name| self.egl.get_proc_address(name))?;
                render_current(gl, scene)
            });
        let _ = self.egl.make_current(self.display, None, None, None);
        let _ = self.egl.destroy_context(self.display, ctx);
        result
    }
}

impl Drop for Mesa {
    fn drop(&mut self) {
        let _ = self.egl.terminate(self.display);
    }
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

fn render_current(gl: Gl, scene: &Scene) -> Result<Rendered, String> {
    let [w, h] = scene.desc.render.size;
    let (wi, hi) = (w as i32, h as i32);
    // SAFETY: the context `gl` was loaded from is current on this thread; names passed are the
    // ones GL just generated.
    unsafe {
        let (mut fbo, mut color, mut depth) = (0, 0, 0);
        (gl.GenFramebuffers)(1, &mut fbo);
        (gl.BindFramebuffer)(e::FRAMEBUFFER, fbo);
        (gl.GenRenderbuffers)(1, &mut color);
        (gl.BindRenderbuffer)(e::RENDERBUFFER, color);
        (gl.RenderbufferStorage)(e::RENDERBUFFER, e::RGBA8, wi, hi);
        (gl.FramebufferRenderbuffer)(e::FRAMEBUFFER, e::COLOR_ATTACHMENT0, e::RENDERBUFFER, color);
        (gl.GenRenderbuffers)(1, &mut depth);
        (gl.BindRenderbuffer)(e::RENDERBUFFER, depth);
        (gl.RenderbufferStorage)(e::RENDERBUFFER, e::DEPTH_COMPONENT24, wi, hi);
        (gl.FramebufferRenderbuffer)(e::FRAMEBUFFER, e::DEPTH_ATTACHMENT, e::RENDERBUFFER, depth);
        let status = (gl.CheckFramebufferStatus)(e::FRAMEBUFFER);
        if status != e::FRAMEBUFFER_COMPLETE {
            return Err(format!(
                "framebuffer {w}x{h} incomplete: status {status:#06x}"
            ));
        }
        (gl.PixelStorei)(e::PACK_ALIGNMENT, 1);
        (gl.PixelStorei)(e::UNPACK_ALIGNMENT, 4);
    }
    let gl_version = gl_string(&gl, e::VERSION);
    let gl_renderer = gl_string(&gl, e::RENDERER);
    let mut target = MesaGl { gl };
    vitrail_scene::render(scene, &mut target, FrameTime::still()).map_err(|err| err.to_string())?;
    let gl = target.gl;
    let mut rows = vec![0u8; (w * h * 4) as usize];
    // SAFETY: as above; `rows` holds w × h × 4 bytes and PACK_ALIGNMENT is 1.
    let err = unsafe {
        (gl.Finish)();
        (gl.ReadPixels)(
            0,
            0,
            wi,
            hi,
            e::RGBA,
            e::UNSIGNED_BYTE,
            rows.as_mut_ptr().cast(),
        );
        (gl.GetError)()
    };
    if err != 0 {
        return Err(format!("GL error {err:#06x} while rendering"));
    }
    // GL rows are bottom-up (GL 2.1 §4.3.1); PNG rows top-down.
    let row = (w * 4) as usize;
    let mut rgba: Vec<u8> = rows.chunks_exact(row).rev().flatten().copied().collect();
    rgba.iter_mut().skip(3).step_by(4).for_each(|a| *a = 255);
    let image = Image::new(w, h, rgba).ok_or("read-back size")?;
    Ok(Rendered {
        image,
        gl_version,
        gl_renderer,
    })
}
