//! The ladder's rungs: the named quality settings of a scene, one
//! dimension varied at a time, plus the combined best configuration.

use serde::{Deserialize, Serialize};

use super::ladder::REFERENCE_SUPERSAMPLE;
use crate::geometry;
use crate::scene::{Lighting, MaskFilter, Precision, Quality, Scene, ShadowFilter, Shadows, Shape};

/// Which quality dimension a level varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Dimension {
    /// Per-vertex or per-fragment lighting.
    Shading,
    /// Mesh resolution N × M.
    Tessellation,
    /// Mask filter.
    Filtering,
    /// Multisampling.
    Msaa,
    /// f32 or f16 fragment lighting.
    Precision,
    /// Shadow maps off, or their size and filter.
    Shadows,
    /// Shading samples per pixel: the frame drawn at k× the size each way
    /// and averaged down (every sample shaded, as the reference samples).
    Supersampling,
    /// Several settings at once (the quality search's configurations).
    Combined,
}

/// One rung: the scene's quality and (optionally) resolution to use.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Level {
    /// Name, e.g. `tessellation 600×32`.
    pub name: String,
    /// The dimension it varies from the base scene.
    pub dimension: Dimension,
    /// The quality setting.
    pub quality: Quality,
    /// Grid resolution `(N, M)`, None: the scene's own.
    pub resolution: Option<(u32, u32)>,
    /// Shading samples per pixel along each axis (1: one, the editor's frame).
    #[serde(default = "one_sample", skip_serializing_if = "is_one_sample")]
    pub supersample: u32,
}

fn one_sample() -> u32 {
    1
}

fn is_one_sample(k: &u32) -> bool {
    *k == 1
}

impl Level {
    /// A whole configuration (several settings at once), named by its settings.
    pub fn combined(quality: Quality, resolution: Option<(u32, u32)>) -> Self {
        let mut parts = vec![match quality.lighting {
            Lighting::PerFragment => "per fragment".to_owned(),
            Lighting::PerVertex => "per vertex".to_owned(),
            Lighting::PerFragmentFrame => "frame per fragment".to_owned(),
        }];
        if let Some((n, m)) = resolution {
            parts.push(format!("{n}×{m}"));
        }
        parts.push(quality.mask_filter.label().to_owned());
        parts.push(format!("MSAA {}×", quality.msaa));
        if quality.lighting.per_fragment() {
            parts.push(if quality.precision == Precision::F16 { "f16" } else { "f32" }.to_owned());
        }
        if quality.shadows != Shadows::default() {
            parts.push(shadows_label(quality.shadows));
        }
        Self { name: parts.join(" · "), dimension: Dimension::Combined, quality, resolution, supersample: 1 }
    }

    /// The most accurate configuration the GPU draws: every pixel shaded
    /// at [`REFERENCE_SUPERSAMPLE`]² samples (the reference's own), the
    /// finest mesh, the tangent frame per fragment, f32 lighting, the mask's bilinear reconstruction at
    /// each sample (what the reference samples), the largest PCF shadow map
    /// where shadows fall.
    pub fn best(scene: &Scene) -> Self {
        let shadows = *shadow_levels(scene).last().unwrap_or(&scene.quality.shadows);
        let quality = Quality {
            lighting: Lighting::PerFragmentFrame,
            mask_filter: MaskFilter::Bilinear,
            msaa: 1,
            precision: Precision::F32,
            shadows,
            ..scene.quality
        };
        let resolution = resolutions(&scene.shape).last().copied();
        let k = REFERENCE_SUPERSAMPLE;
        let name = format!("best: {k}×{k} samples · finest mesh · frame per fragment · f32");
        Self { name, dimension: Dimension::Combined, quality, resolution, supersample: k }
    }

    /// The size a frame of this level is drawn (and timed) at for an image of `size`.
    pub fn timed_size(&self, size: (u32, u32)) -> (u32, u32) {
        let k = self.supersample.max(1);
        (size.0 * k, size.1 * k)
    }

    /// Whether `other` draws the very same frames (the same scene quality,
    /// mesh and samples), whatever its name: measured once.
    pub fn draws_as(&self, other: &Level, scene: &Scene) -> bool {
        let a = self.apply(scene);
        let b = other.apply(scene);
        self.supersample == other.supersample && a.quality == b.quality && a.shape == b.shape
    }
}

impl Level {
    /// `scene` at this level.
    pub fn apply(&self, scene: &Scene) -> Scene {
        scene.with_quality(self.quality, self.resolution)
    }
}

/// A shadow setting's name: `shadows off`, `shadows 1024² PCF`.
pub fn shadows_label(shadows: Shadows) -> String {
    match shadows {
        Shadows::Off => "shadows off".to_owned(),
        Shadows::Map { resolution, filter } => {
            let filter = match filter {
                ShadowFilter::Bilinear => "bilinear",
                ShadowFilter::Pcf => "PCF",
            };
            format!("shadows {resolution}² {filter}")
        }
    }
}

