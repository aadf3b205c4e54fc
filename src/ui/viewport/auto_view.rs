//! The editor's Auto tessellation and filter: planned once per frame for
//! the viewport's full size (not the reduced size drawn while moving), with
//! the planner's hysteresis, before the mesh is requested.

use crate::geometry::auto::{self, Textures, ViewPlan, ViewPlanner};
use crate::mask::BlendLayers;
use crate::scene::Scene;

/// The planner, its last plan and the viewport size it plans for.
#[derive(Debug)]
pub struct AutoView {
    planner: ViewPlanner,
    /// What Auto chose for the frame being drawn.
    pub plan: ViewPlan,
    /// The viewport's size in pixels at full resolution (last frame's).
    pub viewport_px: (u32, u32),
}

impl Default for AutoView {
    fn default() -> Self {
        Self { planner: ViewPlanner::default(), plan: ViewPlan::default(), viewport_px: (960, 640) }
    }
}

impl AutoView {
    /// Plans `scene` for this frame and returns the scene to draw (the
    /// scene itself where nothing is Auto).
    pub fn drawn_scene(&mut self, scene: &Scene, layers: BlendLayers<'_>) -> Scene {
        self.plan = self.planner.plan(scene, self.viewport_px, Textures::of(layers));
        if auto::has_auto(scene) { auto::resolve(scene, &self.plan) } else { scene.clone() }
    }

    /// Remembers the viewport's size (points × pixels per point).
    pub fn set_viewport(&mut self, rect: eframe::egui::Rect, pixels_per_point: f32) {
        let px = |v: f32| (v * pixels_per_point).round().max(1.0) as u32;
        self.viewport_px = (px(rect.width()), px(rect.height()));
    }

    /// The status bar's note of the filter Auto chose, e.g. `filter: auto, trilinear`.
    pub fn filter_note(&self) -> Option<(String, String)> {
        let f = self.plan.filter?;
        let hover = format!(
            "Auto chose {}: {:.2} mask texels per pixel (99th percentile of the surface's screen area), \
             footprint stretched {:.1}×; minified over {:.0} % of it, stretched over {:.0} %",
            f.filter.label(),
            f.texels_per_px,
            f.anisotropy,
            100.0 * f.minified_share,
            100.0 * f.stretched_share
        );
        Some((format!("filter: auto, {}", f.filter.label()), hover))
    }
}
