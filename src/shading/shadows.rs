//! Shadows only where they fall. Which shining lights can cast a shadow in
//! a scene (the surface hiding part of itself from the light: never on a
//! convex or flat surface), the views a light's shadow map is rendered from
//! (one orthographic or perspective view around the scene's bounding
//! sphere, or six cube faces for a point light inside it), and for the f64
//! reference the exact visibility of a light, by casting a ray against a
//! mesh finer than any the GPU draws.

use std::sync::{Arc, Mutex};

use glam::{DMat4, DVec3, DVec4, Vec3};

use super::phong::{TangentSpaceDirs, vertex_stage};
use crate::budget::{self, BudgetError};
use crate::geometry::{self, Mesh, Ray, TriangleBvh, any_perpendicular};
use crate::scene::{MAX_LIGHTS, Scene, ShadingMode, Shadows, Shape};

/// The occluders built last, with the geometry (shape and model scale)
/// they were built from. The per-pixel reference (the pixel inspector's
/// hover and click, the CLI's `inspect`) asks for one scene's occluders
/// pixel after pixel: its mesh and BVH are built once, not per pixel.
/// They stay held (tens of MB for a fine tube) until another geometry's
/// replace them.
static LAST_BUILT: Mutex<Option<((Shape, Vec3), Occluders)>> = Mutex::new(None);

/// A point light farther than this many bounding radii from the centre
/// gets one perspective view; nearer, six cube faces.
const OUTSIDE: f64 = 1.05;

/// For each shining light (scene order), whether it needs a shadow map:
/// the light casts shadows, shadows are on, the mode lights, and the
/// surface can shadow itself.
pub fn shadowed_lights(scene: &Scene) -> [bool; MAX_LIGHTS] {
    let mut out = [false; MAX_LIGHTS];
    let on = scene.quality.shadows != Shadows::Off
        && scene.shading != ShadingMode::BlendMask
        && scene.shining_lights().any(|l| l.shadow)
        && geometry::surface_of(&scene.shape).self_shadows();
    for (slot, light) in out.iter_mut().zip(scene.shining_lights()) {
        *slot = on && light.shadow;
    }
    out
}

/// Whether any light of `scene` needs a shadow map.
pub fn casts_shadows(scene: &Scene) -> bool {
    shadowed_lights(scene).contains(&true)
}

/// One view a shadow map layer is rendered from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowView {
    /// World → the layer's clip space (depth in [0, 1], nearer is smaller).
    pub world_to_clip: DMat4,
    /// How long one texel is, in world units: at distance 1 from the light
    /// for a perspective view, everywhere for an orthographic one.
    pub texel: f64,
    /// Perspective (a point light) or orthographic (a directional one).
    pub perspective: bool,
}

/// The views of a light at `light` (world space; w = 1 a point, w = 0 the
/// direction toward a directional light) whose map is `resolution` texels
/// wide, around a scene of bounding radius `radius` about the origin.
pub fn shadow_views(light: DVec4, radius: f64, resolution: u32) -> Vec<ShadowView> {
    let r = radius.max(1e-9) * 1.02;
    let res = f64::from(resolution.max(1));
    if light.w == 0.0 {
        let d = light.truncate().try_normalize().unwrap_or(DVec3::Z);
        let view = DMat4::look_at_rh(d * 2.0 * r, DVec3::ZERO, any_perpendicular(d));
        let projection = DMat4::orthographic_rh(-r, r, -r, r, 0.5 * r, 3.5 * r);
        return vec![ShadowView { world_to_clip: projection * view, texel: 2.0 * r / res, perspective: false }];
    }
    let at = light.truncate();
    let distance = at.length();
    if distance > OUTSIDE * r {
        let half = (r / distance).asin() * 1.02;
        let to_centre = -at / distance;
        let view = DMat4::look_at_rh(at, DVec3::ZERO, any_perpendicular(to_centre));
        let projection = DMat4::perspective_rh(2.0 * half, 1.0, (distance - r) * 0.98, (distance + r) * 1.02);
        return vec![ShadowView { world_to_clip: projection * view, texel: 2.0 * half.tan() / res, perspective: true }];
    }
    let projection = DMat4::perspective_rh(std::f64::consts::FRAC_PI_2, 1.0, r * 1e-4, distance + r * 1.02);
    let faces = [
        (DVec3::X, DVec3::Z),
        (DVec3::NEG_X, DVec3::Z),
        (DVec3::Y, DVec3::Z),
        (DVec3::NEG_Y, DVec3::Z),
        (DVec3::Z, DVec3::X),
        (DVec3::NEG_Z, DVec3::X),
    ];
    faces
        .into_iter()
        .map(|(forward, up)| ShadowView {
            world_to_clip: projection * DMat4::look_at_rh(at, at + forward, up),
            texel: 2.0 / res,
            perspective: true,
        })
        .collect()
}

