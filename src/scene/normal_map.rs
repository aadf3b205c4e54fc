//! A material's normal map as the scene holds it: which image (shared, not
//! copied; equal when the pixels are), how its green channel reads, and how
//! strongly it bends the normal. The pixels are `mask::NormalMap`; the
//! preset names their file beside the scene (`normal_maps`).

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::mask::NormalMap;

/// Which way a normal map's green channel points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum GreenConvention {
    /// Green is +Y, up the image (OpenGL, Blender, glTF).
    #[default]
    OpenGl,
    /// Green is +Y down the image (DirectX, Unreal, 3ds Max).
    DirectX,
}

impl GreenConvention {
    /// Both conventions, in the order the panel offers them.
    pub const ALL: [GreenConvention; 2] = [GreenConvention::OpenGl, GreenConvention::DirectX];

    /// The factor on the decoded green channel that makes it point up the image.
    pub fn sign(self) -> f64 {
        match self {
            GreenConvention::OpenGl => 1.0,
            GreenConvention::DirectX => -1.0,
        }
    }

    /// Its name in the panel.
    pub fn label(self) -> &'static str {
        match self {
            GreenConvention::OpenGl => "OpenGL (Y+)",
            GreenConvention::DirectX => "DirectX (Y−)",
        }
    }
}

/// The normal map a material shows, if any: none until a file is loaded.
pub type NormalMapRef = super::AssetRef<NormalMap>;

impl super::Asset for NormalMap {
    type Key = u64;
    const KIND: &'static str = "NormalMapRef";

    fn content_key(&self) -> u64 {
        self.key()
    }

    fn asset_name(&self) -> &str {
        self.name()
    }
}

/// A material's normal map and how it reads it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalMapping {
    /// The map (set when its file is loaded; the preset names the file).
    #[serde(skip)]
    pub image: NormalMapRef,
    /// Which way its green channel points.
    #[serde(default)]
    pub green: GreenConvention,
    /// How far it bends the normal: its tangential part (red, green) times
    /// this before normalizing; 0 is flat, 1 the map as painted.
    #[serde(default = "unit_strength")]
    pub strength: f32,
}

fn unit_strength() -> f32 {
    1.0
}

impl Default for NormalMapping {
    fn default() -> Self {
        Self { image: NormalMapRef::default(), green: GreenConvention::default(), strength: unit_strength() }
    }
}

impl NormalMapping {
    /// Whether its settings (green, strength) are the defaults, whatever
    /// the image.
    pub fn has_default_settings(&self) -> bool {
        self.green == GreenConvention::default() && self.strength == unit_strength()
    }

    /// The map, if one is loaded.
    pub fn map(&self) -> Option<&Arc<NormalMap>> {
        self.image.get()
    }
}
