//! Against the real GL state machine (`cargo test -p vitrail-scene --features context`): the
//! state a scene leaves is what the same C calls leave.
#![cfg(feature = "context")]

use std::path::Path;

use vitrail_gl::{self as gl, Context};
use vitrail_scene::{FrameTime, Scene};

#[test]
fn world_lights_are_stored_in_eye_space() {
    let s = Scene::from_str(
        Path::new("s.toml"),
        "[render]\nsize = [16, 16]\n[camera]\neye = [0, 0, 3.5]\n[[light]]\nposition = [2, 2, 3, 1]\n[[light]]\nspace = \"eye\"\nposition = [0, 1, 0, 0]\n[[object]]\nmesh = \"cube8\"\ntransform = [{ translate = [1, 0, 0] }]\n",
    )
    .unwrap();
    let mut ctx = Context::new(16, 16);
    vitrail_scene::render(&s, &mut ctx, FrameTime::still()).unwrap();
    assert_eq!(
        ctx.get_error(),
        gl::NO_ERROR,
        "{:?}",
        ctx.last_error_message()
    );
    // gluLookAt from (0, 0, 3.5) to the origin is a translation by (0, 0, -3.5).
    assert_eq!(
        ctx.get_light_fv(gl::LIGHT0, gl::POSITION).unwrap(),
        vec![2.0, 2.0, -0.5, 1.0]
    );
    assert_eq!(
        ctx.get_light_fv(gl::LIGHT1, gl::POSITION).unwrap(),
        vec![0.0, 1.0, 0.0, 0.0]
    );
    // Each object is drawn between push and pop: the modelview is the view matrix again.
    let mv = ctx.get_matrix(gl::MODELVIEW_MATRIX).unwrap();
    assert_eq!(mv[12..16], [0.0, 0.0, -3.5, 1.0]);
    // The fixed-function pipeline drew the cube (no shaders): the centre is not the clear colour.
    let px = ctx.read_pixels(8, 8, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE);
    assert_ne!(px, vec![0, 0, 0, 0]);
}
