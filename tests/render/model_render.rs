//! Imported models on the GPU: the same mesh as OBJ and as glTF renders the
//! same, and the GPU matches the f64 reference, which shades the triangles
//! themselves (interpolated normals and tangents in f64), within the bounds
//! of the parametric shapes (FLIP mean ≤ 0.01 in Phong and the β view).

use std::path::Path;

use phongmix::accuracy::image_error;
use phongmix::geometry::model_samples as samples;
use phongmix::mask::BlendMask;
use phongmix::model::{self, ModelData, export};
use phongmix::scene::{Lighting, ModelShape, Scene, ShadingMode, Shape, ShapeKind};
use phongmix::shading::{ReferenceOptions, render_reference};

const SIZE: (u32, u32) = (256, 192);

fn scene_of(data: ModelData) -> Scene {
    let stored = std::sync::Arc::new(phongmix::model::StoredModel::new(data));
    let mut scene = Scene::with_shape(ShapeKind::Model);
    scene.shape = Shape::Model(ModelShape::of(&stored));
    scene.camera = scene.framed_camera(SIZE.0 as f32 / SIZE.1 as f32);
    scene
}

fn import(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> ModelData {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    model::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_same_mesh_as_obj_and_as_gltf_renders_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let knot = samples::torus_knot(240, 12);
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let from_obj =
        offscreen.render_rgba8(&scene_of(import(dir.path(), "k.obj", export::to_obj(&knot))), &mask, SIZE).unwrap();
    let from_glb =
        offscreen.render_rgba8(&scene_of(import(dir.path(), "k.glb", export::to_glb(&knot))), &mask, SIZE).unwrap();
    let error = image_error(&from_obj, &from_glb);
    println!("OBJ vs GLB: FLIP mean {:.5}", error.flip_mean);
    assert!(error.flip_mean <= 0.01, "FLIP mean {}", error.flip_mean);
    let covered = from_obj.pixels().filter(|p| p.0[2] > 40 || p.0[0] > 40).count();
    assert!(covered > 2000, "the knot is drawn ({covered} px)");
}

fn check_against_reference(name: &str, scene: &Scene, bound: f32) {
    let mask = BlendMask::default();
    let gpu = crate::support::offscreen().render_rgba8(scene, &mask, SIZE).unwrap_or_else(|e| panic!("{e}"));
    let reference = render_reference(scene, &mask, SIZE.0, SIZE.1, ReferenceOptions::default()).unwrap().to_rgba8();
    let error = image_error(&reference, &gpu);
    println!("{name}: FLIP mean {:.4}", error.flip_mean);
    if error.flip_mean > bound {
        let dir = crate::support::artifact_dir();
        let _ = gpu.save(dir.join(format!("{name}-gpu.png")));
        let _ = reference.save(dir.join(format!("{name}-reference.png")));
    }
    assert!(error.flip_mean <= bound, "{name}: FLIP mean {} > {bound}", error.flip_mean);
    let background = *gpu.get_pixel(0, 0);
    let covered = gpu.pixels().filter(|p| **p != background).count();
    assert!(covered > 3000, "{name}: the model covers the image ({covered} px)");
}

#[test]
fn imported_models_match_the_reference() {
    let dir = tempfile::tempdir().unwrap();
    let knot = import(dir.path(), "knot.glb", export::to_glb(&samples::torus_knot(360, 16)));
    // No normals, no texture coordinates: derived normals, the box atlas, MikkTSpace.
    let mut bare = samples::rounded_box(1.6, 0.3, 8);
    bare.normals = None;
    bare.uvs = None;
    let bare = import(dir.path(), "bare.obj", export::to_obj(&bare));
    assert!(bare.normals.is_none() && bare.uvs.is_none());
    for (name, data) in [("knot", knot), ("bare-box", bare)] {
        let mut scene = scene_of(data);
        check_against_reference(&format!("{name}-phong"), &scene, 0.01);
        scene.shading = ShadingMode::BlendMask;
        check_against_reference(&format!("{name}-beta"), &scene, 0.01);
        scene.shading = ShadingMode::TwoMaterialPhong;
        scene.quality.lighting = Lighting::PerVertex;
        check_against_reference(&format!("{name}-per-vertex"), &scene, 0.01);
    }
}

#[test]
fn a_scene_whose_model_is_not_loaded_draws_nothing_and_does_not_fail() {
    let scene = Scene { shape: Shape::Model(ModelShape::default()), ..Scene::default() };
    let image = crate::support::offscreen().render_rgba8(&scene, &BlendMask::default(), (64, 48)).unwrap();
    let background = image.get_pixel(0, 0);
    assert!(image.pixels().all(|p| p == background));
}
