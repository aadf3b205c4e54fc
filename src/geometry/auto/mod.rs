//! The view decides the quality: the Auto tessellation (the coarsest grid
//! whose geometric error on screen stays under a target) and the Auto mask
//! filter (from the texels per pixel on screen), planned per view with
//! hysteresis, so an orbit does not rebuild the mesh every frame.
//!
//! A [`ViewPlanner`] keeps the surface's [`ViewSample`]s (camera
//! independent) and the last plan; [`resolve`] turns a scene with Auto
//! settings into the scene that is drawn (fixed resolution, fixed filter).
//! The editor plans with hysteresis; the renderer resolves any Auto setting
//! that reaches it with a one-off plan, so every path draws the same.

mod filter;
pub mod samples;
mod tessellation;
mod visibility;

use std::sync::Arc;

use glam::{DMat2, DMat4, DVec3, DVec4};

pub use filter::FilterPlan;
use filter::texel_map;
pub use samples::ViewSample;
pub use tessellation::{ErrorField, GridLimits, MAX_AUTO_CELLS, TessellationPlan};

use crate::mask::BlendLayers;
use crate::scene::{Camera, MaskFilter, Quality, Scene, SceneMatrices, Shape, Tessellation, TextureTransform};

/// How far outside the view (in NDC) a sample still counts for the
/// tessellation: cells straddling the edge are seen in part.
const VIEW_MARGIN: f64 = 1.25;
/// A replanned grid aims this far under the target, so a small zoom does
/// not cross it again at once.
pub const HEADROOM: f64 = 0.8;
/// A grid whose error falls under this share of the target is replanned
/// (the view moved away: the mesh is finer than it needs).
pub const SLACK: f64 = 0.4;

/// The camera and viewport a plan projects through, in model space.
#[derive(Clone, Debug)]
pub struct ScreenView {
    mvp: DMat4,
    model_view: DMat4,
    eye: DVec3,
    size: (f64, f64),
    focal_px: f64,
    model_scale: f64,
}

impl ScreenView {
    /// The view of `scene`'s camera in a `viewport` of pixels.
    pub fn new(scene: &Scene, viewport: (u32, u32)) -> Self {
        let size = (f64::from(viewport.0.max(1)), f64::from(viewport.1.max(1)));
        let matrices = SceneMatrices::new(scene, size.0 / size.1);
        let half_fov = (f64::from(scene.camera.fov_y_deg).to_radians() / 2.0).max(1e-6);
        Self {
            mvp: matrices.model_view_projection,
            model_view: matrices.model_view,
            eye: matrices.model_view.inverse().transform_point3(DVec3::ZERO),
            size,
            focal_px: size.1 / (2.0 * half_fov.tan()),
            model_scale: f64::from(scene.model_scale.abs().max_element()),
        }
    }

    fn clip(&self, p: DVec3) -> DVec4 {
        self.mvp * p.extend(1.0)
    }

    fn on_screen(clip: DVec4, margin: f64) -> bool {
        clip.w > 0.0 && clip.x.abs() <= margin * clip.w && clip.y.abs() <= margin * clip.w
    }

    /// The most pixels a displacement of one model unit at `p` moves on
    /// screen (the spectral norm of the projection's Jacobian there, times
    /// the largest model scale); None where `p` is behind the eye or off screen.
    pub fn pixels_per_unit(&self, p: DVec3) -> Option<f64> {
        if !Self::on_screen(self.clip(p), VIEW_MARGIN) {
            return None;
        }
        let v = self.model_view.transform_point3(p);
        let depth = -v.z;
        (depth > 0.0).then(|| {
            let off_axis = (v.x * v.x + v.y * v.y) / (depth * depth);
            self.focal_px / depth * (1.0 + off_axis).sqrt() * self.model_scale
        })
    }

    /// Pixels moved per unit of model-space displacement `d` at a point of clip position `clip`.
    fn pixel_derivative(&self, clip: DVec4, d: DVec3) -> glam::DVec2 {
        let dc = self.mvp * d.extend(0.0);
        let w = clip.w;
        let dx = (dc.x * w - clip.x * dc.w) / (w * w);
        let dy = (dc.y * w - clip.y * dc.w) / (w * w);
        glam::DVec2::new(dx * self.size.0 / 2.0, -dy * self.size.1 / 2.0)
    }

