//! Which effects a scene needs: the renderer compiles a shader specialized
//! to exactly these (WGSL `override` constants) and skips the rest.

use std::fmt;

use glam::Vec3;

use crate::mask::BlendLayers;
use crate::scene::{Lighting, MAX_LIGHTS, MaskFilter, Material, Precision, Scene, ShadingMode};

/// A shader switch: an effect a specialized pipeline can leave out. This is
/// the one table of switches: pipeline keys, the WGSL `override` constants
/// and the feature key are all derived from it (a new switch adds a variant
/// here, its field in [`Features`] and its `override` in `common.wgsl`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Switch {
    /// β sampled from the mask texture.
    Mask,
    /// Two materials blended by β.
    Mix,
    /// The specular term.
    Specular,
    /// The ambient term.
    Ambient,
    /// β combined with the surface's paint layer (a second texture, sampled
    /// at the untiled surface coordinate).
    Paint,
    /// Each light's shadow map looked up (rendered first, where the
    /// surface can hide part of itself from a light).
    Shadow,
    /// The materials' normal maps bend the shading normal (`normal_map`).
    NormalMap,
}

/// The WGSL `override` constant that sets the light loop's length ([`Features::lights`]).
pub const LIGHT_COUNT: &str = "LIGHT_COUNT";

/// The WGSL `override` constant that sets the shadow lookups per light ([`Features::shadow_taps`]).
pub const SHADOW_TAPS: &str = "SHADOW_TAPS";

/// The WGSL `override` constant that reads shadows from the shadow cache
/// (`gpu` bakes it where the maps stay the same; [`Features::shadow_cache`]).
pub const SHADOW_CACHE: &str = "SHADOW_CACHE";
/// Name of the WGSL `override` naming the lights a fragment looks up in
/// their shadow maps, a bit each ([`Features::shadow_lookups`]).
pub const SHADOW_LOOKUPS: &str = "SHADOW_LOOKUPS";

/// The WGSL `override` constant that projects the light and view
/// directions per fragment (`Lighting::PerFragmentFrame`).
pub const FRAGMENT_FRAME: &str = "FRAGMENT_FRAME";

/// How many switches there are (the length of every switch array).
pub const SWITCH_COUNT: usize = Switch::ALL.len();

impl Switch {
    /// Every switch, in the order keys and constants list them.
    pub const ALL: [Switch; 7] = [
        Switch::Mask,
        Switch::Mix,
        Switch::Specular,
        Switch::Ambient,
        Switch::Paint,
        Switch::Shadow,
        Switch::NormalMap,
    ];

    /// The WGSL `override` constant that carries the switch.
    pub fn constant(self) -> &'static str {
        match self {
            Switch::Mask => "HAS_MASK",
            Switch::Mix => "HAS_MIX",
            Switch::Specular => "HAS_SPECULAR",
            Switch::Ambient => "HAS_AMBIENT",
            Switch::Paint => "HAS_PAINT",
            Switch::Shadow => "HAS_SHADOW",
            Switch::NormalMap => "HAS_NORMAL_MAP",
        }
    }

    /// Its name in the feature key (`mask·mix·specular·ambient`).
    pub fn name(self) -> &'static str {
        match self {
            Switch::Mask => "mask",
            Switch::Mix => "mix",
            Switch::Specular => "specular",
            Switch::Ambient => "ambient",
            Switch::Paint => "paint",
            Switch::Shadow => "shadows",
            Switch::NormalMap => "normal map",
        }
    }
}

