//! Course example `day_night`: see `vitrail_gl::course::day_night` for the listing, call for call.
mod common;

fn main() {
    common::run("day_night");
}
