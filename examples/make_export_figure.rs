//! Writes docs/export.png: for each named preset, phongmix's f64 Phong
//! render, the f64 glTF-PBR render of its exported material (the fitted
//! conversion) and three.js's render of the exported GLB in headless
//! Chromium (scripts/render-gltf.mjs, with the node modules scripts/test
//! installs), as the README's export section shows them; and prints the
//! README's table of the fit for every shipped preset.
//!
//! `cargo run --release --example make_export_figure [OUT] [PRESET…]`

use std::path::Path;

use image::RgbaImage;
use phongmix::export::{self, BakeSize};
use phongmix::mask::BlendLayers;

/// Each picture's size.
const SIZE: (u32, u32) = (240, 180);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = args.next().unwrap_or_else(|| "docs/export.png".to_owned());
    let mut names: Vec<String> = args.collect();
    if names.is_empty() {
        names = ["seed-tube", "hammered-metal-vs-rubber", "torus-knot"].map(String::from).to_vec();
    }
    println!("| preset | ior | roughness a | roughness b | FLIP before the fit | FLIP fitted | own view |");
    println!("|---|---|---|---|---|---|---|");
    for preset in phongmix::preset::LIBRARY {
        let loaded = phongmix::preset::load_file_or_built_in(Path::new(preset.name))?;
        let layers = BlendLayers { pattern: &loaded.mask, paint: loaded.paint.as_ref() };
        let baked = export::bake(&loaded.scene, layers, export::bake_size(&loaded.scene, layers, BakeSize::Auto))?;
        let r = export::fit::fit(&loaded.scene, layers, &baked)?;
        let c = r.conversion;
        println!(
            "| {} | {:.3} | {:.3} | {:.3} | {:.4} | {:.4} | {:.4} |",
            preset.name,
            c.ior(),
            c.roughness_scale,
            c.roughness_power,
            r.initial_flip,
            r.fitted_flip,
            r.per_view[0]
        );
    }
    let work = std::env::temp_dir().join("phongmix-export-figure");
    std::fs::create_dir_all(&work)?;
    let mut rows: Vec<[RgbaImage; 2]> = Vec::new();
    let mut glbs = Vec::new();
    for name in &names {
        let loaded = phongmix::preset::load_file_or_built_in(Path::new(name))?;
        let layers = BlendLayers { pattern: &loaded.mask, paint: loaded.paint.as_ref() };
        let baked = export::bake(&loaded.scene, layers, export::bake_size(&loaded.scene, layers, BakeSize::Auto))?;
        let fit = export::fit::fit(&loaded.scene, layers, &baked)?;
        let glb = work.join(format!("{name}.glb"));
        std::fs::write(&glb, export::glb::write_glb(&loaded.scene, &baked, &fit.conversion)?)?;
        glbs.push(glb);
        let (phong, pbr) = export::fit::own_view_images(&loaded.scene, layers, &baked, &fit.conversion, SIZE)?;
        rows.push([phong, pbr]);
    }
    let background = phongmix::scene::BACKGROUND;
    let status = std::process::Command::new("node")
        .arg("scripts/render-gltf.mjs")
        .arg(format!("{}x{}", SIZE.0, SIZE.1))
        .arg(format!("{},{},{}", background.x, background.y, background.z))
        .arg(&work)
        .args(&glbs)
        .env("NODE_PATH", "target/npm/node_modules")
        .status()?;
    if !status.success() {
        return Err("three.js could not render the exports (run scripts/test once to install its modules)".into());
    }
    let (w, h) = SIZE;
    let mut figure = RgbaImage::new(3 * w, h * rows.len() as u32);
    for (k, ([phong, pbr], name)) in rows.iter().zip(&names).enumerate() {
        let three = image::open(work.join(format!("{name}.png")))?.to_rgba8();
        let y = i64::from(h) * k as i64;
        for (column, picture) in [phong, pbr, &three].into_iter().enumerate() {
            image::imageops::replace(&mut figure, picture, i64::from(w) * column as i64, y);
        }
    }
    figure.save(&out)?;
    println!("wrote {out}");
    Ok(())
}
