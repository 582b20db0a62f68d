//! Course example `square_immediate`: see `vitrail_gl::course::square_immediate` for the listing, call for call.
mod common;

fn main() {
    common::run("square_immediate");
}