/// The effects one frame of a scene simulates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Features {
    /// The shading mode (entry points).
    pub shading: ShadingMode,
    /// β is sampled from the mask texture (else it is the mask's constant value).
    pub mask: bool,
    /// Two materials are blended by β (else one material, premixed on the CPU).
    pub mix: bool,
    /// The specular term (a `pow` per fragment) is evaluated.
    pub specular: bool,
    /// The ambient term is added.
    pub ambient: bool,
    /// How many lights the light loop runs over (`scene::shining`; 0 in
    /// the β view, which lights nothing).
    pub lights: u32,
    /// β is combined with the paint layer (sampled only where anything is painted).
    pub paint: bool,
    /// Shadow maps are drawn and looked up (`shading::shadows::casts_shadows`).
    pub shadow: bool,
    /// Shadow lookups per light: 1 (bilinear) or 9 (PCF 3 × 3, taken as four weighted bilinear taps); 1 without shadows.
    pub shadow_taps: u32,
    /// The shadows are read from the surface's shadow cache, baked from the
    /// maps, instead of looked up in them: not an effect of the scene but
    /// how the renderer computes one, so [`Features::of`] and
    /// [`Features::full`] leave it off and the renderer turns it on for a
    /// frame whose maps it need not redraw (`shading::shadow_cache`).
    pub shadow_cache: bool,
    /// The lights a fragment looks up in their shadow maps, bit i for light
    /// i: those with maps, or, where the frame reads the shadow cache, those
    /// beside it whose maps are drawn again frame after frame (one moving
    /// with the camera, one dragged; set by the renderer). A light without
    /// a map costs no lookup.
    pub shadow_lookups: u32,
    /// The materials' normal maps are sampled and bend the normal
    /// (`normal_map::uses_normal_maps`).
    pub normal_map: bool,
    /// Mask filtering (irrelevant without `mask`).
    pub filter: MaskFilter,
    /// Samples per pixel.
    pub msaa: u32,
    /// Per-fragment or per-vertex lighting (per vertex only in two-material Phong).
    pub lighting: Lighting,
    /// Fragment lighting precision (f16 only for per-fragment two-material Phong).
    pub precision: Precision,
}

/// The lighting and precision a scene's quality asks for, where its mode has them.
fn lighting_of(scene: &Scene) -> (Lighting, Precision) {
    if scene.shading != ShadingMode::TwoMaterialPhong {
        return (Lighting::PerFragment, Precision::F32);
    }
    let q = scene.quality;
    let precision = if q.lighting.per_fragment() { q.precision } else { Precision::F32 };
    (q.lighting, precision)
}

/// Lookups per light the scene's shadow filter asks for.
fn shadow_taps(scene: &Scene) -> u32 {
    match scene.quality.shadows {
        crate::scene::Shadows::Map { filter: crate::scene::ShadowFilter::Pcf, .. } => 9,
        _ => 1,
    }
}

fn lit(materials: &[Material], light: bool, term: impl Fn(&Material) -> Vec3) -> bool {
    light && materials.iter().any(|m| term(m) != Vec3::ZERO)
}

