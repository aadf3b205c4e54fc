//! Fuzzes a model import from glb bytes (see `common::import_model`).
#![no_main]

#[path = "../common/mod.rs"]
mod common;

use libfuzzer_sys::fuzz_target;
use phongmix::model::ModelFormat;

fuzz_target!(|bytes: &[u8]| common::timed(bytes, || common::import_model(bytes, ModelFormat::Glb, "model.glb")));
