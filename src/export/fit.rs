//! The Phong → glTF PBR conversion, fitted by measurement: the parameters
//! of [`Conversion`] are those that minimize the mean FLIP between the f64
//! Phong render of the scene and the f64 glTF-PBR render of its export
//! ([`super::pbr`]) over a set of views and light directions.
//!
//! **The mapping** per texel: base colour = the diffuse colour (read as
//! sRGB, which is how phongmix shows it), metallic 0, emissive = ambient ×
//! ambientLight (the only term Phong adds without a light), specular F0 =
//! `((ior − 1)/(ior + 1))²` × the specular colour (`KHR_materials_specular`'s
//! colour texture and `KHR_materials_ior`; the fit works on that F0, the
//! file holds its ior), and perceptual roughness
//! `r = clamp(a · (2/(4n + 2))^(b/4), 0.03, 1)`: Phong's `pow(R·V, n)` is
//! close to Blinn's `pow(N·H, 4n)`, whose Beckmann-equivalent α is
//! `√(2/(4n + 2))`, and `r = √α`. The fit chooses F0 (in [`F0_RANGE`]), `a` and `b`.
//!
//! **The measurement**: the scene's own camera and the camera turned 40°
//! to either side, each with the scene's lights and with each light
//! mirrored left–right (6 views at [`FIT_SIZE`]); a point light falls off
//! with distance as glTF says, its intensity set so that it matches Phong
//! at the camera's target ([`light_scale`]). An imported model is sampled
//! as its reference shades it (its triangles, attributes interpolated).

use glam::{DVec3, DVec4};
use image::{Rgba, RgbaImage};
use rayon::prelude::*;

use super::bake::BakedMaterial;
use super::pbr::{self, PbrMaterial};
use crate::budget::BudgetError;
use crate::mask::BlendLayers;
use crate::scene::{BACKGROUND, LightKind, Quality, Scene, SceneMatrices, ShadingMode};
use crate::shading::{BlendedMaterial, Lights, PixelSample, fragment_color, pixel_samples};

/// Width × height of each fit view.
pub const FIT_SIZE: (u32, u32) = (160, 120);
/// The smallest roughness exported (a mirror-smooth GGX lobe is a point).
pub const MIN_ROUGHNESS: f64 = 0.03;
/// The range of the dielectric's F0 (for a white specular colour) the fit
/// may choose: 0 (no specular) to 0.9, an index of refraction of about 38.
pub const F0_RANGE: (f64, f64) = (0.0, 0.9);
/// Nelder–Mead steps at most.
const MAX_STEPS: usize = 60;
/// The fit has converged once the simplex's best and worst points are
/// within this of each other (mean FLIP): the smallest difference the
/// export's report shows (four decimals). Logged on five shipped presets,
/// the steps after that moved the fitted FLIP by less than 1e-4 and were
/// a tenth to a half of the fit's tries.
const CONVERGED_FLIP: f64 = 1e-4;

/// The fitted parameters of the Phong → PBR mapping (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conversion {
    /// F0 of a white specular colour, `((ior − 1)/(ior + 1))²`; the file
    /// stores it as `KHR_materials_ior`'s index ([`Conversion::ior`]).
    pub f0: f64,
    /// `a`, the roughness scale.
    pub roughness_scale: f64,
    /// `b`, the roughness exponent.
    pub roughness_power: f64,
}

impl Conversion {
    /// The unfitted mapping: glTF's default ior and the Blinn–Beckmann equivalence.
    pub const INITIAL: Self = Self { f0: 0.04, roughness_scale: 1.0, roughness_power: 1.0 };

    /// The index of refraction whose F0 is `f0`.
    pub fn ior(&self) -> f64 {
        let root = self.f0.clamp(F0_RANGE.0, F0_RANGE.1).sqrt();
        (1.0 + root) / (1.0 - root)
    }

    /// The perceptual roughness for Phong exponent `shininess`.
    pub fn roughness(&self, shininess: f64) -> f64 {
        let alpha2 = 2.0 / (4.0 * shininess.max(0.0) + 2.0);
        let r = self.roughness_scale * alpha2.powf(self.roughness_power / 4.0);
        if r.is_finite() { r.clamp(MIN_ROUGHNESS, 1.0) } else { 1.0 }
    }

