//! Fuzzes a model import from glTF JSON bytes (see `common::import_model`);
//! `quad.bin` lies beside it, so a buffer URI can name a real file.
#![no_main]

#[path = "../common/mod.rs"]
mod common;

use libfuzzer_sys::fuzz_target;
use phongmix::model::ModelFormat;

fuzz_target!(|bytes: &[u8]| {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| drop(common::write_input("quad.bin", include_bytes!("../seeds/beside/quad.bin"))));
    common::timed(bytes, || common::import_model(bytes, ModelFormat::Gltf, "model.gltf"))
});
