//! The course listings (chapter 5, `seed/chapitre5-rendu-projectif-opengl.md`) written call
//! for call against [`Context`], as library functions so the examples and the golden-image
//! tests run the same code. Each `init_*`/`draw_*` mirrors one listing; the few lines the
//! course leaves to its helper classes (view setup, sphere mesh, texture loading, filters) are
//! marked as such.

use crate::{self as gl, Context};

const ESSAI_VERT: &str = include_str!("../../../shaders/course/essai.vert");
const ESSAI_FRAG: &str = include_str!("../../../shaders/course/essai.frag");
const INTERPOLATION_VERT: &str = include_str!("../../../shaders/course/interpolation.vert");
const INTERPOLATION_FRAG: &str = include_str!("../../../shaders/course/interpolation.frag");
const DIFFUS_VERT: &str = include_str!("../../../shaders/course/diffus.vert");
const DIFFUS_FRAG: &str = include_str!("../../../shaders/course/diffus.frag");
const PHONG_VERT: &str = include_str!("../../../shaders/course/phong.vert");
const PHONG_FRAG: &str = include_str!("../../../shaders/course/phong.frag");
const DILATATION_VERT: &str = include_str!("../../../shaders/course/dilatation.vert");
const DILATATION_FRAG: &str = include_str!("../../../shaders/course/dilatation.frag");
const TEXTURE_VERT: &str = include_str!("../../../shaders/course/texture.vert");
const TEXTURE_FRAG: &str = include_str!("../../../shaders/course/texture.frag");
const JOUR_NUIT_VERT: &str = include_str!("../../../shaders/course/jourNuit.vert");
const JOUR_NUIT_FRAG: &str = include_str!("../../../shaders/course/jourNuit.frag");

/// A course example: draws into the context it is given.
pub type Example = fn(&mut Context);

/// Every example: its name (PNG file stem) and its drawing function.
pub const EXAMPLES: &[(&str, Example)] = &[
    ("square_immediate", square_immediate),
    ("square_buffer", square_buffer),
    ("interpolation", interpolation),
    ("cube_strips", cube_strips),
    ("cube_triangles", cube_triangles),
    ("gouraud_sphere", gouraud_sphere),
    ("phong_sphere", phong_sphere),
    ("dilatation", dilatation),
    ("textured_square", textured_square),
    ("day_night", day_night),
];

/// The course's `create()` (« Compilation et activation d'un shader »), with the sources
/// given directly instead of `readFile`. Returns the program id.
pub fn create(gl: &mut Context, vert: &str, frag: &str) -> u32 {
    let program_id = gl.create_program();

    let vertex_id = gl.create_shader(gl::VERTEX_SHADER);
    let fragment_id = gl.create_shader(gl::FRAGMENT_SHADER);

    gl.attach_shader(program_id, vertex_id);
    gl.attach_shader(program_id, fragment_id);

    gl.shader_source(vertex_id, &[vert], None);
    gl.shader_source(fragment_id, &[frag], None);

    gl.compile_shader(vertex_id);
    gl.compile_shader(fragment_id);

    gl.link_program(program_id);
    program_id
}

/// View setup (not a course listing): the 2D listings use coordinates in [-1, 1]; an
/// orthographic projection of [-1.5, 1.5]² keeps a margin of background around them.
fn setup_2d(gl: &mut Context, clear: [f32; 4]) {
    gl.clear_color(clear[0], clear[1], clear[2], clear[3]);
    gl.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    gl.matrix_mode(gl::PROJECTION);
    gl.load_identity();
    gl.ortho(-1.5, 1.5, -1.5, 1.5, -1.0, 1.0);
    gl.matrix_mode(gl::MODELVIEW);
    gl.load_identity();
}