/// Most shadow-map layers one frame uses (every light a point inside the
/// bounds: six faces each).
pub const MAX_SHADOW_VIEWS: usize = 6 * MAX_LIGHTS;
/// Most bytes the shadow maps of one frame take (32-bit depth): more
/// layers than fit at the asked resolution are drawn at a smaller one.
pub const SHADOW_BYTES: u64 = 256 << 20;

/// Where each shining light's shadow lives in the frame's shadow-map layers.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowLayout {
    /// Per shining light (scene order): its first layer and how many it has;
    /// None for a light without a shadow map.
    pub lights: [Option<(u32, u32)>; MAX_LIGHTS],
    /// Every layer's view, lights in order.
    pub views: Vec<ShadowView>,
    /// Texels along a layer's side (the asked size, or smaller to fit
    /// [`SHADOW_BYTES`]).
    pub resolution: u32,
    /// Factor on the lookup's normal offset: 1 (a test sets −1 to prove a
    /// flipped bias is caught).
    pub offset_scale: f32,
    /// A shadow cache texel's size in uv (the bake's gutter step; set by
    /// the renderer where the frame has a cache).
    pub cache_texel: (f32, f32),
}

impl ShadowLayout {
    /// No shadow maps.
    pub fn none() -> Self {
        Self {
            lights: [None; MAX_LIGHTS],
            views: Vec::new(),
            resolution: 1,
            offset_scale: 1.0,
            cache_texel: (0.0, 0.0),
        }
    }

    /// The layers of `scene`'s shadowed lights.
    pub fn of(scene: &Scene) -> Self {
        let Shadows::Map { resolution, .. } = scene.quality.shadows else { return Self::none() };
        let shadowed = shadowed_lights(scene);
        let to_world = scene.camera.view_matrix().inverse();
        let radius = f64::from(scene.bounding_radius());
        let worlds: Vec<Option<DVec4>> =
            scene.shining_lights().zip(shadowed).map(|(light, on)| on.then(|| light.in_world(&to_world))).collect();
        let layers: usize = worlds.iter().flatten().map(|w| shadow_views(*w, radius, 1).len()).sum();
        if layers == 0 {
            return Self::none();
        }
        let mut resolution = resolution.clamp(16, 8192);
        while u64::from(resolution).pow(2) * 4 * layers as u64 > SHADOW_BYTES && resolution > 64 {
            resolution /= 2;
        }
        let mut out = Self { resolution, ..Self::none() };
        for (slot, world) in out.lights.iter_mut().zip(&worlds) {
            if let Some(world) = world {
                let views = shadow_views(*world, radius, resolution);
                *slot = Some((out.views.len() as u32, views.len() as u32));
                out.views.extend(views);
            }
        }
        out
    }
}

/// The surface as shadow rays see it: a fine mesh in world space (model
/// scale applied) and its BVH.
#[derive(Clone)]
pub struct Occluders {
    mesh: Arc<Mesh>,
    bvh: Arc<TriangleBvh>,
    /// How far a ray starts off the surface, world units.
    offset: f64,
}

impl std::fmt::Debug for Occluders {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Occluders({} triangles)", self.mesh.indices.len() / 3)
    }
}