/// The shadow settings the ladder and the search try for a scene that casts
/// shadows, cheapest first (only the scene's own where it casts none).
pub fn shadow_levels(scene: &Scene) -> Vec<Shadows> {
    let on = Scene { quality: Quality { shadows: Shadows::default(), ..scene.quality }, ..scene.clone() };
    if !crate::shading::shadows::casts_shadows(&on) {
        return vec![scene.quality.shadows];
    }
    let map = |resolution, filter| Shadows::Map { resolution, filter };
    vec![
        Shadows::Off,
        map(512, ShadowFilter::Bilinear),
        map(1024, ShadowFilter::Pcf),
        map(2048, ShadowFilter::Pcf),
        map(4096, ShadowFilter::Pcf),
    ]
}

/// Resolutions the tessellation rungs use for `shape`, coarse to fine
/// (none for an imported model: see `SurfaceKind::tessellation_levels`).
pub(super) fn resolutions(shape: &Shape) -> Vec<(u32, u32)> {
    geometry::surface_of(shape).tessellation_levels()
}

/// The ladder for `scene`: each level changes one dimension of the scene's
/// own quality. Returns the levels and the ones skipped, with the reason.
pub fn levels(scene: &Scene, supports_f16: bool) -> (Vec<Level>, Vec<String>) {
    let base = scene.quality;
    let level =
        |name: String, dimension, quality, resolution| Level { name, dimension, quality, resolution, supersample: 1 };
    let mut out = vec![
        level(
            "per-vertex lighting".into(),
            Dimension::Shading,
            Quality { lighting: Lighting::PerVertex, ..base },
            None,
        ),
        level(
            "per-fragment lighting".into(),
            Dimension::Shading,
            Quality { lighting: Lighting::PerFragment, ..base },
            None,
        ),
        level(
            "frame per fragment".into(),
            Dimension::Shading,
            Quality { lighting: Lighting::PerFragmentFrame, ..base },
            None,
        ),
    ];
    for (n, m) in resolutions(&scene.shape) {
        out.push(level(format!("tessellation {n}×{m}"), Dimension::Tessellation, base, Some((n, m))));
    }
    for filter in MaskFilter::ALL {
        let q = Quality { mask_filter: filter, ..base };
        out.push(level(format!("mask {}", filter.label()), Dimension::Filtering, q, None));
    }
    for msaa in [1, 4] {
        out.push(level(format!("MSAA {msaa}×"), Dimension::Msaa, Quality { msaa, ..base }, None));
    }
    let shadow_levels = shadow_levels(scene);
    if shadow_levels.len() > 1 {
        for shadows in shadow_levels {
            out.push(level(shadows_label(shadows), Dimension::Shadows, Quality { shadows, ..base }, None));
        }
    }
    for k in [2, 4] {
        let name = format!("supersample {k}×{k}");
        out.push(Level { supersample: k, ..level(name, Dimension::Supersampling, base, None) });
    }
    let mut skipped = Vec::new();
    if !scene.shape.is_parametric() {
        skipped.push(
            "tessellation: an imported model is drawn as its file gives it (no exact surface to tessellate)".to_owned(),
        );
    }
    let f32_level =
        level("f32 lighting".into(), Dimension::Precision, Quality { precision: Precision::F32, ..base }, None);
    if supports_f16 {
        out.push(f32_level);
        out.push(level(
            "f16 lighting".into(),
            Dimension::Precision,
            Quality { precision: Precision::F16, ..base },
            None,
        ));
    } else {
        skipped.push("f16 lighting: the adapter has no shader-f16".to_owned());
    }
    out.push(Level::best(scene));
    (out, skipped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ShapeKind;

    #[test]
    fn shadow_rungs_only_where_a_light_casts_a_shadow_that_can_fall() {
        let names = |scene: &Scene| -> Vec<String> {
            levels(scene, false).0.into_iter().filter(|l| l.dimension == Dimension::Shadows).map(|l| l.name).collect()
        };
        assert!(names(&Scene::default()).is_empty(), "the seed's light casts none");
        let mut tube = Scene::default();
        tube.lights[0].shadow = true;
        assert_eq!(
            names(&tube),
            ["shadows off", "shadows 512² bilinear", "shadows 1024² PCF", "shadows 2048² PCF", "shadows 4096² PCF"]
        );
        tube.quality.shadows = Shadows::Off;
        assert_eq!(names(&tube).len(), 5, "offered while the scene has them off");
        let mut sphere = Scene::with_shape(ShapeKind::Sphere);
        sphere.lights[0].shadow = true;
        assert!(names(&sphere).is_empty(), "a sphere casts none on itself");
    }
}