/// View setup for the 3D listings (not a course listing): perspective camera at `eye`.
fn setup_3d(gl: &mut Context, clear: [f32; 4], eye: [f64; 3]) {
    gl.clear_color(clear[0], clear[1], clear[2], clear[3]);
    gl.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    gl.enable(gl::DEPTH_TEST);
    let vp = gl.get_integer_v(gl::VIEWPORT);
    let aspect = if vp.len() == 4 && vp[3] > 0 {
        vp[2] as f64 / vp[3] as f64
    } else {
        1.0
    };
    gl.matrix_mode(gl::PROJECTION);
    gl.load_identity();
    gl.perspective(45.0, aspect, 0.5, 20.0);
    gl.matrix_mode(gl::MODELVIEW);
    gl.load_identity();
    gl.look_at(eye[0], eye[1], eye[2], 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
}

/// « Mode immédiat »: the coloured square by `glBegin(GL_TRIANGLE_STRIP)`, with no program
/// (fixed-function pipeline).
pub fn square_immediate(gl: &mut Context) {
    setup_2d(gl, [0.0, 0.0, 0.0, 1.0]);
    gl.begin(gl::TRIANGLE_STRIP);
    // attributs sommet V0
    gl.color_3f(1.0, 0.0, 0.0);
    gl.vertex_3f(-1.0, -1.0, 0.0);
    // attributs sommet V1
    gl.color_3f(0.0, 1.0, 0.0);
    gl.vertex_3f(-1.0, 1.0, 0.0);
    // attributs sommet V2
    gl.color_3f(0.0, 0.0, 1.0);
    gl.vertex_3f(1.0, -1.0, 0.0);
    // attributs sommet V3
    gl.color_3f(1.0, 1.0, 0.0);
    gl.vertex_3f(1.0, 1.0, 0.0);
    gl.end();
}

/// The course's `Square` class: « Array Buffer » and « Tracer les données des array buffers ».
#[derive(Debug, Default)]
pub struct Square {
    pub buffer_vertex: u32,
}

impl Square {
    /// `Square::initBuffer()`.
    pub fn init_buffer(&mut self, gl: &mut Context) {
        // vertex[]={x0,y0,z0,x1,y1,z1,x2,y2,z2, etc}
        let vertex: [f32; 12] = [-1., -1., 0., -1., 1., 0., 1., -1., 0., 1., 1., 0.];

        self.buffer_vertex = gl.gen_buffer();

        gl.bind_buffer(gl::ARRAY_BUFFER, self.buffer_vertex);

        gl.buffer_data(
            gl::ARRAY_BUFFER,
            (12 * size_of::<f32>()) as isize,
            Some(&vertex[..]),
            gl::STATIC_DRAW,
        );
    }

    /// `Square::drawBuffer()`.
    pub fn draw_buffer(&self, gl: &mut Context) {
        gl.enable_client_state(gl::VERTEX_ARRAY);

        gl.bind_buffer(gl::ARRAY_BUFFER, self.buffer_vertex);

        gl.vertex_pointer(3, gl::FLOAT, 0, 0);

        gl.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);

        gl.disable_client_state(gl::VERTEX_ARRAY);
    }
}

/// The square from buffers drawn with `essai.vert`/`essai.frag` (« Utilisation »): green.
pub fn square_buffer(gl: &mut Context) {
    setup_2d(gl, [0.0, 0.0, 0.0, 1.0]);
    let mut square = Square::default();
    square.init_buffer(gl);
    let program_id = create(gl, ESSAI_VERT, ESSAI_FRAG);
    // drawScene()
    gl.use_program(program_id);
    square.draw_buffer(gl);
    gl.use_program(0);
}

/// « Exemple : interpolation des couleurs »: a triangle with a colour per vertex.
pub fn interpolation(gl: &mut Context) {
    setup_2d(gl, [0.0, 0.0, 0.0, 1.0]);
    // The listing's buffers, filled as in initBuffer (not shown in the course for colours).
    let vertex: [f32; 9] = [-1., -1., 0., 1., -1., 0., 0., 1., 0.];
    let color: [f32; 9] = [1., 0., 0., 0., 1., 0., 0., 0., 1.];
    let buffer_vertex = gl.gen_buffer();
    gl.bind_buffer(gl::ARRAY_BUFFER, buffer_vertex);
    gl.buffer_data(
        gl::ARRAY_BUFFER,
        (9 * size_of::<f32>()) as isize,
        Some(&vertex[..]),
        gl::STATIC_DRAW,
    );
    let buffer_color = gl.gen_buffer();
    gl.bind_buffer(gl::ARRAY_BUFFER, buffer_color);
    gl.buffer_data(
        gl::ARRAY_BUFFER,
        (9 * size_of::<f32>()) as isize,
        Some(&color[..]),
        gl::STATIC_DRAW,
    );
    let program_id = create(gl, INTERPOLATION_VERT, INTERPOLATION_FRAG);
    gl.use_program(program_id);

    // « Tracé OpenGL »
    gl.enable_client_state(gl::VERTEX_ARRAY);
    gl.bind_buffer(gl::ARRAY_BUFFER, buffer_vertex);
    gl.vertex_pointer(3, gl::FLOAT, 0, 0);

    gl.enable_client_state(gl::COLOR_ARRAY);
    gl.bind_buffer(gl::ARRAY_BUFFER, buffer_color);
    gl.color_pointer(3, gl::FLOAT, 0, 0);

    // The slide writes GL_TRIANGLE, which does not exist: GL_TRIANGLES is meant.
    gl.draw_arrays(gl::TRIANGLES, 0, 3);

    gl.disable_client_state(gl::COLOR_ARRAY);
    gl.disable_client_state(gl::VERTEX_ARRAY);
    gl.use_program(0);
}

