//! Fuzzes decoding a paint image (a PNG or any format the image reader
//! knows): header size checks, the memory budget, the decode itself.
#![no_main]

#[path = "../common/mod.rs"]
mod common;

use libfuzzer_sys::fuzz_target;
use phongmix::mask::PaintLayer;

fuzz_target!(|bytes: &[u8]| common::timed(bytes, || common::decode_image(
    bytes,
    "fuzz.paint.png",
    PaintLayer::decode_png
)));
