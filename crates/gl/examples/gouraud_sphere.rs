//! Course example `gouraud_sphere`: see `vitrail_gl::course::gouraud_sphere` for the listing, call for call.
mod common;

fn main() {
    common::run("gouraud_sphere");
}
