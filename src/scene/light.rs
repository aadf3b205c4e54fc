//! The scene's lights: one to [`MAX_LIGHTS`] point or directional lights,
//! each with a colour, an intensity and the frame it moves with. The seed's
//! one point light (`light0Position`, `light0Color`) is the default list.

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Most lights a scene may hold (the shaders' light array has this length).
pub const MAX_LIGHTS: usize = 8;

/// In which frame a light's position is given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LightSpace {
    /// Fixed relative to the eye, as in the seed (`light0Position` in view coordinates).
    #[default]
    View,
    /// Fixed in the world: it stays put while the camera orbits.
    World,
}

/// How a light reaches the surface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LightKind {
    /// A point at `position` (the seed's light): its direction changes over the surface.
    #[default]
    Point,
    /// A light infinitely far away in the direction of `position` from the
    /// origin of its frame (a sun): the same direction everywhere.
    Directional,
}

fn unit_intensity() -> f32 {
    1.0
}

fn is_false(value: &bool) -> bool {
    !*value
}

/// One light of the scene (the seed's light by default: a white point
/// light that casts no shadow).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// Point or directional (absent in files before format 8: a point).
    #[serde(default)]
    pub kind: LightKind,
    /// Where a point light is (`light0Position`), or the direction a
    /// directional light comes from, in the frame given by `space`.
    pub position: Vec3,
    /// Light colour (`light0Color`).
    pub color: Vec3,
    /// Factor on `color` (absent before format 8: 1).
    #[serde(default = "unit_intensity")]
    pub intensity: f32,
    /// Whether `position` is in view or world coordinates.
    pub space: LightSpace,
    /// Casts shadows where the surface can hide part of itself from it
    /// (absent: no; the seed's light casts none).
    #[serde(default, skip_serializing_if = "is_false")]
    pub shadow: bool,
    /// Switched off for now (kept in the scene and the file).
    #[serde(default, skip_serializing_if = "is_false")]
    pub muted: bool,
    /// While any light is soloed, only the soloed lights shine.
    #[serde(default, skip_serializing_if = "is_false")]
    pub solo: bool,
}

impl Default for Light {
    /// The seed's light: white, at (2, 3, 2) in view coordinates.
    fn default() -> Self {
        Self {
            kind: LightKind::Point,
            position: Vec3::new(2.0, 3.0, 2.0),
            color: Vec3::ONE,
            intensity: 1.0,
            space: LightSpace::View,
            shadow: false,
            muted: false,
            solo: false,
        }
    }
}

impl Light {
    /// What the light adds per unit of reflectance: colour × intensity.
    pub fn radiance(&self) -> Vec3 {
        self.color * self.intensity
    }

    /// The light in world coordinates: its position (w = 1) or the direction
    /// toward it (w = 0); `view_to_world` is the camera's inverse view
    /// (used only for a light that moves with the camera, so a light fixed
    /// in the world is exactly where it was set, however the camera moves).
    pub fn in_world(&self, view_to_world: &glam::DMat4) -> glam::DVec4 {
        let p = self.position.as_dvec3();
        match (self.kind, self.space) {
            (LightKind::Point, LightSpace::World) => p.extend(1.0),
            (LightKind::Directional, LightSpace::World) => p.extend(0.0),
            (LightKind::Point, LightSpace::View) => view_to_world.transform_point3(p).extend(1.0),
            (LightKind::Directional, LightSpace::View) => view_to_world.transform_vector3(p).extend(0.0),
        }
    }
}

/// The lights that shine in `lights`: the soloed ones while any is soloed,
/// else every light that is not muted; a light of zero radiance adds
/// nothing and is left out. Order is kept. Every renderer lights with
/// exactly these (the GPU's light loop runs this many times).
pub fn shining(lights: &[Light]) -> impl Iterator<Item = &Light> {
    let any_solo = lights.iter().any(|l| l.solo);
    lights.iter().filter(move |l| (if any_solo { l.solo } else { !l.muted }) && l.radiance() != Vec3::ZERO)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solo_wins_over_mute_and_order_is_kept() {
        let mut lights = [Light::default(); 3];
        lights[1].muted = true;
        assert_eq!(shining(&lights).count(), 2);
        lights[1].solo = true;
        lights[2].solo = true;
        let lit: Vec<_> = shining(&lights).map(std::ptr::from_ref).collect();
        assert_eq!(lit, vec![std::ptr::from_ref(&lights[1]), std::ptr::from_ref(&lights[2])]);
        lights[2].intensity = 0.0;
        assert_eq!(shining(&lights).count(), 1, "a dark light adds nothing");
    }
}
