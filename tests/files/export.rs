//! The material export: baked maps against an independent evaluation of
//! the material, the 1× bake against the view, the GLB re-imported and
//! checked by the Khronos glTF validator.

use std::path::{Path, PathBuf};

use glam::{DVec2, DVec3, Vec2};
use phongmix::export::{self, BakeSize, Destination};
use phongmix::mask::{BlendLayers, BlendMask, MaskPattern};
use phongmix::scene::{MaskFilter, Scene, ShapeKind};
use phongmix::shading::{Lights, fragment_color, pixel_samples};

use crate::support::{file_names, run_phongmix, stderr_and_stdout, temp_dir};

fn layers(mask: &BlendMask) -> BlendLayers<'_> {
    BlendLayers { pattern: mask, paint: None }
}

#[test]
fn a_uniform_mask_bakes_the_blended_material_everywhere() {
    let scene = Scene::default();
    let mask = BlendMask::filled(8, 8, 0.25);
    let baked = export::bake(&scene, layers(&mask), (64, 16)).unwrap();
    let expected = phongmix::shading::blend(&scene.materials, 0.25);
    for i in 0..baked.beta.len() {
        assert!((baked.beta[i] - 0.25).abs() < 1e-6, "texel {i}: β {}", baked.beta[i]);
        assert!((baked.material_at(i).diffuse - expected.diffuse).length() < 1e-6);
    }
    assert!(baked.normal.is_none(), "no normal map: no normal bake");
}

/// β at `uv` averaged over a `k × k` grid inside the texel, independently of the bake.
fn box_average(scene: &Scene, mask: &BlendMask, (w, h): (u32, u32), (x, y): (u32, u32), k: u32) -> f64 {
    let m = phongmix::scene::texture_matrix(&scene.texture_transform);
    let mut sum = 0.0;
    for j in 0..k {
        for i in 0..k {
            let uv = DVec2::new(
                (f64::from(x) + (f64::from(i) + 0.5) / f64::from(k)) / f64::from(w),
                (f64::from(y) + (f64::from(j) + 0.5) / f64::from(k)) / f64::from(h),
            );
            sum += mask.sample(m.transform_point2(uv), MaskFilter::Bilinear);
        }
    }
    sum / f64::from(k * k)
}

#[test]
fn the_tiled_pattern_is_resolved_through_the_texture_matrix() {
    let mut scene = Scene::default();
    scene.texture_transform.scale = Vec2::new(7.0, 3.0);
    scene.texture_transform.rotation_deg = 30.0;
    scene.texture_transform.offset = Vec2::new(0.1, 0.4);
    let mask = MaskPattern::Checker.generate(32);
    let size = (96, 48);
    let baked = export::bake(&scene, layers(&mask), size).unwrap();
    let mut worst: f64 = 0.0;
    for (x, y) in [(0, 0), (5, 7), (40, 20), (95, 47), (63, 1), (17, 33)] {
        let exact = box_average(&scene, &mask, size, (x, y), 64);
        worst = worst.max((f64::from(baked.beta[(y * size.0 + x) as usize]) - exact).abs());
    }
    assert!(worst < 0.03, "bake vs a 64×64 box average: {worst}");
}

#[test]
fn extreme_tiling_bakes_the_patterns_mean_and_stays_finite() {
    let mut scene = Scene::default();
    scene.texture_transform.scale = Vec2::splat(1e5);
    let mask = MaskPattern::Checker.generate(64);
    let baked = export::bake(&scene, layers(&mask), (32, 8)).unwrap();
    let mean = mask.values().iter().map(|&v| f64::from(v)).sum::<f64>() / mask.values().len() as f64;
    assert!(baked.beta.iter().all(|b| (f64::from(*b) - mean).abs() < 1e-6), "each texel holds thousands of tiles");
}

#[test]
fn normal_maps_are_baked_blended_and_unit() {
    let loaded = phongmix::preset::load_file_or_built_in(Path::new("hammered-metal-vs-rubber")).unwrap();
    let layers = BlendLayers { pattern: &loaded.mask, paint: loaded.paint.as_ref() };
    let baked = export::bake(&loaded.scene, layers, (128, 32)).unwrap();
    let normals = baked.normal.as_ref().expect("the preset's materials have normal maps");
    assert!(normals.iter().all(|n| (glam::Vec3::from(*n).length() - 1.0).abs() < 1e-4 && n[2] > 0.0));
    assert!(normals.iter().any(|n| n[2] < 0.99), "the hammered map bends the normal somewhere");
}

