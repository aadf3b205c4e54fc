//! Writes docs/painting.png, the README's painting figure: a stroke
//! mirrored across a model plane on the glossy sphere's paint layer, a stroke with
//! 4 repeats along the seed tube, and the seed tube's paint layer filled by
//! the ambient-occlusion generator (its coils occlude each other) — each
//! painted with the editor's own brush, symmetry and generator code and
//! drawn by the renderer.
//!
//! `cargo run --release --example make_painting_figure [OUT]`

use std::path::Path;

use image::RgbaImage;
use phongmix::geometry::{default_paint_layer_size, generator_field, surface_atlas};
use phongmix::mask::{
    BlendLayers, Brush, Generator, Levels, PaintLayer, PointerSample, StrokeEngine, StrokeLayer, Symmetry,
};

/// Each picture's size.
const SIZE: (u32, u32) = (360, 270);

/// A wavy stroke from `from` to `to` (fractions of the layer), `radius` a
/// fraction of the layer's width, painted with `symmetry`.
fn stroke(
    scene: &phongmix::scene::Scene,
    (from, to): ((f32, f32), (f32, f32)),
    radius: f32,
    symmetry: Symmetry,
) -> PaintLayer {
    let (w, h) = default_paint_layer_size(&scene.shape);
    let mut layer = PaintLayer::empty(w, h);
    let atlas = surface_atlas(&scene.shape, &layer).expect("within the memory budget");
    let brush = Brush { radius: radius * w as f32, hardness: 0.7, value: 1.0, ..Brush::default() };
    let at = |t: f32| {
        let wobble = 0.04 * (t * 12.0).sin();
        (((from.0 + (to.0 - from.0) * t) + wobble * 0.3) * w as f32, (from.1 + (to.1 - from.1) * t + wobble) * h as f32)
    };
    let (mut engine, mut dabs) = StrokeEngine::begin(&brush, PointerSample::mouse(at(0.0)), 1);
    for k in 1..=200 {
        dabs.extend(engine.to(&brush, PointerSample::mouse(at(k as f32 / 200.0))));
    }
    let dabs: Vec<_> = dabs.iter().flat_map(|d| symmetry.copies(&atlas, d)).collect();

    let mut painted = StrokeLayer::new(w, h);
    layer.paint_on_surface(&atlas, &brush, &dabs, &mut painted, &mut |_, _| {});
    layer
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "docs/painting.png".to_owned());
    let mut offscreen = phongmix::gpu::OffscreenRenderer::new()?;
    let sphere = phongmix::preset::load_file_or_built_in(Path::new("glossy-sphere"))?;
    let tube = phongmix::preset::load_file_or_built_in(Path::new("seed-tube"))?;
    // A stroke beside the middle of the view, mirrored across the model plane
    // nearest the line of sight: the stroke and its image both show.
    let mut sphere_scene = sphere.scene.clone();
    sphere_scene.camera.pitch_deg = 0.0;
    let mesh = phongmix::geometry::build(&sphere_scene.shape);
    let matrices = phongmix::scene::SceneMatrices::new(&sphere_scene, f64::from(SIZE.0) / f64::from(SIZE.1));
    let ray =
        phongmix::geometry::Ray::through(matrices.model_view_projection, glam::DVec2::ZERO).ok_or("no view ray")?;
    let hit = phongmix::geometry::pick(&mesh, &ray).ok_or("the sphere is not in the middle of the view")?;
    let axis = (0..3).min_by(|a, b| hit.position[*a].abs().total_cmp(&hit.position[*b].abs())).unwrap_or(0);
    let mut mirror = Symmetry { mirror: [false; 3], repeats: 1 };
    mirror.mirror[axis] = true;
    let (u, v) = (hit.uv.x as f32, hit.uv.y as f32);
    let mirrored = stroke(&sphere_scene, ((u - 0.1, v - 0.22), (u + 0.1, v - 0.12)), 0.01, mirror);
    let four = Symmetry { mirror: [false; 3], repeats: 4 };
    let repeated = stroke(&tube.scene, ((0.02, 0.0), (0.1, 1.0)), 0.006, four);
    let (w, h) = default_paint_layer_size(&tube.scene.shape);
    let atlas = surface_atlas(&tube.scene.shape, &PaintLayer::empty(w, h))?;
    let levels = Levels { black: 0.5, white: 0.95, ..Levels::default() };
    let occlusion: Vec<f32> = generator_field(&tube.scene.shape, &atlas, &Generator::Occlusion { reach: 1.0 })
        .iter()
        .map(|v| levels.apply(*v))
        .collect();
    let generated = PaintLayer::from_straight(w, h, &occlusion, &vec![1.0; occlusion.len()]);
    // The tube's strokes over plain material 0, so the four copies stand out.
    let plain = phongmix::mask::BlendMask::filled(4, 4, 0.0);
    let pictures = [
        offscreen.render_rgba8(&sphere_scene, BlendLayers { pattern: &sphere.mask, paint: Some(&mirrored) }, SIZE)?,
        offscreen.render_rgba8(&tube.scene, BlendLayers { pattern: &plain, paint: Some(&repeated) }, SIZE)?,
        offscreen.render_rgba8(&tube.scene, BlendLayers { pattern: &tube.mask, paint: Some(&generated) }, SIZE)?,
    ];
    let mut figure = RgbaImage::new(SIZE.0 * pictures.len() as u32, SIZE.1);
    for (k, picture) in pictures.iter().enumerate() {
        image::imageops::replace(&mut figure, picture, i64::from(SIZE.0) * k as i64, 0);
    }
    figure.save(&out)?;
    println!("wrote {out}");
    Ok(())
}
