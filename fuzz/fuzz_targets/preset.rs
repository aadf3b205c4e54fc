//! Fuzzes a preset as the editor and `phongmix check` read it: from a file
//! (the guarded read, UTF-8 and byte-order mark), parsed, validated, its
//! mask, paint layer and model looked up beside it; `check` lists every
//! problem. Every error must format with its location.
#![no_main]

#[path = "../common/mod.rs"]
mod common;

use libfuzzer_sys::fuzz_target;

/// The files the seed presets name, beside the fuzzed preset (so a
/// mutated preset reaches the mask, paint-layer and model readers).
fn write_named_files() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        common::write_input("fuzz.mask.png", include_bytes!("../seeds/mask_png/grey8.png"));
        common::write_input("fuzz.paint.png", include_bytes!("../seeds/paint_png/layer.png"));
        std::fs::create_dir_all(common::scratch().join("models")).expect("models folder");
        common::write_input("models/cube.obj", include_bytes!("../seeds/obj/cube.obj"));
    });
}

fuzz_target!(|bytes: &[u8]| common::timed(bytes, || {
    common::init();
    write_named_files();
    let path = common::write_input("fuzz.ron", bytes);
    match phongmix::preset::load(&path) {
        Ok(loaded) => loaded.problems().for_each(|p| drop(p.to_string())),
        Err(e) => e.problems().iter().for_each(|p| drop(p.to_string())),
    }
    if let Ok(report) = phongmix::preset::check(&path) {
        report.problems.iter().chain(&report.warnings).for_each(|p| drop(p.to_string()));
    }
}));
