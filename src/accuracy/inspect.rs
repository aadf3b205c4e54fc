//! The pixel inspector: what one pixel of a view shows, term by term, in
//! the f64 reference and on the GPU — the colour, β, the ambient term and
//! each shining light's diffuse and specular terms (with its shadow), and
//! the surface point the pixel sees (s, t, position, normal, tangent frame).
//!
//! The reference's terms are Appendix B's at the surface point the
//! reference shades (`shading::phong_terms`), per fragment: the exact
//! surface's, or an imported model's triangle interpolated in f64. The GPU's are read back from
//! float renders of the same view that leave terms out: every light muted
//! (the ambient term), one light alone without the ambient light (its
//! terms), and that again without specular (its diffuse term); β from the
//! β view.

use glam::{DVec2, DVec3, Vec3};
use thiserror::Error;

use crate::budget::BudgetError;
use crate::gpu::{DrawSettings, GpuError, OffscreenRenderer};
use crate::mask::{BlendLayers, TexturesRevision};
use crate::scene::{BACKGROUND, Light, Lighting, Scene, ShadingMode, texture_matrix};
use crate::shading::{BlendedMaterial, Lights, blend, phong_terms, reference_pixel};

/// One light's share of a pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTerms {
    /// `d·light·max(Lz, 0)`, shadow included.
    pub diffuse: DVec3,
    /// `s·light·spec(R·V, n)`, shadow included.
    pub specular: DVec3,
    /// How much of the light reaches the point (the reference's ray: 0 or
    /// 1; None on the GPU side, whose map lookup is inside its terms).
    pub shadow: Option<f64>,
}

/// A pixel's colour and the terms it sums.
#[derive(Clone, Debug, PartialEq)]
pub struct Terms {
    /// The pixel's colour.
    pub color: DVec3,
    /// β there.
    pub beta: f64,
    /// `a·ambientLight` (times β in the modulated mode).
    pub ambient: DVec3,
    /// Each shining light's terms, in scene order.
    pub lights: Vec<LightTerms>,
}

/// The surface point a pixel sees (model space).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceAt {
    /// The surface parameter (s, t).
    pub uv: DVec2,
    /// The tiled pattern's coordinate there (the texture matrix applied).
    pub texcoord: DVec2,
    /// Position.
    pub position: DVec3,
    /// Unit normal.
    pub normal: DVec3,
    /// Unit tangent.
    pub tangent: DVec3,
    /// N × T.
    pub bitangent: DVec3,
    /// The shading normal in (T, B, N): +Z, unless a normal map bends it.
    pub shading_normal: DVec3,
}

/// One pixel, both ways.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelInspection {
    /// The pixel (x right, y down from the top left).
    pub pixel: (u32, u32),
    /// The view's size.
    pub size: (u32, u32),
    /// The surface point, None where the pixel shows the background.
    pub surface: Option<SurfaceAt>,
    /// The f64 reference's colour and terms.
    pub reference: Terms,
    /// The GPU's colour and terms (read back from float targets).
    pub gpu: Terms,
}