/// The cube's buffers (« Exemple du cube : initialisation buffers »).
#[derive(Debug, Default)]
pub struct Cube {
    pub vertex_cube: u32,
    pub indice_cube: u32,
}

impl Cube {
    /// `initBufferCube()`. The slide's `cube[]` lists 20 numbers for 24 (vertex 7 =
    /// (1, 1, 1) is cut short); the full table of « Tracé de faces avec indices » is used.
    pub fn init_buffer_cube(&mut self, gl: &mut Context) {
        let cube: [f32; 24] = [
            -1., -1., -1., -1., 1., -1., 1., -1., -1., 1., 1., -1., -1., -1., 1., -1., 1., 1., 1.,
            -1., 1., 1., 1., 1.,
        ];

        let indice: [u32; 18] = [0, 1, 2, 3, 6, 7, 4, 5, 0, 1, 5, 7, 1, 3, 6, 4, 2, 0];

        self.vertex_cube = gl.gen_buffer();
        gl.bind_buffer(gl::ARRAY_BUFFER, self.vertex_cube);
        gl.buffer_data(
            gl::ARRAY_BUFFER,
            (24 * size_of::<f32>()) as isize,
            Some(&cube[..]),
            gl::STATIC_DRAW,
        );

        self.indice_cube = gl.gen_buffer();
        gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, self.indice_cube);
        gl.buffer_data(
            gl::ELEMENT_ARRAY_BUFFER,
            (18 * size_of::<u32>()) as isize,
            Some(&indice[..]),
            gl::STATIC_DRAW,
        );
    }

    /// « Exemple du cube : tracé »: three strips.
    pub fn draw_strips(&self, gl: &mut Context) {
        gl.enable_client_state(gl::VERTEX_ARRAY);
        gl.bind_buffer(gl::ARRAY_BUFFER, self.vertex_cube);
        gl.vertex_pointer(3, gl::FLOAT, 0, 0);

        gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, self.indice_cube);

        // style de primitives, nombre de sommets, type des indices, début de lecture dans les indices
        gl.draw_elements(gl::TRIANGLE_STRIP, 10, gl::UNSIGNED_INT, 0); // (void*)(sizeof(GLuint)*0)
        gl.draw_elements(
            gl::TRIANGLE_STRIP,
            4,
            gl::UNSIGNED_INT,
            size_of::<u32>() * 10,
        );
        gl.draw_elements(
            gl::TRIANGLE_STRIP,
            4,
            gl::UNSIGNED_INT,
            size_of::<u32>() * 14,
        );

        gl.disable_client_state(gl::VERTEX_ARRAY);
    }
}

/// The exercise's answer: 12 triangles, 36 indices, two per face.
pub const CUBE_TRIANGLES: [u32; 36] = [
    0, 1, 2, 2, 1, 3, // z = -1
    2, 3, 6, 6, 3, 7, // x = +1
    6, 7, 4, 4, 7, 5, // z = +1
    4, 5, 0, 0, 5, 1, // x = -1
    5, 7, 1, 1, 7, 3, // y = +1
    6, 4, 2, 2, 4, 0, // y = -1
];

