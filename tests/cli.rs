//! The `phongmix` command line.

use std::process::Command;

fn phongmix() -> Command {
    Command::new(env!("CARGO_BIN_EXE_phongmix"))
}

fn temp_png(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("phongmix-cli-{}-{name}.png", std::process::id()))
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    for shape in ["tube", "sphere", "plane"] {
        let out = temp_png(shape);
        let status = phongmix()
            .args(["render", "--shape", shape, "--size", "96x64", "--out"])
            .arg(&out)
            .output()
            .expect("run phongmix");
        assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
        let image = image::open(&out).expect("a PNG");
        assert_eq!((image.width(), image.height()), (96, 64));
        std::fs::remove_file(&out).ok();
    }
}

#[test]
fn reference_render_writes_a_png_too() {
    let out = temp_png("reference");
    let result = phongmix()
        .args(["render", "--reference", "--supersample", "1", "--size", "40x30", "--out"])
        .arg(&out)
        .output()
        .expect("run phongmix");
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    assert_eq!(image::open(&out).expect("a PNG").width(), 40);
    std::fs::remove_file(&out).ok();
}

#[test]
fn bad_size_exits_2_with_a_message() {
    for bad in ["800", "0x10", "axb", "99999x10"] {
        let result = phongmix().args(["render", "--size", bad]).output().expect("run phongmix");
        assert_eq!(result.status.code(), Some(2), "--size {bad}");
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert!(stderr.contains("--size"), "--size {bad}: {stderr}");
    }
}

#[test]
fn unknown_shape_exits_2() {
    let result = phongmix().args(["render", "--shape", "torus"]).output().expect("run phongmix");
    assert_eq!(result.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&result.stderr).contains("torus"));
}

#[test]
fn missing_mask_file_is_named_and_exits_1() {
    let result = phongmix().args(["render", "--mask", "/nonexistent/m.png"]).output().expect("run phongmix");
    assert_eq!(result.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&result.stderr).contains("/nonexistent/m.png"));
}