    /// ∂(pixel)/∂(s, t) at a sample on screen (facing the eye unless
    /// `two_sided`); None elsewhere.
    pub fn texture_jacobian(&self, s: &ViewSample, two_sided: bool) -> Option<DMat2> {
        let clip = self.clip(s.position);
        let facing = (self.eye - s.position).dot(s.normal);
        if !Self::on_screen(clip, 1.0) || !(two_sided || facing > 0.0) {
            return None;
        }
        Some(DMat2::from_cols(self.pixel_derivative(clip, s.d_ds), self.pixel_derivative(clip, s.d_dt)))
    }
}

/// The sizes of the textures a scene samples, in texels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Textures {
    /// The blend mask (tiled by the texture matrix).
    pub mask: (u32, u32),
    /// The paint layer, where anything is painted (sampled untiled).
    pub paint: Option<(u32, u32)>,
}

impl Textures {
    /// The textures of `layers`.
    pub fn of(layers: BlendLayers<'_>) -> Self {
        Self {
            mask: (layers.pattern.width(), layers.pattern.height()),
            paint: layers.painted().map(|p| (p.width(), p.height())),
        }
    }

    /// ∂(texel)/∂(s, t) of each texture under `transform`.
    fn maps(&self, transform: &TextureTransform) -> Vec<DMat2> {
        let m = crate::scene::texture_matrix(transform);
        let linear = DMat2::from_cols(m.x_axis.truncate(), m.y_axis.truncate());
        std::iter::once(texel_map(self.mask, linear))
            .chain(self.paint.map(|size| texel_map(size, DMat2::IDENTITY)))
            .collect()
    }
}

/// What Auto chose for one view.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ViewPlan {
    /// The grid, where the tessellation is Auto and the shape has a grid.
    pub tessellation: Option<TessellationPlan>,
    /// The mask filter, where it is Auto.
    pub filter: Option<FilterPlan>,
}

impl std::fmt::Display for ViewPlan {
    /// E.g. `tessellation 371×30 (0.40 px, target 0.50 px); filter trilinear (3.2 texels/px)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut parts = Vec::new();
        if let Some(t) = self.tessellation {
            let missed = if t.reachable { "" } else { ", not reachable" };
            parts.push(format!(
                "tessellation {}×{} ({:.2} px, target {:.2} px{missed})",
                t.resolution.0, t.resolution.1, t.predicted_px, t.target_px
            ));
        }
        if let Some(p) = self.filter {
            parts.push(format!(
                "filter {} ({:.2} texels/px, stretched {:.1}×)",
                p.filter.label(),
                p.texels_per_px,
                p.anisotropy
            ));
        }
        write!(f, "{}", if parts.is_empty() { "nothing auto".to_owned() } else { parts.join("; ") })
    }
}

/// The scene that is drawn: `scene` with its Auto settings replaced by `plan`'s choices.
pub fn resolve(scene: &Scene, plan: &ViewPlan) -> Scene {
    let mut s = scene.clone();
    if let Some(t) = plan.tessellation {
        s.shape = s.shape.with_resolution(t.resolution.0, t.resolution.1);
    }
    s.quality.tessellation = Tessellation::Fixed;
    if s.quality.mask_filter == MaskFilter::Auto {
        s.quality.mask_filter = plan.filter.map_or(MaskFilter::Trilinear, |f| f.filter);
    }
    s
}

/// True when `scene` has a setting Auto decides.
pub fn has_auto(scene: &Scene) -> bool {
    scene.quality.mask_filter == MaskFilter::Auto || scene.quality.tessellation != Tessellation::Fixed
}

/// One plan, without history (the CLI, tests, the renderer's guard).
pub fn plan_once(scene: &Scene, viewport: (u32, u32), textures: Textures) -> ViewPlan {
    ViewPlanner::default().plan(scene, viewport, textures)
}

