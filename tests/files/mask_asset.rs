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
