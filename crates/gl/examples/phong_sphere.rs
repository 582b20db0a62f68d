//! Course example `phong_sphere`: see `vitrail_gl::course::phong_sphere` for the listing, call for call.
mod common;

fn main() {
    common::run("phong_sphere");
}
