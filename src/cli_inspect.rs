//! `phongmix inspect`: one pixel of a preset's view, term by term, in the
//! f64 reference and on the GPU.

use std::path::Path;

use anyhow::Result;

use phongmix::accuracy::inspect;
use phongmix::gpu::OffscreenRenderer;

/// Prints the inspection of `pixel` of the preset (default: the seed's tube) at `size`.
pub fn inspect(preset_path: Option<&Path>, size: (u32, u32), pixel: (u32, u32)) -> Result<()> {
    let (scene, mask, paint) = crate::cli_scene::load(preset_path)?;
    let layers = phongmix::mask::BlendLayers { pattern: &mask, paint: paint.as_ref() };
    let mut offscreen = OffscreenRenderer::new()?;
    let inspection = inspect::Inspector::default().inspect(&mut offscreen, &scene, layers, size, pixel)?;
    print!("{}", inspect::report(&inspection, &scene));
    Ok(())
}

/// A pixel as `X,Y`.
pub fn parse_pixel(text: &str) -> Result<(u32, u32), String> {
    let (x, y) = text.split_once(',').ok_or_else(|| format!("`{text}` is not X,Y (e.g. 240,180)"))?;
    let coordinate = |s: &str| s.trim().parse::<u32>().map_err(|_| format!("`{s}` in `{text}` is not a whole number"));
    Ok((coordinate(x)?, coordinate(y)?))
}