impl Occluders {
    /// The occluders of `scene`, if any light of it needs shadows, after
    /// asking the memory budget for the mesh and its BVH.
    pub fn of(scene: &Scene) -> Result<Option<Self>, BudgetError> {
        if !casts_shadows(scene) {
            return Ok(None);
        }
        let geometry = (scene.shape.clone(), scene.model_scale);
        let last = LAST_BUILT.lock().ok().and_then(|last| last.clone());
        if let Some((_, occluders)) = last.filter(|(built_for, _)| *built_for == geometry) {
            return Ok(Some(occluders));
        }
        let occluders = Self::build(scene)?;
        if let Ok(mut last) = LAST_BUILT.lock() {
            *last = Some((geometry, occluders.clone()));
        }
        Ok(Some(occluders))
    }

    fn build(scene: &Scene) -> Result<Self, BudgetError> {
        let surface = geometry::surface_of(&scene.shape);
        budget::check(|| "the shadow rays' mesh and BVH".to_owned(), surface.occluder_bytes())?;
        let fine = surface.occluder_mesh();
        let scale = scene.model_scale;
        let mut mesh = Mesh::clone(&fine);
        mesh.positions.iter_mut().for_each(|p| *p *= scale);
        let bvh = Arc::new(TriangleBvh::new(&mesh));
        let offset = 2e-3 * f64::from(scene.bounding_radius()).max(1e-12);
        Ok(Self { mesh: Arc::new(mesh), bvh, offset })
    }

    /// 1 where `light` (world; see `Light::in_world`) reaches the surface
    /// point `position` with unit normal `normal` (both world space), 0 where
    /// the surface hides it. A point facing away from the light is unlit
    /// anyway and counts as reached (no ray is cast).
    pub fn visibility(&self, position: DVec3, normal: DVec3, light: DVec4) -> f64 {
        let toward = if light.w > 0.0 { light.truncate() - position } else { light.truncate() };
        let facing = normal.dot(toward);
        if facing <= 0.0 || !toward.is_finite() || toward.length_squared() == 0.0 {
            return 1.0;
        }
        // Start a hair off the surface on the light's side, so the ray
        // never meets the triangles the point itself lies on.
        let origin = position + normal * self.offset;
        let direction = if light.w > 0.0 { light.truncate() - origin } else { toward };
        let t_max = if light.w > 0.0 { 1.0 } else { f64::INFINITY };
        let ray = Ray { origin, direction };
        if self.bvh.occluded(&self.mesh, &ray, 0.0, t_max) { 0.0 } else { 1.0 }
    }
}

/// Shadow rays for one image: the occluders, each shining light in world
/// space and the model matrix that takes surface points there.
#[derive(Debug)]
pub struct ShadowRays {
    occluders: Occluders,
    lights: [DVec4; MAX_LIGHTS],
    shadowed: [bool; MAX_LIGHTS],
    scale: DVec3,
    normal: glam::DMat3,
}

impl ShadowRays {
    /// The shadow rays of `scene`, if any light needs them (the budget is
    /// asked for their mesh first).
    pub fn new(scene: &Scene) -> Result<Option<Self>, BudgetError> {
        let Some(occluders) = Occluders::of(scene)? else { return Ok(None) };
        let to_world = scene.camera.view_matrix().inverse();
        let mut lights = [DVec4::ZERO; MAX_LIGHTS];
        for (slot, light) in lights.iter_mut().zip(scene.shining_lights()) {
            *slot = light.in_world(&to_world);
        }
        let scale = scene.model_scale.as_dvec3();
        let normal = crate::scene::normal_matrix(glam::DMat3::from_diagonal(scale));
        Ok(Some(Self { occluders, lights, shadowed: shadowed_lights(scene), scale, normal }))
    }

    /// Each shining light's visibility (1 lit, 0 hidden) at a model-space
    /// surface point; lights without a shadow map are always 1.
    pub fn at(&self, point: &geometry::SurfacePoint) -> [f64; MAX_LIGHTS] {
        let position = point.position * self.scale;
        let normal = crate::shading::safe_normalize(self.normal * point.normal, DVec3::Z);
        let mut out = [1.0; MAX_LIGHTS];
        for ((slot, light), shadowed) in out.iter_mut().zip(self.lights).zip(self.shadowed) {
            if shadowed {
                *slot = self.occluders.visibility(position, normal, light);
            }
        }
        out
    }
}