    /// The PBR material of a blended Phong material, in linear light
    /// ([`LinearMaterial::of`]).
    pub fn material_of(&self, m: &LinearMaterial) -> PbrMaterial {
        PbrMaterial {
            base_color: m.base_color,
            roughness: self.roughness(m.shininess),
            f0: (m.specular * pbr::ior_f0(self.ior())).min(DVec3::ONE),
            emissive: m.emissive,
        }
    }

    /// Within the ranges the file and its readers accept.
    fn clamped(self) -> Self {
        Self {
            f0: self.f0.clamp(F0_RANGE.0, F0_RANGE.1),
            roughness_scale: self.roughness_scale.clamp(0.1, 4.0),
            roughness_power: self.roughness_power.clamp(0.2, 3.0),
        }
    }

    fn to_array(self) -> [f64; 3] {
        [self.f0, self.roughness_scale, self.roughness_power]
    }

    fn from_array([f0, roughness_scale, roughness_power]: [f64; 3]) -> Self {
        Self { f0, roughness_scale, roughness_power }.clamped()
    }
}

/// The part of a blended Phong material's PBR conversion that no fitted
/// parameter changes (its colours decoded to linear light): worked out
/// once per sample, not once per conversion the fit tries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearMaterial {
    /// The diffuse colour, linear: the base colour.
    pub base_color: DVec3,
    /// The specular colour, linear (× the conversion's F0).
    pub specular: DVec3,
    /// Ambient × ambient light, linear: the emissive colour.
    pub emissive: DVec3,
    /// The Phong exponent (the conversion's roughness comes from it).
    pub shininess: f64,
}

impl LinearMaterial {
    /// `m` under `ambient_light`, decoded.
    pub fn of(m: &BlendedMaterial, ambient_light: DVec3) -> Self {
        Self {
            base_color: pbr::decode(m.diffuse),
            specular: pbr::decode(m.specular),
            emissive: pbr::decode(m.ambient * ambient_light),
            shininess: m.shininess,
        }
    }
}

/// What the fit found.
#[derive(Clone, Debug, PartialEq)]
pub struct FitReport {
    /// The fitted conversion.
    pub conversion: Conversion,
    /// Mean FLIP over the views with [`Conversion::INITIAL`].
    pub initial_flip: f32,
    /// Mean FLIP over the views with the fitted conversion.
    pub fitted_flip: f32,
    /// FLIP per view with the fitted conversion (view 0: the scene's own camera and lights).
    pub per_view: Vec<f32>,
    /// Conversions measured.
    pub evaluations: usize,
}

/// How much a glTF light must carry so that it matches a Phong light of
/// radiance `c`: Phong adds `d · c · N·L`, glTF `c_lin/π · E · N·L`, so `E =
/// π · decode(c)`; a point light's `E` falls off as 1/d², so its intensity
/// is that times the squared distance `reference_distance` (from the light
/// to the camera's target).
pub fn light_scale(kind: LightKind, reference_distance: f64) -> f64 {
    match kind {
        LightKind::Directional => std::f64::consts::PI,
        LightKind::Point => std::f64::consts::PI * reference_distance.max(1e-6).powi(2),
    }
}

/// One fit view: its samples, the Phong image and each light's glTF illuminance.
struct View {
    size: (u32, u32),
    samples: Vec<Option<PixelSample>>,
    phong: RgbaImage,
    model_view: glam::DMat4,
    lights: Vec<ViewLight>,
    ambient_light: DVec3,
}

/// One shining light of a view as glTF sees it.
struct ViewLight {
    /// View-space position (w = 1) or direction toward the light (w = 0).
    at: DVec4,
    /// `E` at the reference distance (linear RGB).
    illuminance: DVec3,
    /// The reference distance (point lights).
    reference: f64,
}