/// Phong shading of every pixel of a `size` view, with β and the material
/// either the scene's own (`baked` None) or the bake's, sampled at the pixel's surface point.
fn view_image(
    scene: &Scene,
    layers: BlendLayers<'_>,
    baked: Option<&export::BakedMaterial>,
    size: (u32, u32),
) -> image::RgbaImage {
    let samples = pixel_samples(scene, layers, size).unwrap();
    let lights = Lights::of(scene);
    image::RgbaImage::from_fn(size.0, size.1, |x, y| {
        let colour = match &samples[(y * size.0 + x) as usize] {
            None => phongmix::scene::BACKGROUND.as_dvec3(),
            Some(s) => match baked {
                None => fragment_color(scene, &lights, &s.dirs, s.beta),
                Some(b) => phongmix::shading::phong(&b.sample(s.uv).0, &lights, &s.dirs),
            },
        };
        let q = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        image::Rgba([q(colour.x), q(colour.y), q(colour.z), 255])
    })
}

/// The stated bound: a bake at its default size, shown at the editor's
/// default view size, differs from the scene's own shading by at most this FLIP mean.
const BAKE_FLIP: f32 = 0.02;

#[test]
fn a_bake_at_its_default_size_shows_what_the_view_shows() {
    for name in ["seed-tube", "glossy-sphere", "glossy-plane", "high-tiling-checker", "scratched-tube"] {
        let loaded = phongmix::preset::load_file_or_built_in(Path::new(name)).unwrap();
        let layers = BlendLayers { pattern: &loaded.mask, paint: loaded.paint.as_ref() };
        let size = export::bake_size(&loaded.scene, layers, BakeSize::Auto);
        let baked = export::bake(&loaded.scene, layers, size).unwrap();
        let view = (480, 360);
        let own = view_image(&loaded.scene, layers, None, view);
        let from_bake = view_image(&loaded.scene, layers, Some(&baked), view);
        let error = phongmix::accuracy::image_error(&own, &from_bake).flip_mean;
        println!("{name}: bake {size:?}, FLIP {error:.4}");
        assert!(error <= BAKE_FLIP, "{name}: the bake shows FLIP {error} from the view (bound {BAKE_FLIP})");
    }
}

#[test]
fn the_maps_folder_names_every_map_its_encoding_and_range() {
    let dir = temp_dir("export-maps");
    let out = dir.join("maps");
    let run = run_phongmix(
        &["export", "--preset", "hammered-metal-vs-rubber", "--out", out.to_str().unwrap(), "--size", "64x32"],
        &[],
    );
    assert!(run.status.success(), "{}", stderr_and_stdout(&run));
    let expected =
        ["ambient.png", "beta.png", "diffuse.png", "material.json", "normal.png", "shininess.png", "specular.png"];
    assert_eq!(file_names(&out), expected);
    let sidecar: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("material.json")).unwrap()).unwrap();
    assert_eq!(sidecar["size"], serde_json::json!([64, 32]));
    let maps = sidecar["maps"].as_array().unwrap();
    assert_eq!(maps.len(), 6);
    let shininess = maps.iter().find(|m| m["quantity"] == "shininess").unwrap();
    assert_eq!(shininess["encoding"], "linear16");
    let loaded = phongmix::preset::load_file_or_built_in(Path::new("hammered-metal-vs-rubber")).unwrap();
    let [a, b] = [0, 1].map(|k| f64::from(loaded.scene.materials[k].shininess));
    assert_eq!(shininess["range"], serde_json::json!([a.min(b), a.max(b)]));
    let decode = |name: &str| image::open(out.join(name)).unwrap();
    assert!(matches!(decode("shininess.png"), image::DynamicImage::ImageLuma16(_)));
    assert!(matches!(decode("normal.png"), image::DynamicImage::ImageRgb16(_)));
    let diffuse = decode("diffuse.png").to_rgb8();
    let beta = decode("beta.png").to_luma16();
    for (x, y) in [(0, 0), (10, 20), (63, 31)] {
        let b = f64::from(beta.get_pixel(x, y).0[0]) / 65535.0;
        let want = phongmix::shading::blend(&loaded.scene.materials, b).diffuse;
        let got = DVec3::from_array(diffuse.get_pixel(x, y).0.map(|c| f64::from(c) / 255.0));
        assert!((got - want).abs().max_element() <= 1.0 / 255.0, "texel ({x}, {y}): {got} vs {want}");
    }
    let text = String::from_utf8_lossy(&std::fs::read(out.join("shininess.png")).unwrap()).into_owned();
    assert!(text.contains("Range") && text.contains("iTXt"), "the range travels in the PNG itself");
}

