//! Course example `interpolation`: see `vitrail_gl::course::interpolation` for the listing, call for call.
mod common;

fn main() {
    common::run("interpolation");
}
