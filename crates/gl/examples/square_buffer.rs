//! Course example `square_buffer`: see `vitrail_gl::course::square_buffer` for the listing, call for call.
mod common;

fn main() {
    common::run("square_buffer");
}