#[test]
fn a_destination_that_is_a_plain_file_is_refused_by_name() {
    let dir = temp_dir("export-destination");
    let file = dir.join("notes.txt");
    std::fs::write(&file, "keep me").unwrap();
    let run = run_phongmix(&["export", "--out", file.to_str().unwrap(), "--size", "8x8"], &[]);
    assert!(!run.status.success());
    let text = stderr_and_stdout(&run);
    assert!(text.contains("notes.txt") && text.contains(".glb"), "{text}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    let run = run_phongmix(&["export", "--out", dir.join("m").to_str().unwrap(), "--texels-per-unit", "1e9"], &[]);
    assert!(!run.status.success() && stderr_and_stdout(&run).contains("texel density"));
}

/// The JSON chunk of a GLB and its binary chunk.
fn glb_parts(bytes: &[u8]) -> (serde_json::Value, Vec<u8>) {
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    let json_len = word(12);
    let json = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    (json, bytes[bin_at + 8..bin_at + 8 + word(bin_at)].to_vec())
}

/// The bytes of accessor `k` of a GLB (tightly packed, as phongmix writes them).
fn accessor_bytes<'a>(json: &serde_json::Value, bin: &'a [u8], k: usize) -> &'a [u8] {
    let view = &json["bufferViews"][json["accessors"][k]["bufferView"].as_u64().unwrap() as usize];
    let (at, len) = (view["byteOffset"].as_u64().unwrap() as usize, view["byteLength"].as_u64().unwrap() as usize);
    &bin[at..at + len]
}

/// The image `name` embedded in a GLB.
fn glb_image(json: &serde_json::Value, bin: &[u8], name: &str) -> image::RgbImage {
    let image = json["images"].as_array().unwrap().iter().find(|i| i["name"] == name).unwrap();
    let view = &json["bufferViews"][image["bufferView"].as_u64().unwrap() as usize];
    let (at, len) = (view["byteOffset"].as_u64().unwrap() as usize, view["byteLength"].as_u64().unwrap() as usize);
    image::load_from_memory(&bin[at..at + len]).unwrap().to_rgb8()
}

