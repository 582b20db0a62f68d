//! Course example `dilatation`: see `vitrail_gl::course::dilatation` for the listing, call for call.
mod common;

fn main() {
    common::run("dilatation");
}
