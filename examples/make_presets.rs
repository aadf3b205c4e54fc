//! Writes the shipped preset library into `presets/` (run once after a format
//! change: `cargo run --release --example make_presets`, or name the presets
//! to write: `… -- scratched-tube`). The files it writes are meant to be
//! edited by hand afterwards; this is only their first draft.

use std::path::Path;

use glam::{DVec2, Vec2, Vec3};
use phongmix::geometry::{self, Ray, paint_layer_size, surface_atlas};
use phongmix::mask::{Brush, DEFAULT_DENSITY, MaskPattern, NormalMap, PaintLayer, PointerSample, StrokeEngine};
use phongmix::preset;
use phongmix::scene::{Material, Scene, SceneMatrices, Shape, ShapeKind, TextureTransform, Tube};

fn material(ambient: [f32; 3], diffuse: [f32; 3], specular: [f32; 3], shininess: f32) -> Material {
    Material {
        ambient: ambient.into(),
        diffuse: diffuse.into(),
        specular: specular.into(),
        shininess,
        normal_map: Default::default(),
    }
}

/// A small deterministic generator (xorshift), for the maps' layouts.
struct Dice(u64);

impl Dice {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Hammered metal: overlapping round dents on a jittered `cells × cells`
/// grid, each a paraboloid of its own radius; where dents overlap the
/// deeper wins (the ridges a hammer leaves). Tileable.
fn hammered(size: u32, cells: u32) -> NormalMap {
    let mut dice = Dice(0x9e37_79b9_7f4a_7c15);
    let cell = f64::from(size) / f64::from(cells);
    let dents: Vec<(f64, f64, f64)> = (0..cells * cells)
        .map(|k| {
            let (i, j) = (f64::from(k % cells), f64::from(k / cells));
            let (x, y) = ((i + 0.2 + 0.6 * dice.next()) * cell, (j + 0.2 + 0.6 * dice.next()) * cell);
            (x, y, cell * (0.55 + 0.3 * dice.next()))
        })
        .collect();
    let n = f64::from(size);
    let wrap = |d: f64| d - n * (d / n).round();
    let heights: Vec<f32> = (0..size * size)
        .map(|t| {
            let (x, y) = (f64::from(t % size) + 0.5, f64::from(t / size) + 0.5);
            let depth = dents.iter().fold(0.0_f64, |deepest, &(cx, cy, r)| {
                let d2 = wrap(x - cx).powi(2) + wrap(y - cy).powi(2);
                deepest.max(0.35 * (r * r - d2).max(0.0) / r)
            });
            -depth as f32
        })
        .collect();
    NormalMap::from_heights(size, size, &heights, 1.0, "hammered")
}

/// Rubber: fine value noise on a `period`-texel lattice with a finer
/// octave, shallow. Tileable.
fn rubber(size: u32, period: u32) -> NormalMap {
    let mut dice = Dice(0x2545_f491_4f6c_dd1d);
    let octave = |period: u32, dice: &mut Dice| {
        let cells = size / period;
        let lattice: Vec<f64> = (0..cells * cells).map(|_| dice.next()).collect();
        let at = move |i: u32, j: u32| lattice[((j % cells) * cells + (i % cells)) as usize];
        let smooth = |t: f64| t * t * (3.0 - 2.0 * t);
        move |x: u32, y: u32| {
            let (fx, fy) = (f64::from(x) / f64::from(period), f64::from(y) / f64::from(period));
            let (i, j) = (fx.floor() as u32, fy.floor() as u32);
            let (sx, sy) = (smooth(fx.fract()), smooth(fy.fract()));
            let top = at(i, j) + (at(i + 1, j) - at(i, j)) * sx;
            let bottom = at(i, j + 1) + (at(i + 1, j + 1) - at(i, j + 1)) * sx;
            top + (bottom - top) * sy
        }
    };
    let (coarse, fine) = (octave(period, &mut dice), octave(period / 4, &mut dice));
    let heights: Vec<f32> =
        (0..size * size).map(|t| (3.0 * coarse(t % size, t / size) + fine(t % size, t / size)) as f32).collect();
    NormalMap::from_heights(size, size, &heights, 1.5, "rubber")
}

/// A scratch across one loop of the default tube, on its paint layer: a
/// wavy stroke along the tube around the point picked at the front of the
/// big right-hand loop in the default view (4:3), as a user would paint it.
fn scratch(scene: &Scene) -> PaintLayer {
    let (w, h) = paint_layer_size(&scene.shape, DEFAULT_DENSITY);
    let mut layer = PaintLayer::empty(w, h);
    let atlas = surface_atlas(&scene.shape, &layer).expect("within the memory budget");
    let mesh = geometry::build(&scene.shape);
    let matrices = SceneMatrices::new(scene, 4.0 / 3.0);
    let ray = Ray::through(matrices.model_view_projection, DVec2::new(0.68, -0.1));
    let Some(hit) = ray.and_then(|ray| geometry::PickIndex::new(&mesh).pick(&mesh, &ray)) else {
        return layer;
    };
    let (u0, v0) = ((hit.uv.x * f64::from(w)) as f32, (hit.uv.y * f64::from(h)) as f32);
    let brush = Brush { radius: 6.0, hardness: 0.7, ..Brush::default() };
    let points: Vec<(f32, f32)> = (0..=100)
        .map(|k| k as f32 / 100.0)
        .map(|t| (u0 + (t - 0.5) * 0.09 * w as f32, v0 + 0.1 * h as f32 * (t * 7.0).sin()))
        .collect();
    let (mut stroke, mut dabs) = StrokeEngine::begin(&brush, PointerSample::mouse(points[0]), 1);
    for p in &points[1..] {
        dabs.extend(stroke.to(&brush, PointerSample::mouse(*p)));
    }
    let mut layer_stroke = phongmix::mask::StrokeLayer::new(w, h);
    layer.paint_on_surface(&atlas, &brush, &dabs, &mut layer_stroke, &mut |_, _| {});
    layer
}

/// The shipped models' scenes: the rounded box (its OBJ, texture
/// coordinates per face) and the torus knot (its glTF).
fn model_scene(file: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets").join(file);
    let model = geometry::import_model(&path).unwrap_or_else(|e| panic!("{e} (run the make_models example first)"));
    let mut scene = Scene::with_shape(ShapeKind::Model);
    scene.shape = Shape::Model(phongmix::scene::ModelShape::of(&model));
    scene.shape_memory.model = Some(phongmix::scene::ModelShape::of(&model));
    scene.camera = scene.framed_camera(4.0 / 3.0);
    scene
}

/// A wavy band painted across the box's front faces through the pick, as a user would.
fn band(scene: &Scene) -> PaintLayer {
    let (w, h) = geometry::default_paint_layer_size(&scene.shape);
    let mut layer = PaintLayer::empty(w, h);
    let atlas = surface_atlas(&scene.shape, &layer).expect("within the memory budget");
    let mesh = geometry::build(&scene.shape);
    let index = geometry::PickIndex::new(&mesh);
    let matrices = SceneMatrices::new(scene, 4.0 / 3.0);
    let brush = Brush { radius: 10.0, hardness: 0.6, ..Brush::default() };
    let points: Vec<(f32, f32)> = (0..=160)
        .map(|k| f64::from(k) / 160.0)
        .filter_map(|t| {
            let ndc = DVec2::new(-0.5 + t, 0.25 * (t * 9.0).sin());
            let ray = Ray::through(matrices.model_view_projection, ndc)?;
            let hit = index.pick(&mesh, &ray)?;
            Some(((hit.uv.x * f64::from(w)) as f32, (hit.uv.y * f64::from(h)) as f32))
        })
        .collect();
    let mut last = points[0];
    let (mut stroke, mut dabs) = StrokeEngine::begin(&brush, PointerSample::mouse(last), 1);
    for &p in &points[1..] {
        let jump = (p.0 - last.0).hypot(p.1 - last.1) > 4.0 * brush.radius;
        if jump {
            dabs.extend(stroke.jump(&brush, PointerSample::mouse(p)));
        } else {
            dabs.extend(stroke.to(&brush, PointerSample::mouse(p)));
        }
        last = p;
    }
    let mut layer_stroke = phongmix::mask::StrokeLayer::new(w, h);
    layer.paint_on_surface(&atlas, &brush, &dabs, &mut layer_stroke, &mut |_, _| {});
    layer
}

/// The presets on the shipped models: name, scene, mask, its size, the model file.
fn model_presets() -> Vec<(&'static str, Scene, MaskPattern, u32, &'static str)> {
    let mut painted_box = model_scene("models/rounded-box.obj");
    painted_box.materials = [
        material([0.22, 0.21, 0.19], [0.82, 0.80, 0.74], [0.5, 0.5, 0.5], 40.0),
        material([0.02, 0.05, 0.16], [0.05, 0.15, 0.55], [0.9, 0.9, 0.95], 120.0),
    ];
    painted_box.texture_transform = TextureTransform::tiled(9.0, 6.0);
    let mut knot = model_scene("models/torus-knot.glb");
    knot.materials = [
        material([0.25, 0.18, 0.05], [0.75, 0.55, 0.15], [0.95, 0.85, 0.6], 80.0),
        material([0.03, 0.03, 0.03], [0.08, 0.08, 0.09], [0.2, 0.2, 0.2], 8.0),
    ];
    knot.texture_transform = TextureTransform::tiled(40.0, 2.0);
    vec![
        ("painted-box", painted_box, MaskPattern::Dots, 128, "models/rounded-box.obj"),
        ("torus-knot", knot, MaskPattern::Stripes, 128, "models/torus-knot.glb"),
    ]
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
    single.materials = [copper.clone(), copper];

    let mut high_tiling = Scene::with_shape(ShapeKind::Plane);
    high_tiling.texture_transform =
        TextureTransform { scale: Vec2::splat(48.0), offset: Vec2::ZERO, rotation_deg: 15.0 };
    high_tiling.camera.pitch_deg = 18.0;
    high_tiling.camera.distance = 2.6;
    high_tiling.lights[0].position = Vec3::new(0.0, 2.0, 1.0);

    let candy = Scene {
        materials: [
            material([0.22, 0.22, 0.22], [0.85, 0.85, 0.82], [0.9, 0.9, 0.9], 120.0),
            material([0.30, 0.02, 0.03], [0.80, 0.05, 0.08], [0.9, 0.9, 0.9], 120.0),
        ],
        texture_transform: TextureTransform::tiled(80.0, 1.0),
        ..Scene::default()
    };

    let mut hammered_rubber = Scene::with_shape(ShapeKind::Sphere);
    hammered_rubber.materials = [
        material([0.12, 0.12, 0.13], [0.36, 0.37, 0.40], [0.90, 0.90, 0.92], 60.0),
        material([0.03, 0.03, 0.03], [0.10, 0.10, 0.11], [0.15, 0.15, 0.15], 10.0),
    ];
    hammered_rubber.texture_transform = TextureTransform::tiled(6.0, 3.0);
    hammered_rubber.lights[0].position = Vec3::new(1.5, 2.0, 3.0);
    let [metal, rub] = &mut hammered_rubber.materials;
    metal.normal_map.image = phongmix::scene::NormalMapRef::new(std::sync::Arc::new(hammered(256, 6)));
    rub.normal_map.image = phongmix::scene::NormalMapRef::new(std::sync::Arc::new(rubber(256, 32)));
    rub.normal_map.strength = 1.5;

    vec![
        ("seed-tube", Scene::default(), MaskPattern::Figure, 256),
        ("hammered-metal-vs-rubber", hammered_rubber, MaskPattern::Dots, 128),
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
    let only: Vec<String> = std::env::args().skip(1).collect();
    let mut presets: Vec<_> = library().into_iter().map(|(n, s, p, z)| (n, s, p, z, None)).collect();
    presets.push(("scratched-tube", Scene::default(), MaskPattern::Figure, 256, None));
    presets.extend(model_presets().into_iter().map(|(n, s, p, z, m)| (n, s, p, z, Some(m))));
    for (name, scene, pattern, size, model) in
        presets.into_iter().filter(|p| only.is_empty() || only.iter().any(|o| o == p.0))
    {
        // The shipped names (`NAME.mask.png`, `NAME.paint.png`), which the built-in library includes.
        let mask_name = format!("{name}.mask.png");
        pattern.generate(size).save(&dir.join(&mask_name)).map_err(preset::PresetError::MaskWrite)?;
        let paint = matches!(name, "scratched-tube" | "painted-box").then(|| format!("{name}.paint.png"));
        if let Some(paint_name) = &paint {
            let layer = if name == "painted-box" { band(&scene) } else { scratch(&scene) };
            layer.save(&dir.join(paint_name)).map_err(preset::PresetError::MaskWrite)?;
        }
        let description = String::new();
        let model = model.map(str::to_owned);
        let mut normal_maps = [None, None];
        for (k, named) in normal_maps.iter_mut().enumerate() {
            let Some(map) = scene.materials[k].normal_map.map() else { continue };
            let file_name = format!("{name}.normal{k}.png");
            std::fs::write(dir.join(&file_name), map.to_png())
                .map_err(|e| preset::PresetError::Write(phongmix::fsio::FileError::io("write", &dir, e)))?;
            *named = Some(file_name);
        }
        let file = preset::PresetFile {
            version: preset::FORMAT_VERSION,
            description,
            mask: mask_name,
            paint,
            model,
            normal_maps,
            scene,
        };
        let text = preset::to_text(&file)
            .map_err(|e| preset::PresetError::Encode { path: dir.clone(), problem: e.to_string() })?;
        let path = dir.join(format!("{name}.ron"));
        std::fs::write(&path, text)
            .map_err(|e| preset::PresetError::Write(phongmix::fsio::FileError::io("write", &path, e)))?;
        println!("wrote {} (add its description by hand)", path.display());
    }
    Ok(())
}