#[test]
fn the_glb_round_trips_its_mesh_and_maps() {
    let dir = temp_dir("export-glb");
    let (glb, maps) = (dir.join("tube.glb"), dir.join("maps"));
    let scene = Scene::with_shape(ShapeKind::Tube);
    let mask = MaskPattern::Checker.generate(64);
    let size = BakeSize::Texels(128, 32);
    let summary = export::export(&scene, layers(&mask), size, &Destination::Glb(glb.clone())).unwrap();
    let fit = summary.fit.expect("a GLB is fitted");
    assert!(fit.fitted_flip <= fit.initial_flip + 1e-6, "the fit never ends worse than where it began");
    export::export(&scene, layers(&mask), size, &Destination::Maps(maps.clone())).unwrap();
    let (json, bin) = glb_parts(&std::fs::read(&glb).unwrap());
    let diffuse = image::open(maps.join("diffuse.png")).unwrap().to_rgb8();
    assert_eq!(glb_image(&json, &bin, "baseColor"), diffuse, "base colour = the diffuse map");
    assert_eq!(glb_image(&json, &bin, "specularColor"), image::open(maps.join("specular.png")).unwrap().to_rgb8());
    let material = &json["materials"][0];
    assert_eq!(material["pbrMetallicRoughness"]["metallicFactor"], 0.0);
    assert!(
        (material["extensions"]["KHR_materials_ior"]["ior"].as_f64().unwrap() - fit.conversion.ior()).abs() < 1e-12
    );

    let model = phongmix::model::load(&glb).unwrap();
    let mesh = phongmix::geometry::build(&scene.shape);
    // The surface node carries the scene's model matrix; the importer applies it.
    let model_view = phongmix::scene::SceneMatrices::new(&scene, 4.0 / 3.0).model_view;
    let model_matrix = scene.camera.view_matrix().inverse() * model_view;
    assert_eq!(model.indices.len(), mesh.indices.len(), "every triangle comes back");
    let uvs = model.uvs.as_ref().expect("texture coordinates come back");
    let tangents = model.tangents.as_ref().expect("tangents come back");
    // Triangles as (position, texture coordinate) corner sets, quantized: the
    // importer may order them its own way.
    let key =
        |p: glam::DVec3, uv: Vec2| [p.x, p.y, p.z, f64::from(uv.x), f64::from(uv.y)].map(|v| (v * 1e4).round() as i64);
    let triangles = |corners: &mut dyn Iterator<Item = [i64; 5]>| {
        let mut all: Vec<[[i64; 5]; 3]> = Vec::new();
        while let (Some(a), Some(b), Some(c)) = (corners.next(), corners.next(), corners.next()) {
            let mut t = [a, b, c];
            t.sort();
            all.push(t);
        }
        all.sort();
        all
    };
    // The importer centres a model on its bounding box; so does the comparison.
    let placed: Vec<glam::DVec3> = mesh.positions.iter().map(|p| model_matrix.transform_point3(p.as_dvec3())).collect();
    let centre = |points: &mut dyn Iterator<Item = glam::DVec3>| {
        let (lo, hi) = points.fold((glam::DVec3::MAX, glam::DVec3::MIN), |(lo, hi), p| (lo.min(p), hi.max(p)));
        (lo + hi) / 2.0
    };
    let (c_out, c_in) =
        (centre(&mut placed.iter().copied()), centre(&mut model.positions.iter().map(|p| p.as_dvec3())));
    let exported = triangles(&mut mesh.indices.iter().map(|&i| key(placed[i as usize] - c_out, mesh.uvs[i as usize])));
    let imported = triangles(
        &mut model.indices.iter().map(|&j| key(model.positions[j as usize].as_dvec3() - c_in, uvs[j as usize])),
    );
    assert_eq!(exported.len(), imported.len());
    let off = exported.iter().zip(&imported).filter(|(a, b)| a != b).count();
    let first = exported.iter().zip(&imported).find(|(a, b)| a != b);
    assert_eq!(off, 0, "the same triangles with the same texture coordinates; first apart: {first:?}");
    assert!(
        tangents.iter().all(|t| f64::from(t.w) == phongmix::geometry::PARAMETRIC_HANDEDNESS),
        "handedness comes back in w"
    );
    // glTF's front faces are counter-clockwise: each triangle, as the file
    // holds it, winds about its own normals.
    let floats = |k: usize| -> Vec<glam::Vec3> { bytemuck::pod_collect_to_vec(accessor_bytes(&json, &bin, k)) };
    let (positions, normals) = (floats(0), floats(1));
    let indices: Vec<u32> = bytemuck::pod_collect_to_vec(accessor_bytes(&json, &bin, 4));
    let clockwise = indices
        .chunks_exact(3)
        .filter(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
            let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
            face.dot(normals[a] + normals[b] + normals[c]) < 0.0
        })
        .count();
    assert_eq!(clockwise, 0, "triangles wound against their normals");
}

/// Where `scripts/test` installs the Khronos validator.
fn node_modules() -> PathBuf {
    std::env::var_os("PHONGMIX_NODE_MODULES")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target/npm/node_modules"))
}

/// Every shipped preset exported once (bake, fit, GLB) for the tests that
/// hand the files to other tools, with phongmix's own f64 glTF-PBR render
/// of each at [`THREE_SIZE`] (unshadowed: glTF has no shadow flag).
struct ShippedExports {
    dir: PathBuf,
    names: Vec<&'static str>,
    files: Vec<PathBuf>,
    references: Vec<image::RgbaImage>,
}

/// The size three.js renders each export at.
const THREE_SIZE: (u32, u32) = (320, 240);