/// What a plan depends on besides the view.
#[derive(Clone, Debug, PartialEq)]
struct PlanInputs {
    surface: Shape,
    model_scale: glam::Vec3,
    quality: Quality,
    texture_transform: TextureTransform,
    textures: Textures,
}

/// Plans per view, keeping the last plan while the view has not moved
/// enough to change it.
#[derive(Debug, Default)]
pub struct ViewPlanner {
    samples: Option<(Shape, Arc<Vec<ViewSample>>)>,
    last: Option<(PlanInputs, ViewKey, ViewPlan)>,
}

/// The camera and viewport size a plan was made for.
type ViewKey = (Camera, (u32, u32));

/// True when two grids differ by under a fifth in both counts.
fn close(a: (u32, u32), b: (u32, u32)) -> bool {
    let near = |x: u32, y: u32| f64::from(x.abs_diff(y)) < 0.2 * f64::from(x.max(y));
    near(a.0, b.0) && near(a.1, b.1)
}

/// The shape with its grid taken out: what the samples depend on.
fn surface_key(shape: &Shape) -> Shape {
    shape.clone().with_resolution(0, 0)
}

impl ViewPlanner {
    fn samples(&mut self, shape: &Shape) -> Arc<Vec<ViewSample>> {
        let key = surface_key(shape);
        match &self.samples {
            Some((k, samples)) if *k == key => Arc::clone(samples),
            _ => {
                let samples = Arc::new(super::surface_of(shape).view_samples());
                self.samples = Some((key, Arc::clone(&samples)));
                samples
            }
        }
    }

    /// The plan for `scene` in a `viewport` of pixels with `textures`.
    pub fn plan(&mut self, scene: &Scene, viewport: (u32, u32), textures: Textures) -> ViewPlan {
        if !has_auto(scene) {
            self.last = None;
            return ViewPlan::default();
        }
        let inputs = PlanInputs {
            surface: surface_key(&scene.shape),
            model_scale: scene.model_scale,
            quality: scene.quality,
            texture_transform: scene.texture_transform,
            textures,
        };
        let view_key = (scene.camera, viewport);
        let previous = match self.last.take() {
            Some((i, v, plan)) if i == inputs && v == view_key => {
                self.last = Some((i, v, plan));
                return plan;
            }
            Some((i, _, plan)) => Some((i == inputs, plan)),
            None => None,
        };
        let samples = self.samples(&scene.shape);
        let view = ScreenView::new(scene, viewport);
        let same_inputs = previous.is_some_and(|p| p.0);
        let last = previous.map(|p| p.1).unwrap_or_default();
        let plan = ViewPlan {
            tessellation: self.tessellation(scene, &samples, &view, last.tessellation.filter(|_| same_inputs)),
            filter: (scene.quality.mask_filter == MaskFilter::Auto).then(|| {
                let two_sided = matches!(scene.shape, Shape::Plane(_));
                filter::plan(
                    &samples,
                    &view,
                    &textures.maps(&scene.texture_transform),
                    last.filter.map(|f| f.filter),
                    two_sided,
                )
            }),
        };
        self.last = Some((inputs, view_key, plan));
        plan
    }

