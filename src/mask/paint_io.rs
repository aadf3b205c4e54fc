//! The paint layer as a file: a 16-bit grey + alpha PNG, grey = the value
//! painted (straight, not premultiplied, as PNG defines alpha), alpha = its
//! coverage — exactly the layer's two planes, read through
//! the same guarded path and limits as masks.

use std::path::Path;

use image::{DynamicImage, ImageBuffer};

use super::decode::{ChannelRead, plane};
use super::io::{ImageRole, decode_image, png_bytes, read_image};
use super::{MaskError, PaintLayer};
use crate::budget::BudgetError;
use crate::fsio;

/// A refused plane, as the paint layer file's error.
fn budget_error(path: &Path, error: BudgetError) -> MaskError {
    MaskError::Budget { what: "paint layer", path: path.to_owned(), error }
}

impl PaintLayer {
    /// The layer as a 16-bit grey + alpha PNG.
    pub fn to_png(&self) -> Vec<u8> {
        let quantize = |v: &f32| (v.clamp(0.0, 1.0) * 65535.0).round() as u16;
        let planes = self.values().values().iter().zip(self.coverage().values());
        let data = planes.flat_map(|(v, c)| [quantize(v), quantize(c)]).collect();
        match ImageBuffer::from_raw(self.width(), self.height(), data) {
            Some(buffer) => png_bytes(&DynamicImage::ImageLumaA16(buffer)),
            None => Vec::new(),
        }
    }

    /// A layer from a decoded image: the value from its grey (or red)
    /// channel, coverage from its alpha; an image without alpha covers
    /// everywhere (importing a grey picture paints it over the whole
    /// surface). Both planes are read straight from the decoded buffer
    /// into arrays reserved fallibly.
    pub fn from_image(image: &DynamicImage) -> Result<Self, BudgetError> {
        let values = plane(image, ChannelRead::First)?;
        let coverages = plane(image, ChannelRead::Alpha)?;
        Ok(Self::from_straight_planes(image.width(), image.height(), values, coverages))
    }

    /// Reads a paint layer PNG through the guarded path (see `BlendMask::load`).
    pub fn load(path: &Path) -> Result<Self, MaskError> {
        Self::from_image(&read_image(path, ImageRole::PaintLayer)?).map_err(|error| budget_error(path, error))
    }

    /// Decodes a paint layer from PNG bytes in memory; `label` names it in messages.
    pub fn decode_png(label: &Path, bytes: &[u8]) -> Result<Self, MaskError> {
        Self::from_image(&decode_image(label, bytes, ImageRole::PaintLayer)?)
            .map_err(|error| budget_error(label, error))
    }

    /// Saves the layer as PNG, atomically.
    pub fn save(&self, path: &Path) -> Result<(), MaskError> {
        fsio::Writer::default().write(path, &self.to_png()).map(drop).map_err(MaskError::File)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_layer_survives_its_png_bit_for_bit() {
        let values: Vec<f32> = (0..12).map(|k| k as f32 / 11.0).collect();
        let coverages: Vec<f32> = (0..12).map(|k| ((k * 5) % 12) as f32 / 11.0).collect();
        let layer = PaintLayer::from_straight(4, 3, &values, &coverages);
        let back = PaintLayer::decode_png(Path::new("test"), &layer.to_png()).unwrap();
        assert_eq!((back.width(), back.height()), (4, 3));
        assert_eq!(back, layer, "value and coverage exactly");
        let grey = DynamicImage::ImageLuma8(image::GrayImage::from_pixel(2, 2, image::Luma([128])));
        let imported = PaintLayer::from_image(&grey).unwrap();
        assert_eq!(imported.coverage().uniform_value(), Some(1.0), "no alpha: covers everywhere");
        assert!(PaintLayer::decode_png(Path::new("x.png"), b"not a png").is_err());
    }

    #[test]
    fn save_writes_a_file_that_loads_back() {
        let dir = std::env::temp_dir().join(format!("phongmix-paint-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("layer.png");
        let layer = PaintLayer::from_straight(3, 1, &[0.2, 0.9, 0.0], &[1.0, 0.5, 0.0]);
        layer.save(&path).unwrap();
        assert_eq!(PaintLayer::load(&path).unwrap(), layer);
        assert!(PaintLayer::load(&dir.join("missing.png")).is_err());
        assert!(layer.save(&dir.join("no-such-folder/layer.png")).is_err(), "a failed write is reported");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
