//! The Mask tab's generators: β from noise, height, curvature or ambient
//! occlusion of the surface, through levels (black, white, threshold,
//! invert). Preview computes the raw field once; the levels then update
//! the preview live, in the section's thumbnail and in the 3D view (while
//! the section is open, until Apply, Discard or an edit of the layers);
//! Apply writes it to the paint layer (or, for noise, to the pattern, as
//! noise on a torus so the tile repeats seamlessly) as one undo step.

use eframe::egui;

use crate::mask::{BlendMask, Generator, Levels, PaintLayer, SceneTextures, SurfaceAtlas, TexturesRevision};
use crate::ui::painting::{PaintTarget, Painting};

/// The width of the generator section's sliders (points).
const GENERATOR_SLIDER: f32 = 140.0;

/// A raw field and what it was made for: the generator, the target layer and its size.
type RawField = (Generator, PaintTarget, (u32, u32), Vec<f32>);

/// The generator section's settings and its last raw field.
pub(in crate::ui) struct GeneratorState {
    generator: Generator,
    levels: Levels,
    /// The raw field, for the generator, target and layer size it was made for.
    raw: Option<RawField>,
    /// The thumbnail of the raw field through the levels it was made with.
    preview: Option<(Levels, egui::TextureHandle)>,
    /// Whether the 3D view shows the generated β (from Preview until Apply,
    /// Discard or an edit of the document's layers).
    showing: bool,
    /// Set each frame the section is drawn open: the view previews only then.
    on_screen: bool,
    /// The document's images with the target layer generated: the levels
    /// and the document's revision they were made from.
    live: Option<(Levels, TexturesRevision, SceneTextures)>,
}

/// What the generated β replaces: the pattern, or the paint layer.
enum Generated {
    Pattern(BlendMask),
    Paint(PaintLayer),
}

impl GeneratorState {
    /// The images the 3D view draws this frame: `document`'s, or while the
    /// generator previews (its section open), the bundle with the generated
    /// layer in place of the target.
    pub(in crate::ui) fn view_textures<'a>(&'a mut self, document: &'a SceneTextures) -> &'a SceneTextures {
        let open = std::mem::take(&mut self.on_screen);
        match &self.live {
            Some((_, base, textures)) if open && self.showing && *base == document.revision() => textures,
            _ => document,
        }
    }

    /// Whether the 3D view shows the generated β now.
    pub(in crate::ui) fn previewing(&self) -> bool {
        self.showing && self.live.is_some()
    }
}

impl Default for GeneratorState {
    fn default() -> Self {
        Self {
            generator: Generator::Noise { scale: 4.0, seed: 1 },
            levels: Levels::default(),
            raw: None,
            preview: None,
            showing: false,
            on_screen: false,
            live: None,
        }
    }
}