impl Features {
    /// What `scene` with `layers` (the pattern mask, and the paint layer if
    /// any) calls for:
    /// - mask sampling and material mixing, unless the mask is constant or
    ///   both materials are equal (mixing also only in two-material Phong);
    /// - the paint layer, only while anything is painted on it (then β
    ///   varies even over a constant pattern);
    /// - the shining lights (muted, dark and un-soloed ones left out);
    /// - shadow maps, only where the surface can hide part of itself from a
    ///   light (not on a sphere or a plane) and shadows are on;
    /// - normal maps, only where a material has one (two-material Phong per fragment);
    /// - specular, unless no light shines or every specular that can show is zero;
    /// - ambient, unless the ambient light or every ambient that can show is zero;
    /// - the shading mode, the mask filter and the MSAA count as set.
    pub fn of<'a>(scene: &Scene, layers: impl Into<BlendLayers<'a>>) -> Self {
        let layers = layers.into();
        let [m0, m1] = &scene.materials;
        let pattern_varies = layers.pattern.uniform_value().is_none();
        let painted = layers.painted().is_some();
        let (mask_needed, paint, mix, shown): (bool, bool, bool, Vec<Material>) = match scene.shading {
            ShadingMode::TwoMaterialPhong => {
                let two = m0 != m1;
                (
                    two && pattern_varies,
                    two && painted,
                    two && (pattern_varies || painted),
                    vec![m0.clone(), m1.clone()],
                )
            }
            ShadingMode::Modulated => (pattern_varies, painted, false, vec![m0.clone()]),
            ShadingMode::BlendMask => (pattern_varies, painted, false, Vec::new()),
        };
        let (lighting, precision) = lighting_of(scene);
        let lights = if scene.shading == ShadingMode::BlendMask { 0 } else { scene.shining_lights().count() as u32 };
        Self {
            shading: scene.shading,
            mask: mask_needed,
            mix,
            paint,
            specular: lit(&shown, lights > 0, |m| m.specular),
            ambient: lit(&shown, scene.ambient_light != Vec3::ZERO, |m| m.ambient),
            shadow: super::shadows::casts_shadows(scene),
            shadow_taps: shadow_taps(scene),
            shadow_cache: false,
            shadow_lookups: light_bits(super::shadows::shadowed_lights(scene)),
            normal_map: super::normal_map::uses_normal_maps(scene),
            lights,
            filter: scene.quality.mask_filter,
            msaa: scene.quality.msaa,
            lighting,
            precision,
        }
    }

    /// Every effect on: the unspecialized shader of the scene's mode.
    pub fn full(scene: &Scene) -> Self {
        Self {
            shading: scene.shading,
            mask: true,
            mix: scene.shading == ShadingMode::TwoMaterialPhong,
            paint: true,
            specular: scene.shading != ShadingMode::BlendMask,
            ambient: scene.shading != ShadingMode::BlendMask,
            shadow: scene.shading != ShadingMode::BlendMask,
            shadow_taps: shadow_taps(scene),
            shadow_cache: false,
            shadow_lookups: if scene.shading == ShadingMode::BlendMask { 0 } else { light_bits([true; MAX_LIGHTS]) },
            normal_map: scene.shading == ShadingMode::TwoMaterialPhong && lighting_of(scene).0.per_fragment(),
            lights: if scene.shading == ShadingMode::BlendMask { 0 } else { MAX_LIGHTS as u32 },
            filter: scene.quality.mask_filter,
            msaa: scene.quality.msaa,
            lighting: lighting_of(scene).0,
            precision: lighting_of(scene).1,
        }
    }

    /// Whether `switch` is on.
    pub fn switch(&self, switch: Switch) -> bool {
        match switch {
            Switch::Mask => self.mask,
            Switch::Mix => self.mix,
            Switch::Specular => self.specular,
            Switch::Ambient => self.ambient,
            Switch::Paint => self.paint,
            Switch::Shadow => self.shadow,
            Switch::NormalMap => self.normal_map,
        }
    }

    /// Every switch's state, in [`Switch::ALL`] order.
    pub fn switches(&self) -> [bool; SWITCH_COUNT] {
        Switch::ALL.map(|s| self.switch(s))
    }

    /// The names of the effects that are on, e.g. `mask·mix·specular·ambient`
    /// (`shadows (cached)` where the frame reads the shadow cache,
    /// `shadows (cached, 1 looked up)` where it looks a light up beside it).
    pub fn key(&self) -> String {
        let name = |s: &Switch| match s {
            Switch::Shadow if self.shadow_cache && self.shadow_lookups > 0 => {
                format!("shadows (cached, {} looked up)", self.shadow_lookups.count_ones())
            }
            Switch::Shadow if self.shadow_cache => "shadows (cached)".to_owned(),
            _ => s.name().to_owned(),
        };
        let on: Vec<String> = Switch::ALL.iter().filter(|s| self.switch(**s)).map(name).collect();
        if on.is_empty() { "diffuse only".to_owned() } else { on.join("·") }
    }
}

/// Bit i set where `lights[i]` (a [`Features::shadow_lookups`] set).
pub fn light_bits(lights: [bool; MAX_LIGHTS]) -> u32 {
    lights.iter().rev().fold(0, |bits, on| (bits << 1) | u32::from(*on))
}

