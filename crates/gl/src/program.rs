//! Shader and program objects (GL 2.1 §2.15): sources, compilation and linking through
//! `vitrail-glsl`, info logs in the front end's gnu form, attribute bindings, and the kernels
//! built by the chosen [`Executor`]. A program lacking a stage is completed at draw time by a
//! generated fixed-function stage ([`crate::fixed`]).

use std::collections::HashMap;
use std::sync::Arc;

use vitrail_glsl::{Diagnostics, InterfaceTable, Options, Program, SourceUnit, Stage};
use vitrail_kernel::ProgramKernels;

use crate::consts as c;
use crate::error::{GlResult, invalid_enum, invalid_op, invalid_value};
use crate::{Context, Executor, N_VERTEX_ATTRIBS};

#[derive(Debug)]
pub(crate) struct ShaderObj {
    pub(crate) stage: Stage,
    pub(crate) source: Option<String>,
    pub(crate) compiled: bool,
    pub(crate) log: String,
    pub(crate) delete_pending: bool,
}

/// The result of a successful link: interface, kernels, uniform values.
#[derive(Debug)]
pub(crate) struct LinkedProgram {
    pub(crate) interface: InterfaceTable,
    /// Kernels when both stages come from the application.
    pub(crate) kernels: Option<ProgramKernels>,
    /// Source units of the application's stages (to complete a missing stage at draw time).
    pub(crate) vertex_units: Vec<SourceUnit>,
    pub(crate) fragment_units: Vec<SourceUnit>,
    pub(crate) options: Options,
    /// `location → (uniform index, array element)` (GL 2.1 §2.15.3).
    pub(crate) locations: Vec<(usize, u32)>,
    /// The uniform arena; written by `uniform*`.
    pub(crate) arena: Vec<u8>,
    /// Kernels of the fixed-function completions, by state key.
    pub(crate) completions: HashMap<crate::fixed::StageKey, Arc<crate::fixed::Built>>,
    /// Fragment kernels specialised for the texture state of draws (JIT programs that sample
    /// textures, both stages from the application); dropped with the link.
    pub(crate) spec: Option<SpecCache>,
}

/// Most specialised variants kept per program; later keys use the generic kernel.
pub(crate) const MAX_VARIANTS: usize = 8;

/// A program's specialisation cache: the fragment stage to compile again, and the variants
/// compiled so far by key (first come, first kept; `None`: the key failed to compile and uses
/// the generic kernel).
pub(crate) struct SpecCache {
    pub(crate) fragment: Box<vitrail_glsl::StageModule>,
    pub(crate) opts: vitrail_jit::JitOptions,
    pub(crate) variants: Vec<(vitrail_jit::Specialisation, Option<Arc<ProgramKernels>>)>,
}

impl std::fmt::Debug for SpecCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpecCache")
            .field("variants", &self.variants.len())
            .finish()
    }
}

#[derive(Debug, Default)]
pub(crate) struct ProgramObj {
    pub(crate) shaders: Vec<u32>,
    pub(crate) attrib_bindings: Vec<(String, u32)>,
    pub(crate) linked: Option<LinkedProgram>,
    pub(crate) link_status: bool,
    pub(crate) validate_status: bool,
    pub(crate) log: String,
    pub(crate) delete_pending: bool,
}

#[derive(Debug)]
pub(crate) enum Object {
    Shader(ShaderObj),
    Program(Box<ProgramObj>),
}

#[derive(Debug, Default)]
pub(crate) struct ProgramTable {
    pub(crate) objects: HashMap<u32, Object>,
    next_name: u32,
    pub(crate) current: u32,
    /// Compiler options for every compile and link (strict GLSL 1.10 off by default).
    pub(crate) strict: bool,
    /// JIT fragment kernels are not specialised for the draw's texture state (testing).
    pub(crate) no_specialise: bool,
}

impl ProgramTable {
    fn new_name(&mut self) -> u32 {
        self.next_name += 1;
        while self.objects.contains_key(&self.next_name) {
            self.next_name += 1;
        }
        self.next_name
    }

    pub(crate) fn program(&self, name: u32) -> Option<&ProgramObj> {
        match self.objects.get(&name) {
            Some(Object::Program(p)) => Some(p),
            _ => None,
        }
    }