/// A per-vertex colour for the cube (not in the course, whose cube has positions only): the
/// position mapped to [0, 1]³, so faces are told apart; drawn with the interpolation shaders.
fn cube_colors(gl: &mut Context) -> u32 {
    let color: [f32; 24] = [
        0., 0., 0., 0., 1., 0., 1., 0., 0., 1., 1., 0., 0., 0., 1., 0., 1., 1., 1., 0., 1., 1., 1.,
        1.,
    ];
    let b = gl.gen_buffer();
    gl.bind_buffer(gl::ARRAY_BUFFER, b);
    gl.buffer_data(
        gl::ARRAY_BUFFER,
        (24 * size_of::<f32>()) as isize,
        Some(&color[..]),
        gl::STATIC_DRAW,
    );
    b
}

fn cube_view(gl: &mut Context) -> u32 {
    setup_3d(gl, [0.1, 0.1, 0.1, 1.0], [3.0, 4.0, 5.0]);
    let program_id = create(gl, INTERPOLATION_VERT, INTERPOLATION_FRAG);
    gl.use_program(program_id);
    let colors = cube_colors(gl);
    gl.enable_client_state(gl::COLOR_ARRAY);
    gl.bind_buffer(gl::ARRAY_BUFFER, colors);
    gl.color_pointer(3, gl::FLOAT, 0, 0);
    program_id
}

/// The indexed cube drawn with the course's three strips.
pub fn cube_strips(gl: &mut Context) {
    cube_view(gl);
    let mut cube = Cube::default();
    cube.init_buffer_cube(gl);
    cube.draw_strips(gl);
    gl.disable_client_state(gl::COLOR_ARRAY);
    gl.use_program(0);
}

/// The indexed cube as one triangle list (`glDrawElements(GL_TRIANGLES, 36, …)`).
pub fn cube_triangles(gl: &mut Context) {
    cube_view(gl);
    let mut cube = Cube::default();
    cube.init_buffer_cube(gl);
    gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, cube.indice_cube);
    gl.buffer_data(
        gl::ELEMENT_ARRAY_BUFFER,
        (36 * size_of::<u32>()) as isize,
        Some(&CUBE_TRIANGLES[..]),
        gl::STATIC_DRAW,
    );
    gl.enable_client_state(gl::VERTEX_ARRAY);
    gl.bind_buffer(gl::ARRAY_BUFFER, cube.vertex_cube);
    gl.vertex_pointer(3, gl::FLOAT, 0, 0);
    gl.draw_elements(gl::TRIANGLES, 36, gl::UNSIGNED_INT, 0);
    gl.disable_client_state(gl::VERTEX_ARRAY);
    gl.disable_client_state(gl::COLOR_ARRAY);
    gl.use_program(0);
}

/// A UV sphere of radius 1 (the course's `Sphere` helper class): positions (= normals),
/// texture coordinates (s along the longitude, t from the south pole) and triangle indices.
#[derive(Debug, Default)]
pub struct Sphere {
    pub vertex_buffer: u32,
    pub normal_buffer: u32,
    pub tex_coord_buffer: u32,
    pub index_buffer: u32,
    pub index_count: i32,
}

