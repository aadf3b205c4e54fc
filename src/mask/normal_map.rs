//! A material's tangent-space normal map: the image's red, green and blue
//! channels as read (k / 255 or k / 65535), sampled in f64 as the GPU
//! samples them. What the channels mean — the decode to a vector, the green
//! convention, the strength and the blend by β — is `shading::normal_map`'s.

use std::hash::{DefaultHasher, Hash, Hasher};
use std::path::Path;

use glam::DVec3;
use image::DynamicImage;

use super::decode::{self, ChannelRead};
use super::io::{ImageRole, decode_image, read_image, unit_png};
use super::sample::{REPEAT, bilinear};
use super::{MaskError, next_revision};
use crate::budget::{self, BudgetError};
use crate::scene::MaskFilter;

/// A normal map's pixels, immutable once made (an edit is a new map).
#[derive(Clone, Debug)]
pub struct NormalMap {
    width: u32,
    height: u32,
    /// Red, green and blue planes, row-major, row 0 at texcoord v = 0.
    planes: [Vec<f32>; 3],
    /// A hash of the pixels: equal keys, equal maps (never 0).
    key: u64,
    /// Process-unique, for the GPU's upload cache.
    revision: u64,
    /// The file it was read from (no folder), for the panel.
    name: String,
}

impl PartialEq for NormalMap {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key
    }
}

/// A flat texel: the vector (0, 0, 1) as an image stores it.
pub const FLAT_TEXEL: [f32; 3] = [0.5, 0.5, 1.0];

impl NormalMap {
    /// A map of `width × height` texels from its three planes (each
    /// `width · height` long, channels in [0, 1]), named `name`.
    ///
    /// # Panics
    /// If a plane's length does not match or the size is 0 (a programming
    /// error: files go through [`NormalMap::load`]).
    pub fn from_planes(width: u32, height: u32, planes: [Vec<f32>; 3], name: &str) -> Self {
        let texels = width as usize * height as usize;
        assert!(texels > 0 && planes.iter().all(|p| p.len() == texels), "normal map size mismatch");
        let mut hasher = DefaultHasher::new();
        (width, height).hash(&mut hasher);
        for plane in &planes {
            plane.iter().for_each(|v| v.to_bits().hash(&mut hasher));
        }
        let key = hasher.finish().max(1);
        Self { width, height, planes, key, revision: next_revision(), name: name.to_owned() }
    }

    /// A map from a height field (`heights`, row-major, in texels of the
    /// map's own width): each texel's normal from central differences,
    /// repeating across the edges (a tileable field gives a seamless map),
    /// `depth` texels of height per unit. Used by generated maps and tests.
    pub fn from_heights(width: u32, height: u32, heights: &[f32], depth: f32, name: &str) -> Self {
        let (w, h) = (width as usize, height as usize);
        let at = |x: usize, y: usize| f64::from(heights[(y % h) * w + (x % w)]);
        let mut planes = [Vec::with_capacity(w * h), Vec::with_capacity(w * h), Vec::with_capacity(w * h)];
        for y in 0..h {
            for x in 0..w {
                let dx = (at(x + 1, y) - at(x + w - 1, y)) * 0.5 * f64::from(depth);
                // Rows grow down the image; +Y (green, OpenGL) points up it.
                let dy_up = (at(x, y + h - 1) - at(x, y + 1)) * 0.5 * f64::from(depth);
                let n = DVec3::new(-dx, -dy_up, 1.0).normalize();
                for (plane, c) in planes.iter_mut().zip([n.x, n.y, n.z]) {
                    plane.push((c * 0.5 + 0.5) as f32);
                }
            }
        }
        Self::from_planes(width, height, planes, name)
    }

    /// Reads a normal map through the masks' guarded path (regular file,
    /// declared size within limits, memory asked first); an image without
    /// colour channels is refused.
    pub fn load(path: &Path) -> Result<Self, MaskError> {
        let image = read_image(path, ImageRole::NormalMap)?;
        Self::from_image(&image, path)
    }

    /// Decodes a normal map from image bytes in memory; `label` names it.
    pub fn decode_png(label: &Path, bytes: &[u8]) -> Result<Self, MaskError> {
        let image = decode_image(label, bytes, ImageRole::NormalMap)?;
        Self::from_image(&image, label)
    }