    pub(crate) fn program_mut(&mut self, name: u32) -> Option<&mut ProgramObj> {
        match self.objects.get_mut(&name) {
            Some(Object::Program(p)) => Some(p),
            _ => None,
        }
    }
}

/// Kernels built for a program, and the fallbacks taken on the way (as warnings).
pub(crate) struct BuiltKernels {
    pub(crate) kernels: ProgramKernels,
    pub(crate) warnings: Vec<String>,
    /// The JIT options of the fragment kernel when the JIT compiled it.
    pub(crate) fragment_jit: Option<vitrail_jit::JitOptions>,
}

/// The JIT options of a fragment stage: 4 quads per call. A batch gathers quads of several
/// primitives, so it is full but at a tile's end, and the per-call work (uniform values,
/// prologue, the rasterizer's batch bookkeeping) is shared by more pixels. Measured in
/// instructions at 512x384, 1 thread, against 2 quads: trivial full-screen shader −12 %, Phong
/// 20k −0.9 %, jour/nuit −0.4 % (whole run); 64-iteration sin/cos −18 % time per frame.
fn fragment_options() -> vitrail_jit::JitOptions {
    vitrail_jit::JitOptions {
        quads: 4,
        ..vitrail_jit::JitOptions::default()
    }
}

/// Builds both kernels of a linked front-end program with `executor`; with the JIT, a stage
/// it cannot compile runs on the interpreter instead (DESIGN.md: never a crash, a warning).
pub(crate) fn build_kernels(
    executor: Executor,
    p: &Program,
    parallel: bool,
) -> Result<BuiltKernels, String> {
    let b = &p.interface.bindings;
    let iopts = vitrail_interp::InterpOptions::default();
    let interp_vs = || {
        vitrail_interp::vertex_kernel(&p.vertex.module, &p.vertex.info, b, &iopts)
            .map_err(|e| format!("vertex stage: {e}"))
    };
    let interp_fs = || {
        vitrail_interp::fragment_kernel(&p.fragment.module, &p.fragment.info, b, &iopts)
            .map_err(|e| format!("fragment stage: {e}"))
    };
    let mut warnings = Vec::new();
    let mut fragment_jit = None;
    let kernels = match executor {
        Executor::Interp => ProgramKernels {
            vertex: interp_vs()?,
            fragment: interp_fs()?,
        },
        Executor::Jit => {
            let jopts = vitrail_jit::JitOptions::default();
            let fs_opts = fragment_options();
            let jit_vs = || vitrail_jit::vertex_kernel(&p.vertex.module, &p.vertex.info, b, &jopts);
            let jit_fs =
                || vitrail_jit::fragment_kernel(&p.fragment.module, &p.fragment.info, b, &fs_opts);
            // The two stages compile independently: with a second thread to spare, the fragment
            // stage compiles beside the vertex stage (compile + first draw is what a new shader
            // pair waits for). Same kernels either way.
            let (vs, fs) = if parallel {
                std::thread::scope(|s| {
                    let fs = s.spawn(jit_fs);
                    let vs = jit_vs();
                    // A panic there is a compiler bug: it propagates as it would unthreaded.
                    let fs = fs.join().unwrap_or_else(|e| std::panic::resume_unwind(e));
                    (vs, fs)
                })
            } else {
                (jit_vs(), jit_fs())
            };
            let vertex = match vs {
                Ok(k) => k,
                Err(e) => {
                    warnings.push(format!("vertex stage runs on the interpreter: {e}"));
                    interp_vs()?
                }
            };
            let fragment = match fs {
                Ok(k) => {
                    fragment_jit = Some(fs_opts);
                    k
                }
                Err(e) => {
                    warnings.push(format!("fragment stage runs on the interpreter: {e}"));
                    interp_fs()?
                }
            };
            ProgramKernels { vertex, fragment }
        }
    };
    Ok(BuiltKernels {
        kernels,
        warnings,
        fragment_jit,
    })
}

fn log_of(d: &Diagnostics) -> String {
    d.to_string()
}