impl Sphere {
    /// `sphere.initBuffer()`: `slices` × `stacks` quads.
    pub fn init_buffer(&mut self, gl: &mut Context, slices: u32, stacks: u32) {
        let mut pos = Vec::new();
        let mut tex = Vec::new();
        for j in 0..=stacks {
            let t = j as f32 / stacks as f32;
            let phi = std::f32::consts::PI * (t - 0.5);
            for i in 0..=slices {
                let s = i as f32 / slices as f32;
                let theta = 2.0 * std::f32::consts::PI * s;
                pos.extend_from_slice(&[
                    phi.cos() * theta.sin(),
                    phi.sin(),
                    phi.cos() * theta.cos(),
                ]);
                tex.extend_from_slice(&[s, t]);
            }
        }
        let mut idx = Vec::new();
        let row = slices + 1;
        for j in 0..stacks {
            for i in 0..slices {
                let a = j * row + i;
                let b = a + row;
                idx.extend_from_slice(&[a, a + 1, b, b, a + 1, b + 1]);
            }
        }
        let bytes = |n: usize| (n * 4) as isize;
        self.vertex_buffer = gl.gen_buffer();
        gl.bind_buffer(gl::ARRAY_BUFFER, self.vertex_buffer);
        gl.buffer_data(
            gl::ARRAY_BUFFER,
            bytes(pos.len()),
            Some(&pos[..]),
            gl::STATIC_DRAW,
        );
        self.normal_buffer = gl.gen_buffer();
        gl.bind_buffer(gl::ARRAY_BUFFER, self.normal_buffer);
        gl.buffer_data(
            gl::ARRAY_BUFFER,
            bytes(pos.len()),
            Some(&pos[..]),
            gl::STATIC_DRAW,
        );
        self.tex_coord_buffer = gl.gen_buffer();
        gl.bind_buffer(gl::ARRAY_BUFFER, self.tex_coord_buffer);
        gl.buffer_data(
            gl::ARRAY_BUFFER,
            bytes(tex.len()),
            Some(&tex[..]),
            gl::STATIC_DRAW,
        );
        self.index_buffer = gl.gen_buffer();
        gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, self.index_buffer);
        gl.buffer_data(
            gl::ELEMENT_ARRAY_BUFFER,
            bytes(idx.len()),
            Some(&idx[..]),
            gl::STATIC_DRAW,
        );
        self.index_count = idx.len() as i32;
    }

    /// `sphere.drawBuffer()`: the « Normales » listing's arrays plus texture unit 0's
    /// coordinates (« Attribution des coordonnées de texture »).
    pub fn draw_buffer(&self, gl: &mut Context) {
        gl.enable_client_state(gl::VERTEX_ARRAY);
        gl.bind_buffer(gl::ARRAY_BUFFER, self.vertex_buffer);
        gl.vertex_pointer(3, gl::FLOAT, 0, 0);

        gl.enable_client_state(gl::NORMAL_ARRAY);
        gl.bind_buffer(gl::ARRAY_BUFFER, self.normal_buffer);
        gl.normal_pointer(gl::FLOAT, 0, 0);

        gl.client_active_texture(gl::TEXTURE0);
        gl.enable_client_state(gl::TEXTURE_COORD_ARRAY);
        gl.bind_buffer(gl::ARRAY_BUFFER, self.tex_coord_buffer);
        gl.tex_coord_pointer(2, gl::FLOAT, 0, 0);

        gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, self.index_buffer);
        gl.draw_elements(gl::TRIANGLES, self.index_count, gl::UNSIGNED_INT, 0);

        gl.client_active_texture(gl::TEXTURE0);
        gl.disable_client_state(gl::TEXTURE_COORD_ARRAY);
        gl.disable_client_state(gl::NORMAL_ARRAY);
        gl.disable_client_state(gl::VERTEX_ARRAY);
    }
}

/// Light and material of the lighting listings (« Réflexion diffuse », « Spécifier le
/// spéculaire en OpenGL »). The light position is given with the camera's modelview current,
/// so it is stored in eye space as GL 2.1 §2.14.1 says.
fn light_and_material(gl: &mut Context, position: [f32; 4]) {
    gl.light_fv(gl::LIGHT0, gl::POSITION, &position);
    let kd = [0.2f32, 0.4, 0.9, 1.0];
    gl.material_fv(gl::FRONT_AND_BACK, gl::DIFFUSE, &kd);
    let ks = [1.0f32, 1.0, 1.0, 1.0];
    gl.material_fv(gl::FRONT_AND_BACK, gl::SPECULAR, &ks);
    gl.material_i(gl::FRONT_AND_BACK, gl::SHININESS, 40);
}

/// « Eclairement dans les shaders »: diffuse lighting per vertex (Gouraud).
pub fn gouraud_sphere(gl: &mut Context) {
    setup_3d(gl, [0.1, 0.1, 0.15, 1.0], [0.0, 0.0, 3.5]);
    light_and_material(gl, [1.0, 1.0, 1.0, 0.0]);
    let mut sphere = Sphere::default();
    sphere.init_buffer(gl, 24, 12);
    let program_id = create(gl, DIFFUS_VERT, DIFFUS_FRAG);
    gl.use_program(program_id);
    sphere.draw_buffer(gl);
    gl.use_program(0);
}