/// Fits the conversion for `scene`'s material, baked in `baked`.
pub fn fit(scene: &Scene, layers: BlendLayers<'_>, baked: &BakedMaterial) -> Result<FitReport, BudgetError> {
    let views = fit_views(scene, layers)?;
    let points: Vec<Vec<Option<FitPoint>>> = views.iter().map(|v| fit_points(v, baked)).collect();
    // The views are compared side by side (FLIP runs on one core per image).
    let score = |c: Conversion| -> (f32, Vec<f32>) {
        let per_view: Vec<f32> = views
            .par_iter()
            .zip(&points)
            .map(|(v, p)| crate::compare::image_error(&v.phong, &pbr_image(v, p, &c)).flip_mean)
            .collect();
        (per_view.iter().sum::<f32>() / per_view.len().max(1) as f32, per_view)
    };
    let (initial_flip, _) = score(Conversion::INITIAL);
    let (best, evaluations) =
        nelder_mead(|p| f64::from(score(Conversion::from_array(p)).0), Conversion::INITIAL.to_array());
    let conversion = Conversion::from_array(best);
    let (fitted_flip, per_view) = score(conversion);
    Ok(FitReport { conversion, initial_flip, fitted_flip, per_view, evaluations: evaluations + 2 })
}

/// The Phong render and the glTF-PBR render of `scene`'s own view (view 0
/// of the fit) with `conversion`, at `size`: what the fit compares, and
/// what an independent glTF renderer of the export should show.
pub fn own_view_images(
    scene: &Scene,
    layers: BlendLayers<'_>,
    baked: &BakedMaterial,
    conversion: &Conversion,
    size: (u32, u32),
) -> Result<(RgbaImage, RgbaImage), BudgetError> {
    let view = view(&fit_scene(scene), layers, size)?;
    let pbr = pbr_image(&view, &fit_points(&view, baked), conversion);
    Ok((view.phong, pbr))
}

/// The scene the fit samples: two-material Phong per fragment at default quality.
fn fit_scene(scene: &Scene) -> Scene {
    let mut fitted = scene.clone();
    fitted.shading = ShadingMode::TwoMaterialPhong;
    fitted.quality = Quality::default();
    fitted
}

/// The six views of the module docs.
fn fit_views(scene: &Scene, layers: BlendLayers<'_>) -> Result<Vec<View>, BudgetError> {
    let base = fit_scene(scene);
    let mut views = Vec::new();
    for yaw in [0.0, 40.0, -40.0] {
        for mirrored in [false, true] {
            let mut s = base.clone();
            s.camera.yaw_deg += yaw;
            if mirrored {
                s.lights.iter_mut().for_each(|l| l.position.x = -l.position.x);
            }
            views.push(view(&s, layers, FIT_SIZE)?);
        }
    }
    Ok(views)
}

fn view(scene: &Scene, layers: BlendLayers<'_>, size: (u32, u32)) -> Result<View, BudgetError> {
    let samples = pixel_samples(scene, layers, size)?;
    let lights = Lights::of(scene);
    let colours: Vec<DVec3> = samples
        .par_iter()
        .map(|s| s.map_or(BACKGROUND.as_dvec3(), |s| fragment_color(scene, &lights, &s.dirs, s.beta)))
        .collect();
    let matrices = SceneMatrices::new(scene, f64::from(size.0) / f64::from(size.1));
    let target = matrices.model_view.transform_point3(scene.camera.target.as_dvec3());
    let view_lights = crate::scene::shining(&scene.lights)
        .zip(matrices.lights())
        .map(|(light, at)| {
            let reference = if at.w > 0.0 { at.truncate().distance(target) } else { 1.0 };
            let illuminance = pbr::decode(light.radiance().as_dvec3()) * std::f64::consts::PI;
            ViewLight { at: *at, illuminance, reference }
        })
        .collect();
    Ok(View {
        size,
        samples,
        phong: to_image(&colours, size),
        model_view: matrices.model_view,
        lights: view_lights,
        ambient_light: scene.ambient_light.as_dvec3(),
    })
}

/// What one sample of a view shows of the bake, whatever the conversion:
/// its material in linear light, its normal (T, N × T, N) and its
/// view-space position.
struct FitPoint {
    material: LinearMaterial,
    normal: DVec3,
    position: DVec3,
}

/// Each sample's [`FitPoint`] (None: the background).
fn fit_points(view: &View, baked: &BakedMaterial) -> Vec<Option<FitPoint>> {
    view.samples
        .par_iter()
        .map(|s| {
            let s = s.as_ref()?;
            // The bake's normal is in the glTF frame (+Y along normal × tangent · w);
            // the sample's directions are in (T, N × T, N).
            let (phong, baked_normal) = baked.sample(s.uv);
            Some(FitPoint {
                material: LinearMaterial::of(&phong, view.ambient_light),
                normal: DVec3::new(baked_normal.x, baked_normal.y * s.handedness, baked_normal.z),
                position: view.model_view.transform_point3(s.point.position),
            })
        })
        .collect()
}