impl Context {
    pub(crate) fn compile_options(&self) -> Options {
        Options {
            strict: self.programs.strict,
            attrib_bindings: Vec::new(),
        }
    }

    /// Strict GLSL 1.10 (reject what the spec rejects) for shaders compiled from now on;
    /// lenient by default, like NVIDIA and Mesa's compatibility behaviour.
    pub fn set_strict_glsl(&mut self, strict: bool) {
        self.programs.strict = strict;
    }

    fn shader_mut(&mut self, call: &str, name: u32) -> GlResult<&mut ShaderObj> {
        match self.programs.objects.get_mut(&name) {
            Some(Object::Shader(s)) => Ok(s),
            Some(Object::Program(_)) => Err(invalid_op(
                call,
                format!("{name} is a program, not a shader"),
            )),
            None => Err(invalid_value(call, format!("no shader named {name}"))),
        }
    }

    pub(crate) fn program_obj(&mut self, call: &str, name: u32) -> GlResult<&mut ProgramObj> {
        match self.programs.objects.get_mut(&name) {
            Some(Object::Program(p)) => Ok(p),
            Some(Object::Shader(_)) => Err(invalid_op(
                call,
                format!("{name} is a shader, not a program"),
            )),
            None => Err(invalid_value(call, format!("no program named {name}"))),
        }
    }

    /// `glCreateShader`: `VERTEX_SHADER` or `FRAGMENT_SHADER`; 0 on error.
    pub fn create_shader(&mut self, ty: u32) -> u32 {
        if let Err(e) = self.not_in_begin("glCreateShader") {
            self.err.record(e);
            return 0;
        }
        let stage = match ty {
            c::VERTEX_SHADER => Stage::Vertex,
            c::FRAGMENT_SHADER => Stage::Fragment,
            _ => {
                self.err
                    .record(invalid_enum("glCreateShader", "shader type", ty));
                return 0;
            }
        };
        let name = self.programs.new_name();
        let obj = ShaderObj {
            stage,
            source: None,
            compiled: false,
            log: String::new(),
            delete_pending: false,
        };
        self.programs.objects.insert(name, Object::Shader(obj));
        name
    }

    /// `glShaderSource`: the strings are concatenated (GL 2.1 §2.15.1). `lengths`, as in GL,
    /// limits each string (`None`, or a negative entry, = the whole string).
    pub fn shader_source(&mut self, shader: u32, strings: &[&str], lengths: Option<&[i32]>) {
        if let Err(e) = self.not_in_begin("glShaderSource") {
            return self.err.record(e);
        }
        let call = "glShaderSource";
        let mut text = String::new();
        for (i, s) in strings.iter().enumerate() {
            let len = lengths.and_then(|l| l.get(i)).copied().unwrap_or(-1);
            if len < 0 {
                text.push_str(s);
            } else {
                // Cut at a character boundary at or below `len` bytes.
                let mut n = (len as usize).min(s.len());
                while !s.is_char_boundary(n) {
                    n -= 1;
                }
                text.push_str(&s[..n]);
            }
        }
        let r = self.shader_mut(call, shader).map(|s| s.source = Some(text));
        self.check(r);
    }

    /// `glCompileShader`: status and info log (the front end's diagnostics, gnu form).
    pub fn compile_shader(&mut self, shader: u32) {
        if let Err(e) = self.not_in_begin("glCompileShader") {
            return self.err.record(e);
        }
        let call = "glCompileShader";
        let opts = self.compile_options();
        let r = self.shader_mut(call, shader).map(|s| {
            let unit = SourceUnit {
                name: format!("shader {shader}"),
                text: s.source.clone().unwrap_or_default(),
            };
            match vitrail_glsl::compile_unit(s.stage, &unit, &opts) {
                Ok(warnings) => {
                    s.compiled = true;
                    s.log = log_of(&Diagnostics { items: warnings });
                }
                Err(d) => {
                    s.compiled = false;
                    s.log = log_of(&d);
                }
            }
        });
        self.check(r);
    }