impl fmt::Display for Features {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mode = match self.shading {
            ShadingMode::TwoMaterialPhong => "phong",
            ShadingMode::Modulated => "modulated",
            ShadingMode::BlendMask => "β view",
        };
        let filter = if self.mask { format!(" · {}", self.filter.label()) } else { String::new() };
        let lighting = match self.lighting {
            Lighting::PerVertex => " · per vertex",
            Lighting::PerFragmentFrame => " · frame per fragment",
            Lighting::PerFragment => "",
        };
        let precision = if self.precision == Precision::F16 { " · f16" } else { "" };
        let lights = match self.lights {
            _ if self.shading == ShadingMode::BlendMask => String::new(),
            1 => String::new(),
            n => format!(" · {n} lights"),
        };
        write!(f, "{mode}: {}{lights}{filter}{lighting}{precision} · {}× MSAA", self.key(), self.msaa)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ShadingMode;

    use crate::mask::{BlendMask, PaintLayer};

    fn of(scene: &Scene) -> Features {
        Features::of(scene, &BlendMask::default())
    }

    #[test]
    fn every_switch_is_an_override_of_the_shader() {
        let wgsl = include_str!("../../shaders/common.wgsl");
        for switch in Switch::ALL {
            assert!(wgsl.contains(&format!("override {}: bool", switch.constant())), "{switch:?}");
        }
        let declared = wgsl.lines().filter(|l| l.trim_start().starts_with("override ") && l.contains(": bool")).count();
        // FRAGMENT_FRAME (a quality choice) and SHADOW_CACHE (how shadows are
        // computed) are the booleans that are not switches.
        assert_eq!(declared, Switch::ALL.len() + 2, "no override without a switch");
        assert!(wgsl.contains(&format!("override {SHADOW_CACHE}: bool")), "the shadow cache");
        assert!(wgsl.contains(&format!("override {SHADOW_LOOKUPS}: u32")), "the lights looked up");
        assert!(wgsl.contains(&format!("override {LIGHT_COUNT}: u32")), "the light loop's length");
        assert!(wgsl.contains(&format!("override {SHADOW_TAPS}: u32")), "the shadow lookups");
        assert!(wgsl.contains(&format!("override {FRAGMENT_FRAME}: bool")), "the per-fragment frame");
    }

    #[test]
    fn the_seed_scene_needs_everything() {
        let f = of(&Scene::default());
        assert!(f.mask && f.mix && f.specular && f.ambient && !f.paint && !f.shadow);
        assert_eq!(f.key(), "mask·mix·specular·ambient");
        assert_eq!(f.lights, 1);
        let full = Features::full(&Scene::default());
        let lacks = Features { paint: false, lights: 1, shadow: false, shadow_lookups: 0, normal_map: false, ..full };
        assert_eq!(f.shadow_taps, 9, "the default PCF (drawn only where shadows fall)");
        assert_eq!(lacks, f, "full, less the layer, the lights, the shadows and the normal maps it lacks");
    }

    #[test]
    fn only_the_lights_with_shadow_maps_are_looked_up() {
        let mut scene = Scene::default();
        scene.lights = vec![crate::scene::Light::default(); 3];
        scene.lights[1].shadow = true;
        let f = of(&scene);
        assert!(f.shadow, "the tube shadows itself");
        assert_eq!((f.lights, f.shadow_lookups), (3, 0b10), "three lights, the second with maps");
        scene.lights[1].intensity = 0.0;
        assert_eq!(of(&scene).shadow_lookups, 0, "a light that does not shine casts no shadow");
        assert_eq!(Features::full(&scene).shadow_lookups, 0xff, "the full shader: any light");
    }

    #[test]
    fn the_light_loop_runs_over_the_lights_that_shine() {
        let mut scene = Scene::default();
        scene.lights = vec![crate::scene::Light::default(); 4];
        assert_eq!(of(&scene).lights, 4);
        scene.lights[0].muted = true;
        scene.lights[1].intensity = 0.0;
        assert_eq!(of(&scene).lights, 2, "muted and dark lights add nothing");
        assert!(of(&scene).to_string().contains("· 2 lights ·"), "{}", of(&scene));
        scene.lights[3].solo = true;
        assert_eq!(of(&scene).lights, 1);
        assert!(!of(&scene).to_string().contains("light"), "one light, as in the seed, is not mentioned");
        for light in &mut scene.lights {
            light.muted = true;
            light.solo = false;
        }
        let f = of(&scene);
        assert_eq!((f.lights, f.specular), (0, false), "everything muted: ambient only");
        scene.shading = ShadingMode::BlendMask;
        assert_eq!(Features::full(&scene).lights, 0, "the β view lights nothing");
    }

