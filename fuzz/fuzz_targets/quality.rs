//! Fuzzes a quality file (`phongmix bench --apply`, the Accuracy window's
//! "Load"): read from a file, parsed and range-checked.
#![no_main]

#[path = "../common/mod.rs"]
mod common;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| common::timed(bytes, || {
    common::init();
    let path = common::write_input("fuzz.quality.ron", bytes);
    match phongmix::preset::load_quality(&path) {
        Ok(file) => drop(file.apply(&phongmix::scene::Scene::default())),
        Err(e) => drop(e.to_string()),
    }
}));
