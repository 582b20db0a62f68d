//! Course example `textured_square`: see `vitrail_gl::course::textured_square` for the listing, call for call.
mod common;

fn main() {
    common::run("textured_square");
}
