#!/bin/sh
# Regenerates benches/RESULTS.md: every bench scene on vitrail and Mesa llvmpipe, side by side,
# at 1 and 2 threads, plus peak RSS per scene and renderer (release build; medians, see the
# file's header).
set -eu
cd "$(dirname "$0")/.."
cargo build --release -p vitrail-cli
exec target/release/vitrail bench --llvmpipe --memory --threads 1,2 --frames "${FRAMES:-7}" \
    --write-results benches/RESULTS.md benches/scenes/*.toml