/// Why a pixel could not be inspected.
#[derive(Debug, Error)]
pub enum InspectError {
    /// The pixel is outside the view.
    #[error("pixel ({0}, {1}) is outside the {2}×{3} view")]
    Outside(u32, u32, u32, u32),
    /// The reference was over the memory budget.
    #[error(transparent)]
    Budget(#[from] BudgetError),
    /// The GPU could not render.
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

/// Most bytes [`Inspector`] keeps a view's float renders in (a larger
/// view, or one with many lights, is rendered again for each pixel).
pub const KEPT_VIEW_BYTES: usize = 128 << 20;

/// Inspects pixels, keeping the float renders the GPU's terms of the last
/// view were read from: another pixel of the same view (the same scene,
/// images, size and renderer settings) is read from them, not drawn
/// 3 + 2 × lights times again.
#[derive(Default)]
pub struct Inspector {
    kept: Option<KeptView>,
}

/// What a view's float renders were drawn from.
type ViewKey = (Scene, TexturesRevision, (u32, u32), DrawSettings);

/// A view's float renders, in [`term_scenes`]' order.
struct KeptView {
    key: ViewKey,
    images: Vec<image::Rgba32FImage>,
}

impl Inspector {
    /// Inspects `pixel` of `scene` seen at `size`, drawing with `offscreen`.
    pub fn inspect<'a>(
        &mut self,
        offscreen: &mut OffscreenRenderer,
        scene: &Scene,
        layers: impl Into<BlendLayers<'a>>,
        size: (u32, u32),
        pixel: (u32, u32),
    ) -> Result<PixelInspection, InspectError> {
        let layers = layers.into();
        if pixel.0 >= size.0 || pixel.1 >= size.1 {
            return Err(InspectError::Outside(pixel.0, pixel.1, size.0, size.1));
        }
        let (surface, reference) = reference_terms(scene, layers, size, pixel)?;
        let gpu = self.gpu_terms(offscreen, scene, layers, size, pixel)?;
        Ok(PixelInspection { pixel, size, surface, reference, gpu })
    }

    /// The GPU's terms at `pixel`, from float renders that leave terms out
    /// (the kept ones where they are this view's).
    fn gpu_terms(
        &mut self,
        offscreen: &mut OffscreenRenderer,
        scene: &Scene,
        layers: BlendLayers<'_>,
        size: (u32, u32),
        pixel: (u32, u32),
    ) -> Result<Terms, GpuError> {
        let key = (scene.clone(), layers.revision(), size, offscreen.renderer.draw_settings());
        let at = |image: &image::Rgba32FImage| {
            let [r, g, b, _] = image.get_pixel(pixel.0, pixel.1).0;
            Vec3::new(r, g, b).as_dvec3()
        };
        if let Some(kept) = self.kept.as_ref().filter(|k| k.key == key) {
            return Ok(terms_of(scene, &kept.images.iter().map(at).collect::<Vec<_>>()));
        }
        self.kept = None;
        let scenes = term_scenes(scene);
        let keep = scenes.len() * 16 * size.0 as usize * size.1 as usize <= KEPT_VIEW_BYTES;
        let mut images = Vec::with_capacity(if keep { scenes.len() } else { 0 });
        let mut values = Vec::with_capacity(scenes.len());
        for s in &scenes {
            let image = offscreen.render_rgba32f(s, layers, size)?;
            values.push(at(&image));
            if keep {
                images.push(image);
            }
        }
        if keep {
            self.kept = Some(KeptView { key, images });
        }
        Ok(terms_of(scene, &values))
    }
}

/// The f64 reference's side of [`Inspector::inspect`] alone (no GPU: quick enough
/// to follow the pointer): the surface point and the reference's terms.
pub fn inspect_reference<'a>(
    scene: &Scene,
    layers: impl Into<BlendLayers<'a>>,
    size: (u32, u32),
    pixel: (u32, u32),
) -> Result<(Option<SurfaceAt>, Terms), InspectError> {
    if pixel.0 >= size.0 || pixel.1 >= size.1 {
        return Err(InspectError::Outside(pixel.0, pixel.1, size.0, size.1));
    }
    Ok(reference_terms(scene, layers.into(), size, pixel)?)
}

/// The reference's surface point and terms at `pixel`, per fragment.
fn reference_terms(
    scene: &Scene,
    layers: BlendLayers<'_>,
    size: (u32, u32),
    pixel: (u32, u32),
) -> Result<(Option<SurfaceAt>, Terms), BudgetError> {
    let background = Terms { color: BACKGROUND.as_dvec3(), beta: 0.0, ambient: DVec3::ZERO, lights: Vec::new() };
    let Some(sample) = reference_pixel(scene, layers, size, pixel)? else { return Ok((None, background)) };
    let p = sample.point;
    let normal = p.normal.normalize_or_zero();
    let tangent = p.tangent.normalize_or_zero();
    let texcoord = texture_matrix(&scene.texture_transform).transform_point2(sample.uv);
    let surface = SurfaceAt {
        uv: sample.uv,
        texcoord,
        position: p.position,
        normal,
        tangent,
        bitangent: normal.cross(tangent),
        shading_normal: sample.dirs.normal,
    };
    let beta = sample.beta.clamp(0.0, 1.0);
    let lights = Lights::of(scene);
    let (material, factor): (BlendedMaterial, f64) = match scene.shading {
        ShadingMode::TwoMaterialPhong => (blend(&scene.materials, beta), 1.0),
        ShadingMode::Modulated => ((&scene.materials[0]).into(), beta),
        ShadingMode::BlendMask => {
            return Ok((Some(surface), Terms { color: DVec3::splat(beta), beta, ..background }));
        }
    };
    let terms = phong_terms(&material, &lights, &sample.dirs);
    let per_light: Vec<LightTerms> = (0..lights.count)
        .map(|k| LightTerms {
            diffuse: terms.diffuse[k] * factor,
            specular: terms.specular[k] * factor,
            shadow: Some(sample.dirs.shadow[k]),
        })
        .collect();
    let ambient = terms.ambient * factor;
    let color = per_light.iter().fold(ambient, |sum, l| sum + l.diffuse + l.specular);
    Ok((Some(surface), Terms { color, beta, ambient, lights: per_light }))
}

/// The views the GPU's terms are read from: the scene, its β view and,
/// unless it shows β, every light muted (the ambient term), then for each
/// shining light that light alone without the ambient light (its terms)
/// and that again without specular (its diffuse term).
fn term_scenes(scene: &Scene) -> Vec<Scene> {
    let mut scenes = vec![scene.clone(), Scene { shading: ShadingMode::BlendMask, ..scene.clone() }];
    if scene.shading == ShadingMode::BlendMask {
        return scenes;
    }
    let mut dark = scene.clone();
    dark.lights.iter_mut().for_each(|l| l.muted = true);
    scenes.push(dark);
    for light in scene.shining_lights() {
        let alone = Scene {
            lights: vec![Light { muted: false, solo: false, ..*light }],
            ambient_light: Vec3::ZERO,
            ..scene.clone()
        };
        let mut matte = alone.clone();
        matte.materials.iter_mut().for_each(|m| m.specular = Vec3::ZERO);
        scenes.extend([alone, matte]);
    }
    scenes
}

