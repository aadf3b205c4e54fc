//! Writes docs/export.png: for each named preset, phongmix's f64 Phong
//! render beside the f64 glTF-PBR render of its exported material (the
//! fitted conversion), as the README's export section shows them; and
//! prints the README's table of the fit for every shipped preset.
//!
//! `cargo run --release --example make_export_figure [OUT] [PRESET…]`

use image::RgbaImage;
use phongmix::export::{self, BakeSize};
use phongmix::mask::BlendLayers;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = args.next().unwrap_or_else(|| "docs/export.png".to_owned());
    let mut names: Vec<String> = args.collect();
    if names.is_empty() {
        names = ["seed-tube", "hammered-metal-vs-rubber"].map(String::from).to_vec();
    }
    println!("| preset | ior | roughness a | roughness b | FLIP before the fit | FLIP fitted | own view |");
    println!("|---|---|---|---|---|---|---|");
    let mut rows: Vec<(RgbaImage, RgbaImage)> = Vec::new();
    for preset in phongmix::preset::LIBRARY {
        let loaded = phongmix::preset::load_file_or_built_in(std::path::Path::new(preset.name))?;
        let layers = BlendLayers { pattern: &loaded.mask, paint: loaded.paint.as_ref() };
        let baked = export::bake(&loaded.scene, layers, export::bake_size(&loaded.scene, layers, BakeSize::Auto))?;
        let r = export::fit::fit(&loaded.scene, layers, &baked)?;
        let c = r.conversion;
        println!(
            "| {} | {:.3} | {:.3} | {:.3} | {:.4} | {:.4} | {:.4} |",
            preset.name, c.ior, c.roughness_scale, c.roughness_power, r.initial_flip, r.fitted_flip, r.per_view[0]
        );
    }
    for name in &names {
        let loaded = phongmix::preset::load_file_or_built_in(std::path::Path::new(name))?;
        let layers = BlendLayers { pattern: &loaded.mask, paint: loaded.paint.as_ref() };
        let size = export::bake_size(&loaded.scene, layers, BakeSize::Auto);
        let baked = export::bake(&loaded.scene, layers, size)?;
        let report = export::fit::fit(&loaded.scene, layers, &baked)?;
        rows.push(export::fit::own_view_images(&loaded.scene, layers, &baked, &report.conversion)?);
    }
    let (w, h) = export::fit::FIT_SIZE;
    let mut figure = RgbaImage::new(2 * w, h * rows.len() as u32);
    for (k, (phong, pbr)) in rows.iter().enumerate() {
        image::imageops::replace(&mut figure, phong, 0, i64::from(h) * k as i64);
        image::imageops::replace(&mut figure, pbr, i64::from(w), i64::from(h) * k as i64);
    }
    figure.save(&out)?;
    println!("wrote {out}");
    Ok(())
}
