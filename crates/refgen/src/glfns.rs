//! The GL entry points the reference generator calls, loaded at run time through
//! `eglGetProcAddress` (Mesa implements EGL_KHR_get_all_proc_addresses, so core GL 1.x entry
//! points such as `glLightfv` resolve too). Nothing here links libGL: CI builds without Mesa.

use std::ffi::c_void;

macro_rules! gl_fns {
    ($($field:ident = $name:literal : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// Function pointers of one GL implementation (C signatures of the Khronos `gl.h`).
        #[allow(non_snake_case, reason = "fields are the GL entry points' names")]
        pub struct Gl {
            $(pub $field: unsafe extern "system" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Gl {
            /// Resolves every entry point; the error names the first one missing.
            pub fn load(
                get: impl Fn(&str) -> Option<extern "system" fn()>,
            ) -> Result<Gl, String> {
                Ok(Gl {
                    $($field: {
                        let f = get($name)
                            .ok_or_else(|| format!("eglGetProcAddress(\"{}\") returned NULL", $name))?;
                        // SAFETY: `f` is the address of the GL entry point `$name`, whose C
                        // prototype (gl.h / glext.h) is the signature transmuted to here.
                        unsafe {
                            std::mem::transmute::<
                                extern "system" fn(),
                                unsafe extern "system" fn($($arg),*) $(-> $ret)?,
                            >(f)
                        }
                    },)*
                })
            }
        }
    };
}

type P = *const c_void;

gl_fns! {
    Viewport = "glViewport": fn(i32, i32, i32, i32);
    ClearColor = "glClearColor": fn(f32, f32, f32, f32);
    Clear = "glClear": fn(u32);
    Enable = "glEnable": fn(u32);
    Disable = "glDisable": fn(u32);
    CullFace = "glCullFace": fn(u32);
    BlendFunc = "glBlendFunc": fn(u32, u32);
    BlendEquation = "glBlendEquation": fn(u32);
    DepthFunc = "glDepthFunc": fn(u32);
    DepthMask = "glDepthMask": fn(u8);
    ShadeModel = "glShadeModel": fn(u32);
    PointSize = "glPointSize": fn(f32);
    LineWidth = "glLineWidth": fn(f32);
    TexEnvi = "glTexEnvi": fn(u32, u32, i32);
    TexEnvfv = "glTexEnvfv": fn(u32, u32, *const f32);
    MatrixMode = "glMatrixMode": fn(u32);
    LoadIdentity = "glLoadIdentity": fn();
    PushMatrix = "glPushMatrix": fn();
    PopMatrix = "glPopMatrix": fn();
    MultMatrixd = "glMultMatrixd": fn(*const f64);
    Ortho = "glOrtho": fn(f64, f64, f64, f64, f64, f64);
    Translatef = "glTranslatef": fn(f32, f32, f32);
    Rotatef = "glRotatef": fn(f32, f32, f32, f32);
    Scalef = "glScalef": fn(f32, f32, f32);
    Lightfv = "glLightfv": fn(u32, u32, *const f32);
    LightModelfv = "glLightModelfv": fn(u32, *const f32);
    Materialfv = "glMaterialfv": fn(u32, u32, *const f32);
    Color4f = "glColor4f": fn(f32, f32, f32, f32);
    Normal3f = "glNormal3f": fn(f32, f32, f32);
    MultiTexCoord4f = "glMultiTexCoord4f": fn(u32, f32, f32, f32, f32);
    CreateShader = "glCreateShader": fn(u32) -> u32;
    ShaderSource = "glShaderSource": fn(u32, i32, *const *const u8, *const i32);
    CompileShader = "glCompileShader": fn(u32);
    GetShaderiv = "glGetShaderiv": fn(u32, u32, *mut i32);
    GetShaderInfoLog = "glGetShaderInfoLog": fn(u32, i32, *mut i32, *mut u8);
    CreateProgram = "glCreateProgram": fn() -> u32;
    AttachShader = "glAttachShader": fn(u32, u32);
    LinkProgram = "glLinkProgram": fn(u32);
    GetProgramiv = "glGetProgramiv": fn(u32, u32, *mut i32);
    GetProgramInfoLog = "glGetProgramInfoLog": fn(u32, i32, *mut i32, *mut u8);
    UseProgram = "glUseProgram": fn(u32);
    GetActiveUniform = "glGetActiveUniform": fn(u32, u32, i32, *mut i32, *mut i32, *mut u32, *mut u8);
    GetUniformLocation = "glGetUniformLocation": fn(u32, *const u8) -> i32;
    Uniform1fv = "glUniform1fv": fn(i32, i32, *const f32);
    Uniform2fv = "glUniform2fv": fn(i32, i32, *const f32);
    Uniform3fv = "glUniform3fv": fn(i32, i32, *const f32);
    Uniform4fv = "glUniform4fv": fn(i32, i32, *const f32);
    Uniform1iv = "glUniform1iv": fn(i32, i32, *const i32);
    Uniform2iv = "glUniform2iv": fn(i32, i32, *const i32);
    Uniform3iv = "glUniform3iv": fn(i32, i32, *const i32);
    Uniform4iv = "glUniform4iv": fn(i32, i32, *const i32);
    UniformMatrix2fv = "glUniformMatrix2fv": fn(i32, i32, u8, *const f32);
    UniformMatrix3fv = "glUniformMatrix3fv": fn(i32, i32, u8, *const f32);
    UniformMatrix4fv = "glUniformMatrix4fv": fn(i32, i32, u8, *const f32);
    GenBuffers = "glGenBuffers": fn(i32, *mut u32);
    BindBuffer = "glBindBuffer": fn(u32, u32);
    BufferData = "glBufferData": fn(u32, isize, P, u32);
    EnableClientState = "glEnableClientState": fn(u32);
    DisableClientState = "glDisableClientState": fn(u32);
    ClientActiveTexture = "glClientActiveTexture": fn(u32);
    VertexPointer = "glVertexPointer": fn(i32, u32, i32, P);
    NormalPointer = "glNormalPointer": fn(u32, i32, P);
    ColorPointer = "glColorPointer": fn(i32, u32, i32, P);
    TexCoordPointer = "glTexCoordPointer": fn(i32, u32, i32, P);
    DrawArrays = "glDrawArrays": fn(u32, i32, i32);
    DrawElements = "glDrawElements": fn(u32, i32, u32, P);
    GenTextures = "glGenTextures": fn(i32, *mut u32);
    ActiveTexture = "glActiveTexture": fn(u32);
    BindTexture = "glBindTexture": fn(u32, u32);
    TexImage2D = "glTexImage2D": fn(u32, i32, i32, i32, i32, i32, u32, u32, P);
    TexParameteri = "glTexParameteri": fn(u32, u32, i32);
    GenerateMipmap = "glGenerateMipmap": fn(u32);
    GetString = "glGetString": fn(u32) -> *const u8;
    GetError = "glGetError": fn() -> u32;
    GenFramebuffers = "glGenFramebuffers": fn(i32, *mut u32);
    BindFramebuffer = "glBindFramebuffer": fn(u32, u32);
    GenRenderbuffers = "glGenRenderbuffers": fn(i32, *mut u32);
    BindRenderbuffer = "glBindRenderbuffer": fn(u32, u32);
    RenderbufferStorage = "glRenderbufferStorage": fn(u32, u32, i32, i32);
    FramebufferRenderbuffer = "glFramebufferRenderbuffer": fn(u32, u32, u32, u32);
    CheckFramebufferStatus = "glCheckFramebufferStatus": fn(u32) -> u32;
    ReadPixels = "glReadPixels": fn(i32, i32, i32, i32, u32, u32, *mut c_void);
    PixelStorei = "glPixelStorei": fn(u32, i32);
    Finish = "glFinish": fn();
}

/// GL enumerants the generator itself needs (the loader's are in `vitrail_scene::target::glenum`).
pub mod enums {
    pub const FLOAT: u32 = 0x1406;
    pub const UNSIGNED_INT: u32 = 0x1405;
    pub const UNSIGNED_BYTE: u32 = 0x1401;
    pub const RGBA: u32 = 0x1908;
    pub const RGBA8: u32 = 0x8058;
    pub const DEPTH_COMPONENT24: u32 = 0x81A6;
    pub const FRAMEBUFFER: u32 = 0x8D40;
    pub const RENDERBUFFER: u32 = 0x8D41;
    pub const COLOR_ATTACHMENT0: u32 = 0x8CE0;
    pub const DEPTH_ATTACHMENT: u32 = 0x8D00;
    pub const FRAMEBUFFER_COMPLETE: u32 = 0x8CD5;
    pub const VERTEX_SHADER: u32 = 0x8B31;
    pub const FRAGMENT_SHADER: u32 = 0x8B30;
    pub const COMPILE_STATUS: u32 = 0x8B81;
    pub const LINK_STATUS: u32 = 0x8B82;
    pub const INFO_LOG_LENGTH: u32 = 0x8B84;
    pub const ACTIVE_UNIFORMS: u32 = 0x8B86;
    pub const VERSION: u32 = 0x1F02;
    pub const RENDERER: u32 = 0x1F01;
    pub const PACK_ALIGNMENT: u32 = 0x0D05;
    pub const UNPACK_ALIGNMENT: u32 = 0x0CF5;
}