impl Painting<'_> {
    /// The Generate β section.
    pub(in crate::ui) fn generator_section(&mut self, ui: &mut egui::Ui) {
        egui::CollapsingHeader::new("Generate β").id_salt("generate").show_unindented(ui, |ui| {
            // Fixed, narrow sliders: no row outgrows the panel's narrowest width,
            // and none follows the panel's width back (no layout feedback).
            ui.spacing_mut().slider_width = GENERATOR_SLIDER;
            let surface = self.tool.target == PaintTarget::Surface;
            let state = &mut self.tool.generator;
            let kinds = [
                Generator::Noise { scale: 4.0, seed: 1 },
                Generator::Height { axis: 2 },
                Generator::Curvature { range: 4.0 },
                Generator::Occlusion { reach: 1.0 },
            ];
            // Wrapped: a narrow panel takes them on two rows instead of growing.
            ui.horizontal_wrapped(|ui| {
                for kind in kinds {
                    let enabled = surface || matches!(kind, Generator::Noise { .. });
                    let current = std::mem::discriminant(&state.generator) == std::mem::discriminant(&kind);
                    let button = ui.add_enabled(enabled, egui::Button::selectable(current, kind.label()));
                    if button.on_disabled_hover_text("Needs a surface: on the paint layer").clicked() && !current {
                        state.generator = kind;
                    }
                }
            });
            generator_parameters(ui, &mut state.generator);
            levels_rows(ui, &mut state.levels);
            let size = self.target_size();
            ui.horizontal(|ui| {
                if ui.button("Preview").on_hover_text("Computes the field (occlusion takes a moment)").clicked() {
                    self.compute_field(size);
                }
                let ready =
                    self.tool.generator.raw.as_ref().is_some_and(|r| {
                        r.0 == self.tool.generator.generator && r.1 == self.tool.target && r.2 == size
                    });
                if ui
                    .add_enabled(ready, egui::Button::new("Apply"))
                    .on_hover_text("Writes it to the layer (one undo step)")
                    .clicked()
                {
                    self.apply_field();
                }
                let showing = self.tool.generator.showing;
                if ui
                    .add_enabled(showing, egui::Button::new("Discard"))
                    .on_hover_text("Ends the preview; the layer stays as it was")
                    .clicked()
                {
                    self.tool.generator.showing = false;
                }
            });
            self.show_preview(ui);
            self.refresh_live(size);
        });
    }

    /// Keeps the 3D view's preview bundle in step with the levels and the
    /// document; an edit of the document's layers ends the preview.
    fn refresh_live(&mut self, size: (u32, u32)) {
        let state = &mut self.tool.generator;
        state.on_screen = true;
        let document = self.work.document.textures().revision();
        let levels = state.levels;
        let current =
            state.raw.as_ref().is_some_and(|r| r.0 == state.generator && r.1 == self.tool.target && r.2 == size);
        match &state.live {
            _ if !state.showing || !current => state.live = None,
            Some((_, base, _)) if *base != document => state.showing = false,
            Some((made_with, ..)) if *made_with == levels => {}
            _ => {
                let Some(generated) = self.generated() else { return };
                let textures = self.work.document.textures();
                let textures = match generated {
                    Generated::Pattern(mask) => textures.with_pattern(mask),
                    Generated::Paint(paint) => textures.with_paint(paint),
                };
                self.tool.generator.live = Some((levels, document, textures));
            }
        }
    }

    fn compute_field(&mut self, size: (u32, u32)) {
        let generator = self.tool.generator.generator;
        let atlas = match self.tool.target {
            PaintTarget::Surface => match self.tool.atlas(&self.work.scene.shape, size) {
                Ok(atlas) => atlas,
                Err(e) => {
                    self.say.error(e);
                    return;
                }
            },
            PaintTarget::Pattern => std::sync::Arc::new(tile_torus(size)),
        };
        let field = crate::geometry::generator_field(&self.work.scene.shape, &atlas, &generator);
        let state = &mut self.tool.generator;
        state.raw = Some((generator, self.tool.target, size, field));
        (state.preview, state.live, state.showing) = (None, None, true);
    }

    /// The thumbnail, remade only when the field or the levels changed.
    fn show_preview(&mut self, ui: &mut egui::Ui) {
        let state = &mut self.tool.generator;
        let Some((_, _, (w, h), raw)) = &state.raw else { return };
        let levels = state.levels;
        if let Some((made_with, texture)) = &state.preview
            && *made_with == levels
        {
            let texture = texture.clone();
            return thumbnail(ui, &texture);
        }
        // Downsampled to at most 512 texels a side: the preview is a thumbnail.
        let step = ((*w).max(*h) as usize).div_ceil(512).max(1);
        let (pw, ph) = ((*w as usize).div_ceil(step), (*h as usize).div_ceil(step));
        let pixels: Vec<egui::Color32> = (0..pw * ph)
            .map(|k| {
                let (x, y) = ((k % pw) * step, (k / pw) * step);
                egui::Color32::from_gray((levels.apply(raw[y * *w as usize + x]) * 255.0) as u8)
            })
            .collect();
        let image = egui::ColorImage { size: [pw, ph], pixels, source_size: egui::vec2(pw as f32, ph as f32) };
        let texture = match state.preview.take() {
            Some((_, mut t)) => {
                t.set(image, egui::TextureOptions::LINEAR);
                t
            }
            None => ui.ctx().load_texture("generated β", image, egui::TextureOptions::LINEAR),
        };
        state.preview = Some((levels, texture.clone()));
        thumbnail(ui, &texture);
    }

    fn apply_field(&mut self) {
        self.tool.generator.showing = false;
        match self.generated() {
            Some(Generated::Pattern(mask)) => self.replace_mask(mask),
            Some(Generated::Paint(paint)) => self.replace_paint(paint),
            None => {}
        }
    }

    /// The target layer made from the raw field through the levels: the
    /// pattern, or a paint layer painted where the surface covers it.
    fn generated(&mut self) -> Option<Generated> {
        let (_, target, (w, h), raw) = self.tool.generator.raw.as_ref()?;
        let levels = self.tool.generator.levels;
        let beta: Vec<f32> = raw.iter().map(|v| levels.apply(*v)).collect();
        Some(match target {
            PaintTarget::Pattern => Generated::Pattern(BlendMask::from_values(*w, *h, beta)),
            PaintTarget::Surface => {
                let (w, h) = (*w, *h);
                let atlas = self.tool.atlas(&self.work.scene.shape, (w, h)).ok();
                let coverage: Vec<f32> =
                    (0..beta.len()).map(|k| f32::from(atlas.as_ref().is_none_or(|a| a.covers(k)))).collect();
                Generated::Paint(PaintLayer::from_straight(w, h, &beta, &coverage))
            }
        })
    }
}