    fn from_image(image: &DynamicImage, path: &Path) -> Result<Self, MaskError> {
        if !image.color().has_color() {
            return Err(MaskError::NotColour { what: "normal map", path: path.to_owned() });
        }
        let budget = |error: BudgetError| MaskError::Budget { what: "normal map", path: path.to_owned(), error };
        let plane = |k| decode::plane(image, ChannelRead::Nth(k)).map_err(budget);
        let planes = [plane(0)?, plane(1)?, plane(2)?];
        let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
        Ok(Self::from_planes(image.width(), image.height(), planes, &name))
    }

    /// Width in texels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The content hash (equal maps, equal keys; never 0).
    pub fn key(&self) -> u64 {
        self.key
    }

    /// Process-unique identity of these pixels (the GPU uploads once per revision).
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The file name it was read from.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The red, green and blue planes.
    pub fn planes(&self) -> &[Vec<f32>; 3] {
        &self.planes
    }

    /// The channels at tiled texcoord `uv` (repeating), filtered as the GPU
    /// filters the mask: nearest, or bilinear between texel centres (the
    /// mipmapped filters sample the bilinear reconstruction, as for β).
    pub fn sample(&self, uv: glam::DVec2, filter: MaskFilter) -> DVec3 {
        let nearest = filter == MaskFilter::Nearest;
        let channel = |k: usize| {
            let plane = &self.planes[k];
            let w = self.width as usize;
            bilinear((self.width, self.height), uv, nearest, REPEAT, |x, y| {
                f64::from(plane[y as usize * w + x as usize])
            })
        };
        DVec3::new(channel(0), channel(1), channel(2))
    }

    /// The map as an RGB PNG: 8-bit when every channel is a multiple of
    /// 1/255 (a map read from an 8-bit file), else 16-bit.
    pub fn to_png(&self) -> Vec<u8> {
        let texels = self.planes[0].len();
        let interleaved: Vec<f32> = (0..texels).flat_map(|i| self.planes.iter().map(move |p| p[i])).collect();
        unit_png(self.width, self.height, 3, &interleaved)
    }
}

/// Bytes a normal map of `width × height` holds on the CPU (three f32 planes).
pub fn normal_map_bytes(width: u32, height: u32) -> u64 {
    budget::product(&[u64::from(width), u64::from(height), 12])
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn a_flat_height_field_is_the_flat_texel_and_a_slope_leans_against_it() {
        let flat = NormalMap::from_heights(4, 4, &[0.25; 16], 1.0, "flat");
        assert_eq!(
            flat.sample(DVec2::new(0.3, 0.7), MaskFilter::Bilinear),
            DVec3::from_array(FLAT_TEXEL.map(f64::from))
        );
        // Height rising to the right (x) and down the image (rows): the
        // normal leans left (−x) and, as +Y is up the image, up (+y).
        let ramp: Vec<f32> = (0..16).map(|i| ((i % 4) + (i / 4)) as f32).collect();
        let lean =
            NormalMap::from_heights(4, 4, &ramp, 0.1, "ramp").sample(DVec2::new(0.375, 0.375), MaskFilter::Nearest);
        assert!(lean.x < 0.5 && lean.y > 0.5 && lean.z > 0.9, "{lean}");
    }

    #[test]
    fn png_round_trip_keeps_the_channels_and_the_key() {
        let heights: Vec<f32> = (0..64).map(|i| ((i * 7) % 11) as f32 / 11.0).collect();
        let map = NormalMap::from_heights(8, 8, &heights, 2.0, "bumps");
        let back = NormalMap::decode_png(Path::new("bumps.png"), &map.to_png()).expect("decodes");
        assert_eq!((back.width(), back.height()), (8, 8));
        for (a, b) in map.planes().iter().flatten().zip(back.planes().iter().flatten()) {
            assert!((a - b).abs() <= 0.5 / 65535.0 + 1e-7, "{a} {b}");
        }
        let again = NormalMap::decode_png(Path::new("again.png"), &back.to_png()).expect("decodes");
        assert_eq!(again.key(), back.key(), "a saved map reads back as the same content");
    }

    #[test]
    fn a_grey_image_is_refused_by_name() {
        let grey = super::super::io::png_bytes(&DynamicImage::ImageLuma8(image::GrayImage::new(2, 2)));
        let err = NormalMap::decode_png(Path::new("grey.png"), &grey).expect_err("grey is not a normal map");
        assert!(err.to_string().contains("normal map `grey.png`"), "{err}");
    }
}
