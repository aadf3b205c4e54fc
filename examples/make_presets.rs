//! Writes the shipped preset library into `presets/` (run once after a format
//! change: `cargo run --release --example make_presets`). The files it writes
//! are meant to be edited by hand afterwards; this is only their first draft.

use std::path::Path;

use glam::{Vec2, Vec3};
use phongmix::mask::MaskPattern;
use phongmix::preset;
use phongmix::scene::{Material, Scene, ShapeKind, TextureTransform, Tube};

fn material(ambient: [f32; 3], diffuse: [f32; 3], specular: [f32; 3], shininess: f32) -> Material {
    Material { ambient: ambient.into(), diffuse: diffuse.into(), specular: specular.into(), shininess }
}

fn library() -> Vec<(&'static str, Scene, MaskPattern, u32)> {
    let metal_rubber = Scene {
        materials: [
            material([0.20, 0.20, 0.22], [0.42, 0.43, 0.46], [0.85, 0.85, 0.88], 60.0),
            material([0.02, 0.02, 0.02], [0.05, 0.05, 0.055], [0.10, 0.10, 0.10], 4.0),
        ],
        texture_transform: TextureTransform::tiled(60.0, 4.0),
        shape: phongmix::scene::Shape::Tube(Tube { radius: 0.15, ..Tube::default() }),
        ..Scene::default()
    };

    let copper = material([0.19, 0.07, 0.02], [0.70, 0.27, 0.08], [0.95, 0.64, 0.54], 51.2);
    let mut single = Scene::with_shape(ShapeKind::Sphere);
    single.materials = [copper, copper];

    let mut high_tiling = Scene::with_shape(ShapeKind::Plane);
    high_tiling.texture_transform =
        TextureTransform { scale: Vec2::splat(48.0), offset: Vec2::ZERO, rotation_deg: 15.0 };
    high_tiling.camera.pitch_deg = 18.0;
    high_tiling.camera.distance = 2.6;
    high_tiling.light.position = Vec3::new(0.0, 2.0, 1.0);

    let candy = Scene {
        materials: [
            material([0.22, 0.22, 0.22], [0.85, 0.85, 0.82], [0.9, 0.9, 0.9], 120.0),
            material([0.30, 0.02, 0.03], [0.80, 0.05, 0.08], [0.9, 0.9, 0.9], 120.0),
        ],
        texture_transform: TextureTransform::tiled(80.0, 1.0),
        ..Scene::default()
    };

    vec![
        ("seed-tube", Scene::default(), MaskPattern::Figure, 256),
        ("glossy-sphere", Scene::with_shape(ShapeKind::Sphere), MaskPattern::Figure, 256),
        ("glossy-plane", Scene::with_shape(ShapeKind::Plane), MaskPattern::Figure, 256),
        ("brushed-metal-vs-rubber", metal_rubber, MaskPattern::Dots, 128),
        ("single-material-copper", single, MaskPattern::Constant(0.0), 4),
        ("high-tiling-checker", high_tiling, MaskPattern::Checker, 64),
        ("candy-stripes", candy, MaskPattern::Stripes, 128),
    ]
}

fn main() -> Result<(), preset::PresetError> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
    for (name, scene, pattern, size) in library() {
        // The shipped names (`NAME.mask.png`), which the built-in library includes.
        let mask_name = format!("{name}.mask.png");
        pattern.generate(size).save(&dir.join(&mask_name)).map_err(preset::PresetError::MaskWrite)?;
        let file =
            preset::PresetFile { version: preset::FORMAT_VERSION, description: String::new(), mask: mask_name, scene };
        let text = preset::to_text(&file)
            .map_err(|e| preset::PresetError::Encode { path: dir.clone(), problem: e.to_string() })?;
        let path = dir.join(format!("{name}.ron"));
        std::fs::write(&path, text)
            .map_err(|e| preset::PresetError::Write(phongmix::fsio::FileError::io("write", &path, e)))?;
        println!("wrote {} (add its description by hand)", path.display());
    }
    Ok(())
}
