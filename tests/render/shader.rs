//! The WGSL modules parse and validate (naga, as wgpu uses it), without a GPU.

use eframe::wgpu::naga;
use phongmix::gpu::{PHONG_F16_WGSL, PHONG_WGSL};

fn validate(source: &str, capabilities: naga::valid::Capabilities) -> Vec<String> {
    let module = naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    let mut validator = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), capabilities);
    validator.validate(&module).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    module.entry_points.iter().map(|e| e.name.clone()).collect()
}

#[test]
fn phong_wgsl_parses_and_validates() {
    let entry_points = validate(PHONG_WGSL, naga::valid::Capabilities::empty());
    for name in ["vs_phong", "fs_phong", "fs_blend_mask", "vs_modulated", "fs_modulated", "vs_gouraud", "fs_gouraud"] {
        assert!(entry_points.iter().any(|e| e == name), "missing entry point {name}");
    }
}

#[test]
fn the_half_precision_module_validates_with_shader_f16() {
    let entry_points = validate(PHONG_F16_WGSL, naga::valid::Capabilities::SHADER_FLOAT16);
    assert!(entry_points.iter().any(|e| e == "fs_phong_f16"), "{entry_points:?}");
}
