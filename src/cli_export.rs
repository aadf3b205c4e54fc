//! `phongmix export`: the material as baked maps in a folder, or as a GLB
//! whose PBR material is fitted to the Phong material.

use std::path::PathBuf;

use anyhow::Result;

use phongmix::export::{BakeSize, Destination, ExportSummary};
use phongmix::fsio::shown;
use phongmix::mask::BlendLayers;

/// `export`'s arguments.
#[derive(clap::Args)]
pub struct ExportArgs {
    /// The scene: a .ron file or a built-in preset's name (default: the seed's tube).
    #[arg(long)]
    preset: Option<PathBuf>,
    /// A folder (the maps and material.json; made if missing) or a .glb file.
    #[arg(long)]
    out: PathBuf,
    /// The bake's size as WIDTHxHEIGHT (default: from the surface's texel density).
    #[arg(long, value_parser = crate::parse_size, conflicts_with = "texels_per_unit")]
    size: Option<(u32, u32)>,
    /// Texels per model unit along the surface.
    #[arg(long, value_parser = parse_density)]
    texels_per_unit: Option<f64>,
}

fn parse_density(text: &str) -> Result<f64, String> {
    let (lo, hi) = phongmix::mask::DENSITY_RANGE;
    match text.parse::<f64>() {
        Ok(v) if (lo..=hi).contains(&v) => Ok(v),
        _ => Err(format!("`{text}` is not a texel density from {lo} to {hi} texels per unit")),
    }
}

/// Runs `export`.
pub fn export(args: &ExportArgs) -> Result<()> {
    let (scene, mask, paint) = crate::cli_scene::load(args.preset.as_deref())?;
    let layers = BlendLayers { pattern: &mask, paint: paint.as_ref() };
    let size = match (args.size, args.texels_per_unit) {
        (Some((w, h)), _) => BakeSize::Texels(w, h),
        (None, Some(density)) => BakeSize::TexelsPerUnit(density),
        (None, None) => BakeSize::Auto,
    };
    let destination = Destination::of(&args.out)?;
    let summary = phongmix::export::export(&scene, layers, size, &destination)?;
    print!("{}", summary_text(&summary));
    Ok(())
}

fn summary_text(summary: &ExportSummary) -> String {
    let (w, h) = summary.size;
    let mut text = format!("baked {w}×{h} texels\n");
    for file in &summary.files {
        text.push_str(&format!("wrote {}\n", shown(file)));
    }
    if let Some(fit) = &summary.fit {
        let c = &fit.conversion;
        text.push_str(&format!(
            "glTF conversion fitted over {} views ({} tries): ior {:.3}, roughness = {:.3}·(2/(4n+2))^({:.3}/4)\n\
             FLIP against the Phong render: {:.4} mean ({:.4} before the fit; {:.4} in the preset's own view)\n",
            fit.per_view.len(),
            fit.evaluations,
            c.ior(),
            c.roughness_scale,
            c.roughness_power,
            fit.fitted_flip,
            fit.initial_flip,
            fit.per_view.first().copied().unwrap_or(f32::NAN),
        ));
    }
    text
}
