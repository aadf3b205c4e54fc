//! The mask as an egui texture (for the canvas and the thumbnail), updated
//! only where the mask changed.

use eframe::egui;

use crate::mask::{BlendMask, TexelRect};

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