    /// `glGetShaderiv`: SHADER_TYPE, DELETE_STATUS, COMPILE_STATUS, INFO_LOG_LENGTH,
    /// SHADER_SOURCE_LENGTH. 0 (and an error) for a bad name or pname.
    pub fn get_shader_iv(&mut self, shader: u32, pname: u32) -> i32 {
        let call = "glGetShaderiv";
        let r = self.shader_mut(call, shader).and_then(|s| {
            let with_nul = |t: &str| if t.is_empty() { 0 } else { t.len() as i32 + 1 };
            Ok(match pname {
                c::SHADER_TYPE => match s.stage {
                    Stage::Vertex => c::VERTEX_SHADER as i32,
                    Stage::Fragment => c::FRAGMENT_SHADER as i32,
                },
                c::DELETE_STATUS => s.delete_pending as i32,
                c::COMPILE_STATUS => s.compiled as i32,
                c::INFO_LOG_LENGTH => with_nul(&s.log),
                c::SHADER_SOURCE_LENGTH => s.source.as_deref().map_or(0, with_nul),
                _ => return Err(invalid_enum(call, "pname", pname)),
            })
        });
        self.check_value(r).unwrap_or(0)
    }

    /// `glGetShaderInfoLog`.
    pub fn get_shader_info_log(&mut self, shader: u32) -> String {
        let r = self
            .shader_mut("glGetShaderInfoLog", shader)
            .map(|s| s.log.clone());
        self.check_value(r).unwrap_or_default()
    }

    /// `glGetShaderSource`.
    pub fn get_shader_source(&mut self, shader: u32) -> String {
        let r = self
            .shader_mut("glGetShaderSource", shader)
            .map(|s| s.source.clone().unwrap_or_default());
        self.check_value(r).unwrap_or_default()
    }

    /// `glDeleteShader`: deferred while attached to a program. 0 is ignored.
    pub fn delete_shader(&mut self, shader: u32) {
        if let Err(e) = self.not_in_begin("glDeleteShader") {
            return self.err.record(e);
        }
        if shader == 0 {
            return;
        }
        let attached = self
            .programs
            .objects
            .values()
            .any(|o| matches!(o, Object::Program(p) if p.shaders.contains(&shader)));
        let r = self
            .shader_mut("glDeleteShader", shader)
            .map(|s| s.delete_pending = true);
        if r.is_ok() && !attached {
            self.programs.objects.remove(&shader);
        }
        self.check(r);
    }

    /// `glIsShader`.
    pub fn is_shader(&self, name: u32) -> bool {
        matches!(self.programs.objects.get(&name), Some(Object::Shader(_)))
    }

    /// `glCreateProgram`.
    pub fn create_program(&mut self) -> u32 {
        if let Err(e) = self.not_in_begin("glCreateProgram") {
            self.err.record(e);
            return 0;
        }
        let name = self.programs.new_name();
        self.programs
            .objects
            .insert(name, Object::Program(Box::default()));
        name
    }

    /// `glIsProgram`.
    pub fn is_program(&self, name: u32) -> bool {
        self.programs.program(name).is_some()
    }

    /// `glAttachShader`: INVALID_OPERATION if already attached.
    pub fn attach_shader(&mut self, program: u32, shader: u32) {
        if let Err(e) = self.not_in_begin("glAttachShader") {
            return self.err.record(e);
        }
        let call = "glAttachShader";
        let r = self.shader_mut(call, shader).map(|_| ()).and_then(|_| {
            let p = self.program_obj(call, program)?;
            if p.shaders.contains(&shader) {
                return Err(invalid_op(
                    call,
                    format!("shader {shader} is already attached"),
                ));
            }
            p.shaders.push(shader);
            Ok(())
        });
        self.check(r);
    }

    /// `glDetachShader`: a shader marked for deletion goes once detached everywhere.
    pub fn detach_shader(&mut self, program: u32, shader: u32) {
        if let Err(e) = self.not_in_begin("glDetachShader") {
            return self.err.record(e);
        }
        let call = "glDetachShader";
        let r = self
            .shader_mut(call, shader)
            .map(|s| s.delete_pending)
            .and_then(|pending| {
                let p = self.program_obj(call, program)?;
                let Some(i) = p.shaders.iter().position(|&s| s == shader) else {
                    return Err(invalid_op(
                        call,
                        format!("shader {shader} is not attached to program {program}"),
                    ));
                };
                p.shaders.remove(i);
                Ok(pending)
            });
        if let Some(true) = self.check_value(r) {
            self.collect_shader(shader);
        }
    }