/// The GPU's terms from the pixel's value in each of [`term_scenes`].
fn terms_of(scene: &Scene, values: &[DVec3]) -> Terms {
    let (color, beta) = (values[0], values[1].x);
    if scene.shading == ShadingMode::BlendMask {
        return Terms { color, beta, ambient: DVec3::ZERO, lights: Vec::new() };
    }
    let lights = values[3..]
        .chunks_exact(2)
        .map(|pair| LightTerms { diffuse: pair[1], specular: pair[0] - pair[1], shadow: None })
        .collect();
    Terms { color, beta, ambient: values[2], lights }
}

/// The inspection as text: the surface point, then one row per term with
/// the reference's value, the GPU's and their difference.
pub fn report(inspection: &PixelInspection, scene: &Scene) -> String {
    let (x, y) = inspection.pixel;
    let (w, h) = inspection.size;
    let mut out = format!("pixel ({x}, {y}) of {w}×{h}\n");
    let Some(s) = inspection.surface else {
        out.push_str("the background: no surface here\n");
        return out;
    };
    let v = |v: DVec3| format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z);
    out.push_str(&format!(
        "surface s = {:.5}, t = {:.5}; pattern coordinate ({:.4}, {:.4})\n",
        s.uv.x, s.uv.y, s.texcoord.x, s.texcoord.y
    ));
    out.push_str(&format!("position {}, normal {}\n", v(s.position), v(s.normal)));
    out.push_str(&format!("tangent {}, bitangent {}\n", v(s.tangent), v(s.bitangent)));
    if s.shading_normal != DVec3::Z {
        out.push_str(&format!("shading normal in (T, B, N) {} (the normal maps, blended by β)\n", v(s.shading_normal)));
    }
    if scene.quality.lighting == Lighting::PerVertex {
        out.push_str("(per-vertex lighting: the GPU's terms are interpolated, the reference's exact per fragment)\n");
    }
    let (r, g) = (&inspection.reference, &inspection.gpu);
    out.push_str(&format!("{:<20} {:<30} {:<30} {}\n", "", "f64 reference", "GPU", "GPU − reference"));
    let row = |out: &mut String, name: &str, a: DVec3, b: DVec3| {
        out.push_str(&format!("{name:<20} {:<30} {:<30} {}\n", v(a), v(b), v(b - a)));
    };
    let scalar = |out: &mut String, name: &str, a: f64, b: f64| {
        out.push_str(&format!("{name:<20} {a:<30.4} {b:<30.4} {:+.4}\n", b - a));
    };
    row(&mut out, "colour", r.color, g.color);
    row(&mut out, "ambient", r.ambient, g.ambient);
    for (k, (a, b)) in r.lights.iter().zip(&g.lights).enumerate() {
        row(&mut out, &format!("light {} diffuse", k + 1), a.diffuse, b.diffuse);
        row(&mut out, &format!("light {} specular", k + 1), a.specular, b.specular);
    }
    scalar(&mut out, "β", r.beta, g.beta);
    if scene.shading == ShadingMode::TwoMaterialPhong {
        // The material mix each side shades with: the materials blended by its β.
        let (a, b) = (blend(&scene.materials, r.beta), blend(&scene.materials, g.beta));
        row(&mut out, "mix ambient", a.ambient, b.ambient);
        row(&mut out, "mix diffuse", a.diffuse, b.diffuse);
        row(&mut out, "mix specular", a.specular, b.specular);
        scalar(&mut out, "mix shininess", a.shininess, b.shininess);
    }
    for (k, a) in r.lights.iter().enumerate() {
        if let Some(shadow) = a.shadow.filter(|v| *v < 1.0) {
            out.push_str(&format!("light {} is hidden here (the reference's shadow ray: {shadow})\n", k + 1));
        }
    }
    out
}

/// The reference's side at a pixel as a few lines (what the pointer is over).
pub fn reference_summary(surface: Option<&SurfaceAt>, terms: &Terms, scene: &Scene) -> String {
    let Some(s) = surface else { return "the background: no surface here".to_owned() };
    let v = |v: DVec3| format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z);
    let mut out = format!(
        "s = {:.5}, t = {:.5}, normal {}\ncolour {}, β {:.4}",
        s.uv.x,
        s.uv.y,
        v(s.normal),
        v(terms.color),
        terms.beta
    );
    if scene.shading == ShadingMode::TwoMaterialPhong {
        let mix = blend(&scene.materials, terms.beta);
        out.push_str(&format!(
            "\nmix: ambient {}, diffuse {}, specular {}, shininess {:.3}",
            v(mix.ambient),
            v(mix.diffuse),
            v(mix.specular),
            mix.shininess
        ));
    }
    out
}
