//! The shipped default mask is the one the program generates.

use std::path::Path;

use phongmix::mask::{BlendMask, figure_mask};

#[test]
fn shipped_figure_mask_equals_the_generated_one() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/seed-tube.mask.png");
    let shipped = BlendMask::load(&path)
        .unwrap_or_else(|e| panic!("{e} (regenerate: cargo run --release --example make_presets; {})", path.display()));
    assert_eq!(shipped, figure_mask(256));
    assert_eq!(shipped, BlendMask::default());
}

/// A small file that decodes to a huge paint layer (8192² 16-bit grey +
/// alpha, a few hundred KB of PNG) is refused before it is decoded when the
/// decode *and* the conversion after it exceed the budget, and the message
/// names the paint layer, not "mask".
#[test]
fn a_huge_paint_layer_is_refused_by_the_whole_conversion_it_needs() {
    let dir = crate::support::temp_dir("huge-paint");
    let side = 8192;
    let image = image::ImageBuffer::<image::LumaA<u16>, Vec<u16>>::new(side, side);
    image.save(dir.join("big.paint.png")).unwrap();
    let preset = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/seed-tube.ron")).unwrap();
    let preset = preset.replacen("    mask: ", "    paint: Some(\"big.paint.png\"),\n    mask: ", 1);
    std::fs::write(dir.join("p.ron"), preset).unwrap();
    BlendMask::filled(4, 4, 0.5).save(&dir.join("seed-tube.mask.png")).unwrap();
    let path = dir.join("p.ron");
    let out = crate::support::run_phongmix(&["--memory-budget", "512M", "check", &path.to_string_lossy()], &[]);
    let text = crate::support::stderr_and_stdout(&out);
    assert!(!out.status.success(), "{text}");
    assert!(text.contains("paint layer `") && text.contains("decoding this 8192×8192 image needs"), "{text}");
    assert!(text.contains("over phongmix's budget of 512.0 MiB"), "{text}");
    assert!(!text.contains("mask `big.paint.png`"), "{text}");
}