/// The preview as wide as the panel, at its own aspect within limits.
fn thumbnail(ui: &mut egui::Ui, texture: &egui::TextureHandle) {
    let [pw, ph] = texture.size();
    let width = ui.available_width();
    let height = (width * ph as f32 / pw.max(1) as f32).clamp(24.0, 200.0);
    ui.add(egui::Image::new(texture).fit_to_exact_size(egui::vec2(width, height))).on_hover_text("The generated β");
}

/// The pattern's tile as a torus: noise on it repeats seamlessly in both directions.
fn tile_torus((w, h): (u32, u32)) -> SurfaceAtlas {
    use std::f64::consts::TAU;
    SurfaceAtlas::new(w, h, (true, true), |uv| {
        let (s, t) = (TAU * uv.x, TAU * uv.y);
        // The tile's height is the small circle (circumference 1); its width
        // the large one (circumference 1–3): noise scale is about features per tile.
        let (big, small) = (2.0 / TAU, 1.0 / TAU);
        let r = big + small * t.cos();
        glam::DVec3::new(r * s.cos(), r * s.sin(), small * t.sin())
    })
}

fn generator_parameters(ui: &mut egui::Ui, generator: &mut Generator) {
    match generator {
        Generator::Noise { scale, seed } => {
            ui.add(egui::Slider::new(scale, 0.1..=100.0).logarithmic(true).text("scale"))
                .on_hover_text("Features per model unit")
                .accessible_name("Noise scale");
            ui.add(egui::DragValue::new(seed).prefix("seed ")).accessible_name("Noise seed");
        }
        Generator::Height { axis } => {
            ui.horizontal(|ui| {
                for (k, name) in ["X", "Y", "Z"].iter().enumerate() {
                    ui.radio_value(axis, k as u8, *name);
                }
            });
        }
        Generator::Curvature { range } => {
            ui.add(egui::Slider::new(range, 0.01..=100.0).logarithmic(true).text("range"))
                .on_hover_text("Mean curvature ± this (1 / model units) maps to 0…1; flat is 0.5")
                .accessible_name("Curvature range");
        }
        Generator::Occlusion { reach } => {
            ui.add(egui::Slider::new(reach, 0.01..=10.0).logarithmic(true).text("reach"))
                .on_hover_text("How far (model units) a ray looks for the surface occluding it")
                .accessible_name("Occlusion reach");
        }
    }
}

fn levels_rows(ui: &mut egui::Ui, levels: &mut Levels) {
    ui.add(egui::Slider::new(&mut levels.black, 0.0..=1.0).text("black")).accessible_name("Levels black");
    ui.add(egui::Slider::new(&mut levels.white, 0.0..=1.0).text("white")).accessible_name("Levels white");
    ui.horizontal(|ui| {
        let mut hard = levels.threshold.is_some();
        ui.checkbox(&mut hard, "threshold");
        let mut t = levels.threshold.unwrap_or(0.5);
        ui.spacing_mut().slider_width = GENERATOR_SLIDER - 60.0;
        ui.add_enabled(hard, egui::Slider::new(&mut t, 0.0..=1.0)).accessible_name("Levels threshold");
        levels.threshold = hard.then_some(t);
    });
    ui.checkbox(&mut levels.invert, "invert");
}
