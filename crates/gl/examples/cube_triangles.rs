//! Course example `cube_triangles`: see `vitrail_gl::course::cube_triangles` for the listing, call for call.
mod common;

fn main() {
    common::run("cube_triangles");
}