/// « Interpolation de Phong »: N, L, V interpolated, diffuse + specular per pixel.
pub fn phong_sphere(gl: &mut Context) {
    setup_3d(gl, [0.1, 0.1, 0.15, 1.0], [0.0, 0.0, 3.5]);
    light_and_material(gl, [2.0, 2.0, 3.0, 1.0]);
    let mut sphere = Sphere::default();
    sphere.init_buffer(gl, 24, 12);
    let program_id = create(gl, PHONG_VERT, PHONG_FRAG);
    gl.use_program(program_id);
    sphere.draw_buffer(gl);
    gl.use_program(0);
}

/// « Affecter les variables uniform »: the dilatation by `uniform float facteur`.
pub fn dilatation(gl: &mut Context) {
    setup_3d(gl, [0.1, 0.1, 0.15, 1.0], [0.0, 0.0, 4.0]);
    light_and_material(gl, [2.0, 2.0, 3.0, 1.0]);
    let mut obj = Sphere::default();
    obj.init_buffer(gl, 24, 12);

    // init()
    let program_id = create(gl, DILATATION_VERT, DILATATION_FRAG);
    let location_facteur = gl.get_uniform_location(program_id, "facteur");

    // draw()
    gl.use_program(program_id);
    gl.uniform_1f(location_facteur, 0.1);

    obj.draw_buffer(gl);

    gl.use_program(0);
}

/// A procedural RGB image (the course loads a file): a 64 × 64 checkerboard of 8-texel cells,
/// orange and blue, tightly packed bytes.
pub fn checker_image(width: usize, height: usize) -> Vec<u8> {
    let mut img = Vec::with_capacity(width * height * 3);
    for y in 0..height {
        for x in 0..width {
            let on = ((x / 8) + (y / 8)) % 2 == 0;
            img.extend_from_slice(if on { &[240, 140, 20] } else { &[30, 60, 200] });
        }
    }
    img
}

/// `initTexture()` (« Chargement d'une image de texture »).
pub fn init_texture(gl: &mut Context, image: &[u8], width: i32, height: i32) -> u32 {
    // génération d'un identifiant
    let tex_id = gl.gen_texture();

    // la texture courante sera l'unité 0 à laquelle on affecte la texture tex_id
    gl.active_texture(gl::TEXTURE0);
    gl.bind_texture(gl::TEXTURE_2D, tex_id);

    // affectation de l'image de la texture
    gl.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        width,
        height,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(image),
    );
    // Not on the slide (the course's Texture class does it): without mipmaps the default
    // minification filter NEAREST_MIPMAP_LINEAR would leave the texture incomplete.
    gl.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::LINEAR as i32);
    tex_id
}

/// The textured square: « Attribution des coordonnées de texture », « Type sampler2D »,
/// « Affectation de la texture depuis l'application ».
pub fn textured_square(gl: &mut Context) {
    setup_2d(gl, [0.0, 0.0, 0.0, 1.0]);
    let image = checker_image(64, 64);
    init_texture(gl, &image, 64, 64);

    // initBuffer()
    let vertex: [f32; 12] = [-1., -1., 0., -1., 1., 0., 1., -1., 0., 1., 1., 0.];
    let texture: [f32; 8] = [0., 0., 0., 1., 1., 0., 1., 1.];
    let buffer_vertex = gl.gen_buffer();
    gl.bind_buffer(gl::ARRAY_BUFFER, buffer_vertex);
    gl.buffer_data(
        gl::ARRAY_BUFFER,
        (12 * size_of::<f32>()) as isize,
        Some(&vertex[..]),
        gl::STATIC_DRAW,
    );
    let buffer_tex_coord0 = gl.gen_buffer();
    gl.bind_buffer(gl::ARRAY_BUFFER, buffer_tex_coord0);
    gl.buffer_data(
        gl::ARRAY_BUFFER,
        (8 * size_of::<f32>()) as isize,
        Some(&texture[..]),
        gl::STATIC_DRAW,
    );

    let program_id = create(gl, TEXTURE_VERT, TEXTURE_FRAG);
    gl.use_program(program_id);
    let location_sampler = gl.get_uniform_location(program_id, "uneTexture");
    // The slide sets 1 for a texture on unit 1; initTexture above binds unit 0.
    gl.uniform_1i(location_sampler, 0);

    // draw()
    gl.enable_client_state(gl::VERTEX_ARRAY);
    gl.bind_buffer(gl::ARRAY_BUFFER, buffer_vertex);
    gl.vertex_pointer(3, gl::FLOAT, 0, 0);
    gl.client_active_texture(gl::TEXTURE0);
    gl.enable_client_state(gl::TEXTURE_COORD_ARRAY);
    gl.bind_buffer(gl::ARRAY_BUFFER, buffer_tex_coord0);
    gl.tex_coord_pointer(2, gl::FLOAT, 0, 0);

    gl.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);

    gl.client_active_texture(gl::TEXTURE0);
    gl.disable_client_state(gl::TEXTURE_COORD_ARRAY);
    gl.disable_client_state(gl::VERTEX_ARRAY);
    gl.use_program(0);
}