/// [`vertex_stage`] with each light's visibility filled in where `rays`
/// casts shadows: what every path of the f64 reference shades a point with.
pub fn lit_stage(
    matrices: &crate::scene::SceneMatrices,
    rays: Option<&ShadowRays>,
    point: &geometry::SurfacePoint,
) -> TangentSpaceDirs {
    let mut dirs = vertex_stage(matrices, point);
    if let Some(rays) = rays {
        dirs.shadow = rays.at(point);
    }
    dirs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{ShapeKind, Tube};

    fn project(view: &ShadowView, p: DVec3) -> DVec3 {
        let clip = view.world_to_clip * p.extend(1.0);
        clip.truncate() / clip.w
    }

    fn casting(kind: ShapeKind) -> Scene {
        let mut scene = Scene::with_shape(kind);
        scene.lights[0].shadow = true;
        scene
    }

    #[test]
    fn only_a_surface_that_can_hide_itself_is_shadowed() {
        assert!(!casts_shadows(&Scene::default()), "the seed's light casts no shadow");
        assert!(casts_shadows(&casting(ShapeKind::Tube)), "the tube's coils");
        assert!(!casts_shadows(&casting(ShapeKind::Sphere)), "convex");
        assert!(!casts_shadows(&casting(ShapeKind::Plane)), "flat");
        let mut off = casting(ShapeKind::Tube);
        off.quality.shadows = Shadows::Off;
        assert!(!casts_shadows(&off));
        let mut muted = casting(ShapeKind::Tube);
        muted.lights[0].muted = true;
        assert!(!casts_shadows(&muted), "no light shines");
        let mut two = casting(ShapeKind::Tube);
        two.lights.insert(0, crate::scene::Light::default());
        assert_eq!(shadowed_lights(&two)[..3], [false, true, false], "per light");
    }

    #[test]
    fn every_view_holds_the_whole_bounding_sphere() {
        let radius = 1.5;
        let on_sphere: Vec<DVec3> = (0..64)
            .map(|k| {
                let (a, b) = (f64::from(k) * 0.7, f64::from(k) * 1.3);
                DVec3::new(a.cos() * b.sin(), a.sin() * b.sin(), b.cos()) * radius
            })
            .collect();
        for light in [DVec4::new(1.0, 2.0, 0.5, 0.0), DVec4::new(4.0, -3.0, 2.0, 1.0)] {
            let views = shadow_views(light, radius, 1024);
            assert_eq!(views.len(), 1);
            for p in &on_sphere {
                let q = project(&views[0], *p);
                assert!(q.x.abs() <= 1.0 && q.y.abs() <= 1.0 && (0.0..=1.0).contains(&q.z), "{light} {p}: {q}");
            }
        }
        let inside = shadow_views(DVec4::new(0.3, 0.2, 0.1, 1.0), radius, 1024);
        assert_eq!(inside.len(), 6, "a point light inside the bounds: a cube");
        for p in &on_sphere {
            let seen = inside.iter().filter(|v| {
                let q = project(v, *p);
                q.x.abs() <= 1.0 && q.y.abs() <= 1.0 && (0.0..=1.0).contains(&q.z)
            });
            assert!(seen.count() >= 1, "{p} is on some face");
        }
    }

    #[test]
    fn a_ray_through_another_coil_is_blocked_and_one_off_the_surface_is_not() {
        let mut scene = Scene { shape: crate::scene::Shape::Tube(Tube::default()), ..Scene::default() };
        scene.lights[0].shadow = true;
        let occluders = Occluders::of(&scene).unwrap().expect("the tube casts shadows");
        let surface = geometry::Surface::new(&scene.shape);
        let at = |u: f64, v: f64| surface.eval(glam::DVec2::new(u, v));
        // The centre of the tube's cross-section half the curve away.
        let centre = (0..32).map(|k| at(0.5, f64::from(k) / 32.0).position).sum::<DVec3>() / 32.0;
        // The point at u = 0.1 that faces that centre most.
        let point = (0..64)
            .map(|k| at(0.1, f64::from(k) / 64.0))
            .max_by(|a, b| {
                let facing = |p: &geometry::SurfacePoint| p.normal.dot((centre - p.position).normalize());
                facing(a).total_cmp(&facing(b))
            })
            .expect("points");
        let (p, n) = (point.position, point.normal);
        assert!(n.dot(centre - p) > 0.0, "the point faces the other coil");
        let beyond = centre + (centre - p);
        assert_eq!(occluders.visibility(p, n, beyond.extend(1.0)), 0.0, "the other coil is in the way");
        assert_eq!(occluders.visibility(p, n, (centre - p).extend(0.0)), 0.0, "a sun that way too");
        assert_eq!(occluders.visibility(p, n, (p + n * 0.05).extend(1.0)), 1.0, "a light just off the surface");
        assert_eq!(occluders.visibility(p, n, (p - n).extend(1.0)), 1.0, "facing away: no ray is cast");
    }

    #[test]
    fn one_geometry_builds_its_occluders_once_and_another_its_own() {
        // A tube no other test draws, so no other test's scene comes between two asks.
        let tube = Tube { radius: 0.2345, ..Tube::default() };
        let mut scene = Scene { shape: crate::scene::Shape::Tube(tube), ..Scene::default() };
        scene.lights[0].shadow = true;
        let bvh = |scene: &Scene| Occluders::of(scene).unwrap().expect("the tube casts shadows").bvh;
        // Tests on other threads may build theirs between two asks: one quiet pair is enough.
        let reused = (0..5).any(|_| Arc::ptr_eq(&bvh(&scene), &bvh(&scene)));
        assert!(reused, "the same geometry asks again: the same BVH");
        let mut moved = scene.clone();
        moved.camera.yaw_deg += 40.0;
        moved.lights[0].color = Vec3::new(0.2, 0.9, 0.4);
        assert!((0..5).any(|_| Arc::ptr_eq(&bvh(&scene), &bvh(&moved))), "the camera and lights are not geometry");
        let mut scaled = scene.clone();
        scaled.model_scale = Vec3::new(1.0, 2.0, 1.0);
        assert!(!Arc::ptr_eq(&bvh(&scene), &bvh(&scaled)), "a scaled model is other geometry");
        let thicker = Scene { shape: crate::scene::Shape::Tube(Tube { radius: 0.3, ..tube }), ..scene.clone() };
        assert!(!Arc::ptr_eq(&bvh(&scene), &bvh(&thicker)), "another tube");
    }

    /// The shader's PCF (shaders/common.wgsl `shadow_lookup`) takes the nine
    /// bilinear comparisons at whole-texel offsets as four bilinear taps
    /// placed and weighted so each texel under the footprint gets the same
    /// weight: this is that placement along one axis, held to the nine's
    /// weights at every fraction.
    #[test]
    fn four_pcf_taps_weigh_the_texels_as_nine_do() {
        // Weights on texels base−1 .. base+2 of a bilinear tap at texel-space position x.
        let tap = |x: f64, base: f64| {
            let (cell, g) = (x.floor(), x - x.floor());
            let mut w = [0.0; 4];
            for (k, weight) in [(cell, 1.0 - g), (cell + 1.0, g)] {
                let slot = k - (base - 1.0);
                if (0.0..4.0).contains(&slot) {
                    w[slot as usize] += weight;
                }
            }
            w
        };
        for step in 0..=64 {
            let f = f64::from(step) / 64.0;
            let base = 7.0;
            let t = base + f; // the lookup's position between texel centres
            let mut nine = [0.0; 4];
            for k in [-1.0, 0.0, 1.0] {
                tap(t + k, base).iter().enumerate().for_each(|(i, w)| nine[i] += w / 3.0);
            }
            let (first, second) = (base - 1.0 + 1.0 / (2.0 - f), base + 1.0 + f / (1.0 + f));
            let mut four = [0.0; 4];
            for (x, weight) in [(first, 2.0 - f), (second, 1.0 + f)] {
                tap(x, base).iter().enumerate().for_each(|(i, w)| four[i] += w * weight / 3.0);
            }
            for i in 0..4 {
                assert!((nine[i] - four[i]).abs() < 1e-12, "f {f}: texel {i}: {nine:?} vs {four:?}");
            }
        }
    }
}