    fn collect_shader(&mut self, shader: u32) {
        let attached = self
            .programs
            .objects
            .values()
            .any(|o| matches!(o, Object::Program(p) if p.shaders.contains(&shader)));
        if !attached {
            self.programs.objects.remove(&shader);
        }
    }

    /// `glGetAttachedShaders`.
    pub fn get_attached_shaders(&mut self, program: u32) -> Vec<u32> {
        let r = self
            .program_obj("glGetAttachedShaders", program)
            .map(|p| p.shaders.clone());
        self.check_value(r).unwrap_or_default()
    }

    /// `glBindAttribLocation`: applied at the next link. Names starting with `gl_` are
    /// INVALID_OPERATION, an index ≥ N_VERTEX_ATTRIBS INVALID_VALUE.
    pub fn bind_attrib_location(&mut self, program: u32, index: u32, name: &str) {
        if let Err(e) = self.not_in_begin("glBindAttribLocation") {
            return self.err.record(e);
        }
        let call = "glBindAttribLocation";
        if index as usize >= N_VERTEX_ATTRIBS {
            return self.err.record(invalid_value(
                call,
                format!("index {index} ≥ {N_VERTEX_ATTRIBS}"),
            ));
        }
        if name.starts_with("gl_") {
            return self
                .err
                .record(invalid_op(call, format!("`{name}` is a reserved name")));
        }
        let r = self.program_obj(call, program).map(|p| {
            p.attrib_bindings.retain(|(n, _)| n != name);
            p.attrib_bindings.push((name.to_string(), index));
        });
        self.check(r);
    }

    /// `glLinkProgram`. Stages with no attached shader are generated from the fixed-function
    /// state at draw time. The info log holds the front end's diagnostics.
    pub fn link_program(&mut self, program: u32) {
        let call = "glLinkProgram";
        let r = self
            .not_in_begin(call)
            .and_then(|_| self.program_obj(call, program).map(|_| ()));
        if let Err(e) = r {
            return self.err.record(e);
        }
        let outcome = self.link_impl(program);
        let is_current = self.programs.current == program;
        let Some(p) = self.programs.program_mut(program) else {
            return;
        };
        match outcome {
            Ok((linked, log)) => {
                p.linked = Some(linked);
                p.link_status = true;
                p.log = log;
            }
            Err(log) => {
                // GL 2.1 §2.15.2: a program in use keeps its executable after a failed relink.
                if !is_current {
                    p.linked = None;
                }
                p.link_status = false;
                p.log = log;
            }
        }
    }

    fn link_impl(&mut self, program: u32) -> Result<(LinkedProgram, String), String> {
        let p = self.programs.program(program).ok_or("no program")?;
        let mut vs = Vec::new();
        let mut fs = Vec::new();
        for &s in &p.shaders {
            let Some(Object::Shader(sh)) = self.programs.objects.get(&s) else {
                continue;
            };
            if !sh.compiled {
                return Err(format!("error: shader {s} is not compiled successfully\n"));
            }
            let unit = SourceUnit {
                name: format!("shader {s}"),
                text: sh.source.clone().unwrap_or_default(),
            };
            match sh.stage {
                Stage::Vertex => vs.push(unit),
                Stage::Fragment => fs.push(unit),
            }
        }
        if vs.is_empty() && fs.is_empty() {
            return Err("error: no shaders attached\n".into());
        }
        let mut options = self.compile_options();
        options.attrib_bindings = p.attrib_bindings.clone();
        // The missing stage, if any, as the fixed-function state is now.
        let (vs_full, fs_full) = self.complete_stages(&vs, &fs);
        let parallel = self.renderer.threads() > 1;
        let linked = vitrail_glsl::link_program_threads(&vs_full, &fs_full, &options, parallel)
            .map_err(|d| log_of(&d))?;
        let mut log = log_of(&Diagnostics {
            items: linked.warnings.clone(),
        });
        let fragment_jit;
        let kernels = match build_kernels(self.executor, &linked, parallel) {
            Ok(k) => {
                for w in &k.warnings {
                    log.push_str(&format!("warning: {w}\n"));
                    self.warnings.push(format!("program {program}: {w}"));
                }
                fragment_jit = k.fragment_jit;
                Some(k.kernels)
            }
            Err(e) => {
                return Err(format!("error: {e}\n"));
            }
        };
        // A completed program is linked again at draw time for the fixed-function state then
        // (and cached per state key); this link checks it and fixes the interface.
        let complete = vs.is_empty() || fs.is_empty();
        let samples = linked
            .interface
            .bindings
            .entries
            .iter()
            .any(|(_, t)| matches!(t, vitrail_kernel::BindingTarget::Texture { .. }));
        let spec = match fragment_jit {
            Some(opts) if samples && !complete => Some(SpecCache {
                fragment: Box::new(linked.fragment),
                opts,
                variants: Vec::new(),
            }),
            _ => None,
        };
        let interface = linked.interface;
        let arena = initial_arena(&interface);
        let locations = uniform_locations(&interface);
        if !log.is_empty() && !log.ends_with('\n') {
            log.push('\n');
        }
        Ok((
            LinkedProgram {
                interface,
                kernels: if complete { None } else { kernels },
                vertex_units: vs,
                fragment_units: fs,
                options,
                locations,
                arena,
                completions: HashMap::new(),
                spec,
            },
            log,
        ))
    }

