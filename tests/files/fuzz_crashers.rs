//! Every input the coverage-guided fuzzers (`scripts/fuzz`) found crashing
//! a reader, kept in `tests/fuzz-crashers/TARGET/` and fed to that
//! target's reader: each must be refused with a message of phongmix's own
//! (never a panic, and for a model never the caught-panic "the parser
//! failed"). A new crasher is a new file there, named for what it breaks.

use std::path::{Path, PathBuf};

use phongmix::mask::{BlendMask, PaintLayer};
use phongmix::model::{self, ModelFormat};

/// What the target's reader says of `bytes` (Ok: it read them).
fn read_as(target: &str, bytes: &[u8], scratch: &Path) -> Result<(), String> {
    let model = |format| model::parse(bytes, format, &scratch.join("crasher")).map(drop).map_err(|e| e.to_string());
    let file = |name: &str| {
        let path = scratch.join(name);
        std::fs::write(&path, bytes).expect("write the crasher");
        path
    };
    match target {
        "obj" => model(ModelFormat::Obj),
        "gltf" => model(ModelFormat::Gltf),
        "glb" => model(ModelFormat::Glb),
        "preset" => phongmix::preset::load(&file("crasher.ron")).map(drop).map_err(|e| e.to_string()),
        "quality" => phongmix::preset::load_quality(&file("crasher.ron")).map(drop).map_err(|e| e.to_string()),
        "mask_png" => BlendMask::decode_png(Path::new("crasher.png"), bytes).map(drop).map_err(|e| e.to_string()),
        "paint_png" => PaintLayer::decode_png(Path::new("crasher.png"), bytes).map(drop).map_err(|e| e.to_string()),
        other => panic!("tests/fuzz-crashers/{other}: no such fuzz target"),
    }
}

#[test]
fn every_input_the_fuzzers_found_crashing_is_refused_with_a_message() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-crashers");
    let scratch = crate::support::temp_dir("fuzz-crashers");
    let mut seen = 0;
    for target in std::fs::read_dir(&root).expect("tests/fuzz-crashers") {
        let target = target.expect("a target folder").path();
        let name = target.file_name().and_then(|n| n.to_str()).expect("a target's name").to_owned();
        for input in std::fs::read_dir(&target).expect("its crashers") {
            let input = input.expect("a crasher").path();
            let bytes = std::fs::read(&input).expect("read the crasher");
            let said = read_as(&name, &bytes, &scratch);
            let shown = input.strip_prefix(&root).unwrap_or(&input).display().to_string();
            match said {
                Ok(()) => panic!("{shown}: read as if valid"),
                Err(message) => {
                    println!("{shown}: {message}");
                    assert!(!message.contains("the parser failed"), "{shown}: {message}");
                }
            }
            seen += 1;
        }
    }
    assert!(seen >= 4, "{seen} crashers found under {}", root.display());
}
