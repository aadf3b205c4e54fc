//! The WGSL port parses and validates (naga, as wgpu uses it), without a GPU.

use eframe::wgpu::naga;
use phongmix::gpu::PHONG_WGSL;

#[test]
fn phong_wgsl_parses_and_validates() {
    let module =
        naga::front::wgsl::parse_str(PHONG_WGSL).unwrap_or_else(|e| panic!("{}", e.emit_to_string(PHONG_WGSL)));
    let mut validator =
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty());
    validator.validate(&module).unwrap_or_else(|e| panic!("{}", e.emit_to_string(PHONG_WGSL)));
    let entry_points: Vec<&str> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
    for name in ["vs_phong", "fs_phong", "fs_blend_mask", "vs_modulated", "fs_modulated"] {
        assert!(entry_points.contains(&name), "missing entry point {name}");
    }
}