    /// `glUseProgram`: 0 returns to the fixed-function pipeline. INVALID_OPERATION for a
    /// program that is not linked.
    pub fn use_program(&mut self, program: u32) {
        let call = "glUseProgram";
        let r = self.not_in_begin(call).and_then(|_| {
            if program != 0 {
                let p = self.program_obj(call, program)?;
                if !p.link_status || p.linked.is_none() {
                    return Err(invalid_op(call, format!("program {program} is not linked")));
                }
            }
            let old = self.programs.current;
            self.programs.current = program;
            if old != program {
                self.collect_program(old);
            }
            Ok(())
        });
        self.check(r);
    }

    fn collect_program(&mut self, program: u32) {
        let pending = self
            .programs
            .program(program)
            .is_some_and(|p| p.delete_pending);
        if pending
            && self.programs.current != program
            && let Some(Object::Program(p)) = self.programs.objects.remove(&program)
        {
            {
                for s in p.shaders {
                    let pending = matches!(self.programs.objects.get(&s), Some(Object::Shader(sh)) if sh.delete_pending);
                    if pending {
                        self.collect_shader(s);
                    }
                }
            }
        }
    }

    /// `glDeleteProgram`: deferred while in use. 0 is ignored.
    pub fn delete_program(&mut self, program: u32) {
        if let Err(e) = self.not_in_begin("glDeleteProgram") {
            return self.err.record(e);
        }
        if program == 0 {
            return;
        }
        let r = self
            .program_obj("glDeleteProgram", program)
            .map(|p| p.delete_pending = true);
        self.check(r);
        self.collect_program(program);
    }

    /// `glValidateProgram`: valid when linked and every sampler of a different type uses a
    /// different unit (GL 2.1 §2.15.4).
    pub fn validate_program(&mut self, program: u32) {
        if let Err(e) = self.not_in_begin("glValidateProgram") {
            return self.err.record(e);
        }
        let r = self.program_obj("glValidateProgram", program).map(|p| {
            let ok = p.link_status && p.linked.as_ref().is_some_and(samplers_consistent);
            p.validate_status = ok;
            if !ok {
                p.log.push_str(
                    "error: program is not linked, or two sampler types share a texture unit\n",
                );
            }
        });
        self.check(r);
    }

