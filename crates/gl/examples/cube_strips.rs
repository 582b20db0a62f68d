//! Course example `cube_strips`: see `vitrail_gl::course::cube_strips` for the listing, call for call.
mod common;

fn main() {
    common::run("cube_strips");
}
