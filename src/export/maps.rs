//! The baked maps as files: PNG 8-bit sRGB for the colours, 16-bit linear
//! for the scalars and the normal, each with its meaning in its own tEXt
//! chunks, and `material.json` naming every map, its space and units.

use glam::DVec3;
use serde::Serialize;

use super::ExportError;
use super::bake::BakedMaterial;

/// The sidecar's file name.
pub const SIDECAR: &str = "material.json";

/// How a map's texels encode its quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Encoding {
    /// 8-bit RGB, the colour's value as phongmix shows it (its display
    /// value, which a glTF renderer reads as sRGB).
    Srgb8,
    /// 16-bit grey, `value = low + texel · (high − low)`, texel in [0, 1].
    Linear16,
    /// 16-bit RGB, `n = 2 · texel − 1`.
    NormalLinear16,
}

/// One map in the sidecar.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MapEntry {
    /// The quantity (`diffuse`, `shininess`, …).
    pub quantity: &'static str,
    /// The PNG's file name beside the sidecar.
    pub file: String,
    /// How texels encode the quantity.
    pub encoding: Encoding,
    /// What the values mean, in words.
    pub units: &'static str,
    /// The range a 16-bit scalar's [0, 1] spans (colours and normals: none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<[f32; 2]>,
}

/// `material.json`: the bake's size, its space and its maps.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sidecar {
    /// Always "phongmix material bake".
    pub kind: &'static str,
    /// The sidecar's version.
    pub version: u32,
    /// Texels per row and rows.
    pub size: [u32; 2],
    /// The texture space the texels cover, in words.
    pub space: &'static str,
    /// The maps.
    pub maps: Vec<MapEntry>,
}

/// Words for the bake's texture space.
pub const SPACE: &str = "the surface's own texture coordinates (s, t) in [0, 1]², untiled: the paint layer's space; \
texel (x, y) covers s in [x, x+1)/width, t in [y, y+1)/height, row 0 at t = 0 (glTF's TEXCOORD_0 convention)";

/// Every map of `bake` and the sidecar, as (file name, bytes).
pub fn map_files(bake: &BakedMaterial) -> Result<Vec<(String, Vec<u8>)>, ExportError> {
    let (w, h) = (bake.width, bake.height);
    let texels = bake.beta.len();
    let colour = |pick: fn(&crate::shading::BlendedMaterial) -> DVec3| {
        (0..texels).flat_map(|i| pick(&bake.material_at(i)).to_array()).map(|v| v as f32).collect::<Vec<_>>()
    };
    let (low, high) = bake.shininess_range();
    let shininess: Vec<f32> = (0..texels)
        .map(|i| {
            if high > low { ((bake.material_at(i).shininess as f32 - low) / (high - low)).clamp(0.0, 1.0) } else { 0.0 }
        })
        .collect();
    let mut maps = vec![
        (
            entry(
                "ambient",
                Encoding::Srgb8,
                "ambient reflectance (the seed's `ambient`; shading multiplies it by ambientLight)",
                None,
            ),
            colour(|m| m.ambient),
        ),
        (entry("diffuse", Encoding::Srgb8, "diffuse reflectance (`diffuse`)", None), colour(|m| m.diffuse)),
        (entry("specular", Encoding::Srgb8, "specular reflectance (`specular`)", None), colour(|m| m.specular)),
        (
            entry("shininess", Encoding::Linear16, "Phong exponent n of pow(max(R·V, 0), n)", Some([low, high])),
            shininess,
        ),
        (
            entry("beta", Encoding::Linear16, "β, the blend weight of material 1 (0: material 0)", Some([0.0, 1.0])),
            bake.beta.clone(),
        ),
    ];
    if let Some(normals) = &bake.normal {
        let texels = normals.iter().flat_map(|n| n.map(|c| c * 0.5 + 0.5)).collect();
        let units = "tangent-space normal, +X along the tangent, +Y along normal × tangent · w (OpenGL), +Z out";
        maps.push((entry("normal", Encoding::NormalLinear16, units, None), texels));
    }
    let mut files = Vec::with_capacity(maps.len() + 1);
    for (map, values) in &maps {
        files.push((map.file.clone(), encode(map, w, h, values)?));
    }
    let sidecar = Sidecar {
        kind: "phongmix material bake",
        version: 1,
        size: [w, h],
        space: SPACE,
        maps: maps.into_iter().map(|(m, _)| m).collect(),
    };
    let json = serde_json::to_vec_pretty(&sidecar).map_err(|e| ExportError::Encode(e.to_string()))?;
    files.push((SIDECAR.to_owned(), json));
    Ok(files)
}

fn entry(quantity: &'static str, encoding: Encoding, units: &'static str, range: Option<[f32; 2]>) -> MapEntry {
    MapEntry { quantity, file: format!("{quantity}.png"), encoding, units, range }
}

/// One map's PNG, its quantity, units, encoding and range in iTXt chunks.
fn encode(map: &MapEntry, width: u32, height: u32, values: &[f32]) -> Result<Vec<u8>, ExportError> {
    let mut text = vec![("Title", map.quantity.to_owned()), ("Description", map.units.to_owned())];
    text.push(("Software", "phongmix".to_owned()));
    if let Some([low, high]) = map.range {
        text.push(("Range", format!("{low} {high} (value = low + texel · (high − low))")));
    }
    png_bytes(&map.file, (width, height), map.encoding, &text, values)
}

/// A PNG of `values` (3 per texel, or 1 for [`Encoding::Linear16`]) in
/// [0, 1], encoded as `encoding` says, with `text` as iTXt (UTF-8) chunks; `name`
/// names it in an error.
pub(super) fn png_bytes(
    name: &str,
    (width, height): (u32, u32),
    encoding: Encoding,
    text: &[(&str, String)],
    values: &[f32],
) -> Result<Vec<u8>, ExportError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    let fail = |e: png::EncodingError| ExportError::Encode(format!("{name}: {e}"));
    let data: Vec<u8> = match encoding {
        Encoding::Srgb8 => {
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
            values.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect()
        }
        Encoding::Linear16 | Encoding::NormalLinear16 => {
            let rgb = encoding == Encoding::NormalLinear16;
            encoder.set_color(if rgb { png::ColorType::Rgb } else { png::ColorType::Grayscale });
            encoder.set_depth(png::BitDepth::Sixteen);
            encoder.set_source_gamma(png::ScaledFloat::new(1.0));
            values.iter().flat_map(|v| ((v.clamp(0.0, 1.0) * 65535.0).round() as u16).to_be_bytes()).collect()
        }
    };
    for (key, value) in text {
        encoder.add_itxt_chunk((*key).to_owned(), value.clone()).map_err(fail)?;
    }
    let mut writer = encoder.write_header().map_err(fail)?;
    writer.write_image_data(&data).map_err(fail)?;
    writer.finish().map_err(fail)?;
    Ok(out)
}