    /// `glGetProgramiv`: DELETE_STATUS, LINK_STATUS, VALIDATE_STATUS, INFO_LOG_LENGTH,
    /// ATTACHED_SHADERS, ACTIVE_UNIFORMS, ACTIVE_UNIFORM_MAX_LENGTH, ACTIVE_ATTRIBUTES,
    /// ACTIVE_ATTRIBUTE_MAX_LENGTH.
    pub fn get_program_iv(&mut self, program: u32, pname: u32) -> i32 {
        let call = "glGetProgramiv";
        let r = self.program_obj(call, program).and_then(|p| {
            let uniforms = p
                .linked
                .as_ref()
                .map(active_uniform_names)
                .unwrap_or_default();
            let attribs = p
                .linked
                .as_ref()
                .map(|l| {
                    l.interface
                        .attributes
                        .iter()
                        .map(|a| a.name.clone())
                        .collect::<Vec<_>>()
                })
                .unwrap_or_default();
            let max_len = |v: &[String]| v.iter().map(|n| n.len() as i32 + 1).max().unwrap_or(0);
            Ok(match pname {
                c::DELETE_STATUS => p.delete_pending as i32,
                c::LINK_STATUS => p.link_status as i32,
                c::VALIDATE_STATUS => p.validate_status as i32,
                c::INFO_LOG_LENGTH => {
                    if p.log.is_empty() {
                        0
                    } else {
                        p.log.len() as i32 + 1
                    }
                }
                c::ATTACHED_SHADERS => p.shaders.len() as i32,
                c::ACTIVE_UNIFORMS => uniforms.len() as i32,
                c::ACTIVE_UNIFORM_MAX_LENGTH => max_len(&uniforms),
                c::ACTIVE_ATTRIBUTES => attribs.len() as i32,
                c::ACTIVE_ATTRIBUTE_MAX_LENGTH => max_len(&attribs),
                _ => return Err(invalid_enum(call, "pname", pname)),
            })
        });
        self.check_value(r).unwrap_or(0)
    }

    /// `glGetProgramInfoLog`.
    pub fn get_program_info_log(&mut self, program: u32) -> String {
        let r = self
            .program_obj("glGetProgramInfoLog", program)
            .map(|p| p.log.clone());
        self.check_value(r).unwrap_or_default()
    }

    /// `glGetAttribLocation`: -1 for an unknown name or a `gl_` built-in; INVALID_OPERATION if
    /// the program is not linked.
    pub fn get_attrib_location(&mut self, program: u32, name: &str) -> i32 {
        let call = "glGetAttribLocation";
        let r = self.program_obj(call, program).and_then(|p| {
            let l = p
                .linked
                .as_ref()
                .filter(|_| p.link_status)
                .ok_or_else(|| invalid_op(call, "program is not linked"))?;
            Ok(l.interface
                .attributes
                .iter()
                .find(|a| a.name == name && !a.builtin && !name.starts_with("gl_"))
                .map_or(-1, |a| a.location as i32))
        });
        self.check_value(r).unwrap_or(-1)
    }

    /// `glGetActiveAttrib`: (size, type, name) of active attribute `index`, built-ins included.
    pub fn get_active_attrib(&mut self, program: u32, index: u32) -> Option<(i32, u32, String)> {
        let call = "glGetActiveAttrib";
        let r = self.program_obj(call, program).and_then(|p| {
            let l = p
                .linked
                .as_ref()
                .ok_or_else(|| invalid_op(call, "program is not linked"))?;
            let a = l
                .interface
                .attributes
                .get(index as usize)
                .ok_or_else(|| invalid_value(call, format!("index {index}")))?;
            Ok((1, crate::uniform::gl_type_enum(a.ty), a.name.clone()))
        });
        self.check_value(r)
    }
}

fn samplers_consistent(l: &LinkedProgram) -> bool {
    let mut seen: HashMap<i32, vitrail_kernel::SamplerKind> = HashMap::new();
    for u in &l.interface.uniforms {
        if let vitrail_glsl::GlslType::Sampler(kind) = u.ty {
            if !u.active {
                continue;
            }
            let n = u.array_len.unwrap_or(1);
            for e in 0..n {
                let off = (u.offset + e * u.stride) as usize;
                let Some(b) = l.arena.get(off..off + 4) else {
                    continue;
                };
                let unit = i32::from_ne_bytes([b[0], b[1], b[2], b[3]]);
                if *seen.entry(unit).or_insert(kind) != kind {
                    return false;
                }
            }
        }
    }
    true
}