/// Procedural earth maps (the course reads `earthD.jpg` / `earthN.jpg`): day = blue oceans
/// and green-brown continents from a few sine waves; night = black with yellow city lights
/// on the same continents. RGB bytes, `w` × `h`, row 0 at t = 0.
pub fn earth_images(w: usize, h: usize) -> (Vec<u8>, Vec<u8>) {
    let mut day = Vec::with_capacity(w * h * 3);
    let mut night = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        let lat = (y as f32 + 0.5) / h as f32 * std::f32::consts::PI - std::f32::consts::FRAC_PI_2;
        for x in 0..w {
            let lon = (x as f32 + 0.5) / w as f32 * std::f32::consts::TAU;
            let land = (3.0 * lon).sin() * (2.0 * lat).cos()
                + 0.5 * (5.0 * lon + 1.0).sin() * (3.0 * lat).sin();
            let is_land = land > 0.3;
            let polar = lat.abs() > 1.25;
            let d: [u8; 3] = if polar {
                [235, 240, 245]
            } else if is_land {
                [70, 130, 50]
            } else {
                [20, 50, 140]
            };
            let lights = is_land && !polar && ((x * 7 + y * 13) % 5 == 0);
            let n: [u8; 3] = if lights { [255, 220, 120] } else { [5, 5, 15] };
            day.extend_from_slice(&d);
            night.extend_from_slice(&n);
        }
    }
    (day, night)
}

fn load_texture(gl: &mut Context, image: &[u8], w: i32, h: i32) -> u32 {
    // The course's Texture::read + bind, with mipmaps as the scene file asks.
    let id = gl.gen_texture();
    gl.bind_texture(gl::TEXTURE_2D, id);
    gl.tex_parameter_i(gl::TEXTURE_2D, gl::GENERATE_MIPMAP, 1);
    gl.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGB as i32,
        w,
        h,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(image),
    );
    gl.tex_parameter_i(
        gl::TEXTURE_2D,
        gl::TEXTURE_MIN_FILTER,
        gl::LINEAR_MIPMAP_LINEAR as i32,
    );
    id
}

/// « Un exemple en multi-texture »: the earth with a day map on unit 0 and a night map on
/// unit 1, mixed by the lighting (`GLView::init` and `draw`).
pub fn day_night(gl: &mut Context) {
    setup_3d(gl, [0.0, 0.0, 0.0, 1.0], [0.0, 0.5, 3.0]);
    gl.light_fv(gl::LIGHT0, gl::POSITION, &[-1.0, 0.3, 0.4, 0.0]);
    gl.rotate_f(-20.0, 0.0, 1.0, 0.0);
    let (day, night) = earth_images(128, 64);

    // GLView::init()
    gl.active_texture(gl::TEXTURE0);
    load_texture(gl, &day, 128, 64); // earthDay.bind()
    gl.active_texture(gl::TEXTURE1);
    load_texture(gl, &night, 128, 64); // earthNight.bind()
    gl.active_texture(gl::TEXTURE0);
    let mut sphere = Sphere::default();
    sphere.init_buffer(gl, 32, 16);
    let earth_shader = create(gl, JOUR_NUIT_VERT, JOUR_NUIT_FRAG);

    // draw()
    gl.use_program(earth_shader); // earthShader.enable()
    let tex_jour = gl.get_uniform_location(earth_shader, "texJour");
    gl.uniform_1i(tex_jour, 0); // earthShader.uniform("texJour", 0)
    let tex_nuit = gl.get_uniform_location(earth_shader, "texNuit");
    gl.uniform_1i(tex_nuit, 1); // earthShader.uniform("texNuit", 1)

    sphere.draw_buffer(gl);

    gl.use_program(0); // earthShader.disable()
}