/// The glTF-PBR render of one view (its samples' `points`) with `conversion`.
fn pbr_image(view: &View, points: &[Option<FitPoint>], conversion: &Conversion) -> RgbaImage {
    let lights: Vec<(DVec4, DVec3, f64)> = view.lights.iter().map(|l| (l.at, l.illuminance, l.reference)).collect();
    let colours: Vec<DVec3> = view
        .samples
        .par_iter()
        .zip(points)
        .map(|(s, p)| match (s, p) {
            (Some(s), Some(p)) => {
                let material = conversion.material_of(&p.material);
                pbr::encode(pbr_radiance_at(&material, p.normal, s, p.position, &lights))
            }
            _ => BACKGROUND.as_dvec3(),
        })
        .collect();
    to_image(&colours, view.size)
}

/// Linear radiance toward the eye at one sample.
pub(crate) fn pbr_radiance_at(
    material: &PbrMaterial,
    normal: DVec3,
    sample: &PixelSample,
    position_view: DVec3,
    lights: &[(DVec4, DVec3, f64)],
) -> DVec3 {
    let v = sample.dirs.view.normalize_or(DVec3::Z);
    let mut radiance = material.emissive;
    for (k, &(at, illuminance, reference)) in lights.iter().enumerate() {
        let l = sample.dirs.lights[k].normalize_or(DVec3::Z);
        let falloff = if at.w > 0.0 {
            let d2 = at.truncate().distance_squared(position_view).max(1e-12);
            reference * reference / d2
        } else {
            1.0
        };
        radiance += pbr::reflected(material, normal, v, l) * illuminance * falloff * sample.dirs.shadow[k];
    }
    radiance
}

fn to_image(colours: &[DVec3], (w, h): (u32, u32)) -> RgbaImage {
    RgbaImage::from_fn(w, h, |x, y| {
        let c = colours[(y * w + x) as usize];
        let q = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        Rgba([q(c.x), q(c.y), q(c.z), 255])
    })
}

/// Minimizes `f` from `start` by Nelder–Mead (a simplex of 4 points in the
/// 3 parameters): the best point and how many times `f` ran.
fn nelder_mead(f: impl Fn([f64; 3]) -> f64, start: [f64; 3]) -> ([f64; 3], usize) {
    let steps = [0.15, 0.3, 0.3];
    let mut simplex: Vec<([f64; 3], f64)> = (0..4)
        .map(|k| {
            let mut p = start;
            if k > 0 {
                p[k - 1] += steps[k - 1];
            }
            (p, f(p))
        })
        .collect();
    let mut calls = 4;
    let at = |a: [f64; 3], b: [f64; 3], t: f64| [0, 1, 2].map(|i| a[i] + t * (b[i] - a[i]));
    for _ in 0..MAX_STEPS {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if simplex[3].1 - simplex[0].1 < CONVERGED_FLIP {
            break;
        }
        let centroid = [0, 1, 2].map(|i| simplex[..3].iter().map(|(p, _)| p[i]).sum::<f64>() / 3.0);
        let worst = simplex[3];
        let reflected = at(centroid, worst.0, -1.0);
        let fr = f(reflected);
        calls += 1;
        if fr < simplex[0].1 {
            let expanded = at(centroid, worst.0, -2.0);
            let fe = f(expanded);
            calls += 1;
            simplex[3] = if fe < fr { (expanded, fe) } else { (reflected, fr) };
        } else if fr < simplex[2].1 {
            simplex[3] = (reflected, fr);
        } else {
            let contracted = at(centroid, worst.0, 0.5);
            let fc = f(contracted);
            calls += 1;
            if fc < worst.1 {
                simplex[3] = (contracted, fc);
            } else {
                let best = simplex[0].0;
                for point in simplex.iter_mut().skip(1) {
                    let p = at(best, point.0, 0.5);
                    *point = (p, f(p));
                    calls += 1;
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    (simplex[0].0, calls)
}