/// [`ShippedExports`], made by whichever test asks first.
fn shipped_exports() -> &'static ShippedExports {
    static EXPORTS: std::sync::OnceLock<ShippedExports> = std::sync::OnceLock::new();
    EXPORTS.get_or_init(|| {
        use rayon::prelude::*;
        let dir = temp_dir("export-shipped");
        let names: Vec<&str> = phongmix::preset::LIBRARY.iter().map(|p| p.name).collect();
        // The presets side by side: their bakes and fits use every core only in part.
        let made: Vec<(PathBuf, image::RgbaImage)> = names
            .par_iter()
            .map(|&name| {
                let loaded = phongmix::preset::load_file_or_built_in(Path::new(name)).unwrap();
                let layers = BlendLayers { pattern: &loaded.mask, paint: loaded.paint.as_ref() };
                let size = export::bake_size(&loaded.scene, layers, BakeSize::Auto);
                let baked = export::bake(&loaded.scene, layers, size).unwrap();
                let fit = export::fit::fit(&loaded.scene, layers, &baked).unwrap();
                let glb = dir.join(format!("{name}.glb"));
                std::fs::write(&glb, export::glb::write_glb(&loaded.scene, &baked, &fit.conversion).unwrap()).unwrap();
                let mut unshadowed = loaded.scene.clone();
                unshadowed.lights.iter_mut().for_each(|l| l.shadow = false);
                // One sample per pixel, as three.js draws without antialiasing.
                let (_, reference) =
                    export::fit::own_view_images(&unshadowed, layers, &baked, &fit.conversion, THREE_SIZE).unwrap();
                reference.save(dir.join(format!("{name}.reference.png"))).unwrap();
                (glb, reference)
            })
            .collect();
        let (files, references) = made.into_iter().unzip();
        ShippedExports { dir, names, files, references }
    })
}

/// Every shipped preset's GLB at its default bake size, and one written by
/// `phongmix export` at a size of its own, pass the Khronos validator with
/// no error and no warning.
#[test]
fn every_shipped_preset_exports_a_glb_the_khronos_validator_passes() {
    let modules = node_modules();
    assert!(
        modules.join("gltf-validator").is_dir(),
        "the Khronos glTF validator is not at {}: run scripts/test, which installs it",
        modules.display()
    );
    let mut files = shipped_exports().files.clone();
    let by_cli = temp_dir("export-validator").join("painted-box.glb");
    let run = run_phongmix(
        &["export", "--preset", "painted-box", "--out", by_cli.to_str().unwrap(), "--size", "256x128"],
        &[],
    );
    assert!(run.status.success(), "{}", stderr_and_stdout(&run));
    files.push(by_cli);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/validate-gltf.mjs");
    let out = std::process::Command::new("node")
        .arg(script)
        .args(&files)
        .env("NODE_PATH", &modules)
        .output()
        .expect("run node (scripts/test installs it)");
    assert!(out.status.success(), "{}", stderr_and_stdout(&out));
    let reports: Vec<serde_json::Value> =
        String::from_utf8_lossy(&out.stdout).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(reports.len(), files.len());
    for report in &reports {
        assert_eq!((report["errors"].as_u64(), report["warnings"].as_u64()), (Some(0), Some(0)), "{report:#}");
    }
}

/// The stated bound: three.js (in headless Chromium) renders an exported
/// GLB within this FLIP mean of phongmix's own f64 glTF-PBR render of it.
const THREE_FLIP: f32 = 0.05;

#[test]
fn three_js_renders_the_glb_as_phongmix_s_gltf_reference_does() {
    let modules = node_modules();
    for package in ["three", "playwright-core"] {
        assert!(
            modules.join(package).is_dir(),
            "{package} is not in {}: run scripts/test, which installs it",
            modules.display()
        );
    }
    let shipped = shipped_exports();
    let dir = temp_dir("export-three");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/render-gltf.mjs");
    let background = phongmix::scene::BACKGROUND;
    let out = std::process::Command::new("node")
        .arg(script)
        .arg(format!("{}x{}", THREE_SIZE.0, THREE_SIZE.1))
        .arg(format!("{},{},{}", background.x, background.y, background.z))
        .arg(&dir)
        .args(&shipped.files)
        .env("NODE_PATH", &modules)
        .output()
        .expect("run node (scripts/test installs it)");
    assert!(out.status.success(), "{}", stderr_and_stdout(&out));
    for (name, reference) in shipped.names.iter().zip(&shipped.references) {
        let three = image::open(dir.join(format!("{name}.png"))).unwrap().to_rgba8();
        let error = phongmix::accuracy::image_error(reference, &three).flip_mean;
        println!("{name}: three.js vs phongmix's glTF reference: FLIP {error:.4}");
        assert!(
            error <= THREE_FLIP,
            "{name}: three.js is FLIP {error} from the glTF reference ({})",
            shipped.dir.display()
        );
    }
}
