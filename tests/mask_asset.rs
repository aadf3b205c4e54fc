//! The shipped default mask is the one the program generates.

use std::path::Path;

use phongmix::mask::{BlendMask, figure_mask};

#[test]
fn shipped_figure_mask_equals_the_generated_one() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/masks/figure.png");
    let shipped =
        BlendMask::load(&path).unwrap_or_else(|e| panic!("{e} (regenerate: phongmix mask --out {})", path.display()));
    assert_eq!(shipped, figure_mask(256));
    assert_eq!(shipped, BlendMask::default());
}