    #[test]
    fn the_paint_layer_is_sampled_only_once_something_is_painted() {
        let scene = Scene::default();
        let pattern = BlendMask::filled(8, 8, 0.3);
        let empty = PaintLayer::empty(16, 4);
        let f = Features::of(&scene, BlendLayers::new(&pattern, &empty));
        assert!(!f.paint && !f.mask && !f.mix, "an empty layer over a constant pattern: {f}");
        let painted = PaintLayer::from_straight(2, 1, &[1.0, 0.0], &[1.0, 0.0]);
        let f = Features::of(&scene, BlendLayers::new(&pattern, &painted));
        assert!(f.paint && !f.mask && f.mix, "paint over a constant pattern varies β: {f}");
        assert_eq!(f.key(), "mix·specular·ambient·paint");
        let mut same = scene.clone();
        same.materials[1] = same.materials[0].clone();
        assert!(!Features::of(&same, BlendLayers::new(&pattern, &painted)).paint, "nothing to blend");
    }

    #[test]
    fn a_constant_mask_needs_no_sampling_and_no_mixing() {
        let f = Features::of(&Scene::default(), &BlendMask::filled(8, 8, 0.3));
        assert!(!f.mask && !f.mix && f.specular && f.ambient);
    }

    #[test]
    fn equal_materials_need_no_sampling_and_no_mixing() {
        let mut scene = Scene::default();
        scene.materials[1] = scene.materials[0].clone();
        assert!(!of(&scene).mask && !of(&scene).mix);
    }

    #[test]
    fn zero_specular_drops_the_specular_term() {
        let mut scene = Scene::default();
        assert!(of(&scene).specular);
        scene.materials[0].specular = Vec3::ZERO;
        assert!(of(&scene).specular, "material 1 still shines");
        scene.materials[1].specular = Vec3::ZERO;
        assert!(!of(&scene).specular);
        let mut dark = Scene::default();
        dark.lights[0].color = Vec3::ZERO;
        assert!(!of(&dark).specular, "no light, no highlight");
    }

    #[test]
    fn zero_ambient_light_or_reflectance_drops_the_ambient_term() {
        let scene = Scene { ambient_light: Vec3::ZERO, ..Scene::default() };
        assert!(!of(&scene).ambient);
        let mut scene = Scene::default();
        scene.materials[0].ambient = Vec3::ZERO;
        scene.materials[1].ambient = Vec3::ZERO;
        assert!(!of(&scene).ambient);
    }

    #[test]
    fn modes_decide_what_is_shown() {
        let mut scene = Scene { shading: ShadingMode::Modulated, ..Scene::default() };
        scene.materials[0].specular = Vec3::ZERO;
        let f = of(&scene);
        assert!(f.mask && !f.mix && !f.specular, "modulated lights material 0 only: {f}");
        scene.shading = ShadingMode::BlendMask;
        let f = of(&scene);
        assert!(f.mask && !f.mix && !f.specular && !f.ambient, "{f}");
        assert!(!Features::of(&scene, &BlendMask::filled(2, 2, 1.0)).mask);
    }

    #[test]
    fn filter_and_msaa_come_from_the_quality() {
        let mut scene = Scene::default();
        scene.quality.mask_filter = MaskFilter::Nearest;
        scene.quality.msaa = 4;
        let f = of(&scene);
        assert_eq!((f.filter, f.msaa), (MaskFilter::Nearest, 4));
        assert_eq!(f.to_string(), "phong: mask·mix·specular·ambient · nearest · 4× MSAA");
    }
}