/// Active uniform names as `glGetActiveUniform` reports them (arrays as `a[0]`).
pub(crate) fn active_uniform_names(l: &LinkedProgram) -> Vec<String> {
    l.interface
        .uniforms
        .iter()
        .filter(|u| u.active)
        .map(|u| {
            if u.array_len.is_some() {
                format!("{}[0]", u.name)
            } else {
                u.name.clone()
            }
        })
        .collect()
}

fn initial_arena(i: &InterfaceTable) -> Vec<u8> {
    let mut arena = vec![0u8; i.arena_size as usize];
    for u in &i.uniforms {
        if let Some(words) = &u.default_value {
            for (k, w) in words.iter().enumerate() {
                let at = u.offset as usize + 4 * k;
                if let Some(dst) = arena.get_mut(at..at + 4) {
                    dst.copy_from_slice(&w.to_ne_bytes());
                }
            }
        }
    }
    arena
}

/// One location per element of every active uniform, in interface order.
fn uniform_locations(i: &InterfaceTable) -> Vec<(usize, u32)> {
    let mut out = Vec::new();
    for (k, u) in i.uniforms.iter().enumerate() {
        if !u.active {
            continue;
        }
        for e in 0..u.array_len.unwrap_or(1) {
            out.push((k, e));
        }
    }
    out
}

impl Context {
    /// Turns the specialisation of JIT fragment kernels for the draw's texture state on (the
    /// default) or off; off, every draw runs the generic kernel. Output does not depend on it.
    pub fn set_jit_specialisation(&mut self, on: bool) {
        self.programs.no_specialise = !on;
    }

    /// Specialised fragment-kernel variants `program` holds (debugging and tests): 0 for a
    /// program that is not linked, not JIT-compiled or samples no texture.
    pub fn program_variant_count(&self, program: u32) -> usize {
        self.programs
            .program(program)
            .and_then(|p| p.linked.as_ref())
            .and_then(|l| l.spec.as_ref())
            .map_or(0, |s| s.variants.iter().filter(|v| v.1.is_some()).count())
    }

    /// The kernels for a draw of the current program with texture `units`: a specialised
    /// variant for the current sampler units and texture classes (compiled on the first draw
    /// with that key), or `None` to run `res` as resolved (the generic kernels).
    pub(crate) fn specialised_kernels(
        &mut self,
        res_fragment: &Arc<dyn vitrail_kernel::FragmentKernel>,
        units: &[vitrail_kernel::texture::TextureUnit],
    ) -> Option<Arc<ProgramKernels>> {
        if self.programs.no_specialise {
            return None;
        }
        let current = self.programs.current;
        let l = self.programs.program_mut(current)?.linked.as_mut()?;
        let k = l.kernels.as_ref()?;
        // Only the program's own kernels (not a fixed-function completion) are specialised.
        if !Arc::ptr_eq(&k.fragment, res_fragment) {
            return None;
        }
        let spec = l.spec.as_mut()?;
        let mut key = vitrail_jit::Specialisation::default();
        for &(binding, target) in &l.interface.bindings.entries {
            let vitrail_kernel::BindingTarget::Texture { unit_offset, kind } = target else {
                continue;
            };
            let off = unit_offset as usize;
            let bytes = l.arena.get(off..off + 4)?;
            let unit = i32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]);
            // A unit out of range keeps the generic kernel (it samples (0, 0, 0, 1) there).
            let unit = usize::try_from(unit).ok().filter(|&u| u < units.len())?;
            key.textures.push(vitrail_jit::SpecTexture {
                binding,
                unit: unit as u32,
                class: vitrail_kernel::texture::texture_class(units.get(unit), kind),
            });
        }
        if let Some((_, v)) = spec.variants.iter().find(|(k, _)| *k == key) {
            return v.clone();
        }
        if spec.variants.len() >= MAX_VARIANTS {
            return None;
        }
        let fragment = vitrail_jit::fragment_kernel_specialised(
            &spec.fragment.module,
            &spec.fragment.info,
            &l.interface.bindings,
            &spec.opts,
            &key,
        )
        .ok()
        .map(|fragment| {
            Arc::new(ProgramKernels {
                vertex: k.vertex.clone(),
                fragment,
            })
        });
        spec.variants.push((key, fragment.clone()));
        fragment
    }
}
