//! The mask and the paint layer as egui textures (for the canvas and the
//! thumbnail), updated only where they changed.

use eframe::egui;

use crate::mask::{BlendMask, PaintLayer, TexelRect};

/// Nearest when zoomed in (texels stay sharp), linear when zoomed out.
const OPTIONS: egui::TextureOptions = egui::TextureOptions {
    magnification: egui::TextureFilter::Nearest,
    minification: egui::TextureFilter::Linear,
    wrap_mode: egui::TextureWrapMode::Repeat,
    mipmap_mode: None,
};

/// The egui texture of the mask and which revision it shows.
#[derive(Default)]
pub struct MaskImage {
    handle: Option<egui::TextureHandle>,
    revision: u64,
}

fn grey(mask: &BlendMask, rect: TexelRect) -> egui::ColorImage {
    let mut pixels = Vec::with_capacity(rect.area() as usize);
    for y in rect.y..rect.y + rect.height {
        let row = &mask.values()[(y * mask.width() + rect.x) as usize..][..rect.width as usize];
        pixels.extend(row.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8));
    }
    egui::ColorImage::from_gray([rect.width as usize, rect.height as usize], &pixels)
}

impl MaskImage {
    /// Brings the texture up to date with `mask` (only the changed rectangle) and returns it.
    pub fn sync(&mut self, ctx: &egui::Context, mask: &BlendMask) -> egui::TextureHandle {
        let same_size =
            self.handle.as_ref().is_some_and(|h| h.size() == [mask.width() as usize, mask.height() as usize]);
        let dirty = if same_size { mask.changed_since(self.revision) } else { None };
        let handle = match (self.handle.take(), dirty) {
            (Some(handle), Some(rect)) if rect.is_empty() => handle,
            (Some(mut handle), Some(rect)) => {
                handle.set_partial([rect.x as usize, rect.y as usize], grey(mask, rect), OPTIONS);
                handle
            }
            _ => ctx.load_texture("blend mask", grey(mask, TexelRect::full(mask.width(), mask.height())), OPTIONS),
        };
        self.revision = mask.revision();
        self.handle = Some(handle.clone());
        handle
    }
}

/// The paint layer as an egui texture: grey = the value, alpha = its coverage.
#[derive(Default)]
pub struct PaintImage {
    handle: Option<egui::TextureHandle>,
    revisions: (u64, u64),
}

fn grey_alpha(layer: &PaintLayer, rect: TexelRect) -> egui::ColorImage {
    let mut pixels = Vec::with_capacity(rect.area() as usize * 4);
    let byte = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    for y in rect.y..rect.y + rect.height {
        for x in rect.x..rect.x + rect.width {
            let (v, c) = (byte(layer.value_at(x, y)), byte(layer.coverage().texel(x, y)));
            pixels.extend([v, v, v, c]);
        }
    }
    egui::ColorImage::from_rgba_unmultiplied([rect.width as usize, rect.height as usize], &pixels)
}

impl PaintImage {
    /// Brings the texture up to date with `layer` (only the changed rectangle) and returns it.
    pub fn sync(&mut self, ctx: &egui::Context, layer: &PaintLayer) -> egui::TextureHandle {
        let size = [layer.width() as usize, layer.height() as usize];
        let same_size = self.handle.as_ref().is_some_and(|h| h.size() == size);
        let (values, coverage) = (layer.values(), layer.coverage());
        let dirty = match (values.changed_since(self.revisions.0), coverage.changed_since(self.revisions.1)) {
            (Some(a), Some(b)) if same_size => Some(a.union(b)),
            _ => None,
        };
        let handle = match (self.handle.take(), dirty) {
            (Some(handle), Some(rect)) if rect.is_empty() => handle,
            (Some(mut handle), Some(rect)) => {
                handle.set_partial([rect.x as usize, rect.y as usize], grey_alpha(layer, rect), OPTIONS);
                handle
            }
            _ => ctx.load_texture(
                "paint layer",
                grey_alpha(layer, TexelRect::full(layer.width(), layer.height())),
                OPTIONS,
            ),
        };
        self.revisions = (values.revision(), coverage.revision());
        self.handle = Some(handle.clone());
        handle
    }
}