    /// The grid for this view: the last one while its error stays between
    /// [`SLACK`] and 1 times the target, else a new plan [`HEADROOM`] under it.
    fn tessellation(
        &self,
        scene: &Scene,
        samples: &[ViewSample],
        view: &ScreenView,
        last: Option<TessellationPlan>,
    ) -> Option<TessellationPlan> {
        let target = f64::from(scene.quality.tessellation.target_px()?);
        if !scene.shape.is_parametric() {
            return None;
        }
        let field = ErrorField::new(samples, view);
        if let Some(mut kept) = last {
            let error = field.error_px(kept.resolution.0, kept.resolution.1);
            let fits =
                error <= target && (error >= SLACK * target || kept.resolution == GridLimits::of(&scene.shape).min);
            if fits && kept.target_px == target {
                kept.predicted_px = error;
                return Some(kept);
            }
        }
        let mut plan = tessellation::plan(&field, HEADROOM * target, GridLimits::of(&scene.shape));
        plan.target_px = target;
        plan.reachable = plan.predicted_px <= target;
        // Out of reach before and after: the finest grid moves a little
        // with the view; keep the one built rather than rebuild each frame.
        if let Some(mut kept) = last
            && !plan.reachable
            && !kept.reachable
            && close(kept.resolution, plan.resolution)
        {
            kept.predicted_px = field.error_px(kept.resolution.0, kept.resolution.1);
            return Some(kept);
        }
        Some(plan)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point's pixel position in `view`, from its clip coordinates.
    fn pixel(view: &ScreenView, p: DVec3) -> glam::DVec2 {
        let c = view.clip(p);
        glam::DVec2::new((c.x / c.w + 1.0) * view.size.0 / 2.0, (1.0 - c.y / c.w) * view.size.1 / 2.0)
    }

    /// Unit directions spread over the sphere (a Fibonacci lattice).
    fn directions(count: usize) -> Vec<DVec3> {
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..count)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
                let r = (1.0 - z * z).sqrt();
                DVec3::new(r * (golden * i as f64).cos(), r * (golden * i as f64).sin(), z)
            })
            .collect()
    }

    fn views() -> Vec<(ScreenView, Vec<DVec3>)> {
        let scaled = Scene { model_scale: glam::Vec3::new(1.5, 1.0, 0.5), ..Scene::default() };
        let points =
            vec![DVec3::ZERO, DVec3::new(0.8, 0.2, 0.1), DVec3::new(-0.5, 0.7, 0.3), DVec3::new(0.3, -0.8, -0.2)];
        vec![
            (ScreenView::new(&Scene::default(), (640, 480)), points.clone()),
            (ScreenView::new(&scaled, (500, 300)), points),
        ]
    }

    #[test]
    fn pixels_per_unit_is_the_largest_stretch_of_a_small_displacement() {
        let h = 1e-6;
        let mut checked = 0;
        for (view, points) in views() {
            for p in points {
                let Some(ppu) = view.pixels_per_unit(p) else { continue };
                checked += 1;
                let most = directions(4000)
                    .into_iter()
                    .map(|d| (pixel(&view, p + d * h) - pixel(&view, p)).length() / h)
                    .fold(0.0, f64::max);
                // The model scale is bounded by its largest axis: an upper bound, tight for a uniform scale.
                assert!(ppu >= most * 0.999, "{ppu} under the measured {most} at {p}");
                let tight = if view.model_scale == 1.0 { 1.01 } else { 3.01 };
                assert!(ppu <= most * tight, "{ppu} far over the measured {most} at {p}");
            }
        }
        assert_eq!(checked, 8, "every point is on screen");
    }

    #[test]
    fn the_texture_jacobian_is_the_pixel_motion_per_texture_coordinate() {
        let h = 1e-6;
        for (view, points) in views() {
            for p in points {
                let sample = ViewSample {
                    position: p,
                    normal: (view.eye - p).normalize(),
                    d_ds: DVec3::new(0.7, -0.2, 0.4),
                    d_dt: DVec3::new(-0.1, 0.5, 0.9),
                    area: 1.0,
                    curvature: None,
                };
                let j = view.texture_jacobian(&sample, false).expect("on screen, facing the eye");
                let ds = (pixel(&view, p + sample.d_ds * h) - pixel(&view, p)) / h;
                let dt = (pixel(&view, p + sample.d_dt * h) - pixel(&view, p)) / h;
                assert!((j.x_axis - ds).length() < 1e-3 * ds.length().max(1.0), "{:?} vs {ds:?}", j.x_axis);
                assert!((j.y_axis - dt).length() < 1e-3 * dt.length().max(1.0), "{:?} vs {dt:?}", j.y_axis);
                let away = ViewSample { normal: -sample.normal, ..sample };
                assert_eq!(view.texture_jacobian(&away, false), None, "a back face does not count");
                assert!(view.texture_jacobian(&away, true).is_some(), "unless the surface is open");
            }
        }
    }
}
