//! The document a user edits: shape, two materials, lights, texture transform,
//! camera, shading mode and quality. Pure data: no GPU, no UI.
//!
//! Conventions (matrices, camera, texture transform): `docs/ARCHITECTURE.md` §3.

mod asset_ref;
pub mod camera;
pub mod field_docs;
pub mod field_table;
pub mod fields;
mod light;
mod matrices;
mod normal_map;
mod shape;
mod validate;

pub use asset_ref::{Asset, AssetRef};
pub use camera::Camera;
pub use field_table::{MAX_SEGMENTS, MAX_TARGET_PX, MIN_TARGET_PX};
pub use light::{Light, LightKind, LightSpace, MAX_LIGHTS, shining};
pub use matrices::{SceneMatrices, normal_matrix, texture_matrix};
pub use normal_map::{GreenConvention, NormalMapRef, NormalMapping};
pub use shape::{
    DEFAULT_CREASE_DEG, ModelKey, ModelRef, ModelShape, Plane, Shape, ShapeKind, ShapeMemory, Sphere, Tube, TubeFrame,
};
pub use validate::{FieldProblem, InvalidScene};

use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// The color behind the surface, in every renderer (linear, non-sRGB).
pub const BACKGROUND: Vec3 = Vec3::new(0.055, 0.06, 0.07);

/// One Phong material set, as in the seed's fragment shader uniforms, and
/// its normal map.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Reflectance of the ambient light (`materialAmbient`).
    pub ambient: Vec3,
    /// Diffuse reflectance (`materialDiffuse`).
    pub diffuse: Vec3,
    /// Specular reflectance (`materialSpecular`).
    pub specular: Vec3,
    /// Phong exponent `n` (`materialShininess`); 0 allowed.
    pub shininess: f32,
    /// The tangent-space normal map that bends its normal, if any.
    #[serde(default)]
    pub normal_map: NormalMapping,
}

impl Material {
    /// The seed's shiny blue "background" material (material 0, β = 0).
    pub fn glossy_blue() -> Self {
        Self {
            ambient: Vec3::new(0.10, 0.16, 0.55),
            diffuse: Vec3::new(0.10, 0.20, 0.75),
            specular: Vec3::new(0.90, 0.90, 0.90),
            shininess: 90.0,
            normal_map: NormalMapping::default(),
        }
    }

    /// The seed's duller red "pattern" material (material 1, β = 1).
    pub fn dull_red() -> Self {
        Self {
            ambient: Vec3::new(0.55, 0.08, 0.06),
            diffuse: Vec3::new(0.75, 0.12, 0.08),
            specular: Vec3::new(0.25, 0.22, 0.20),
            shininess: 6.0,
            normal_map: NormalMapping::default(),
        }
    }
}

/// The seed's `TextureMatrix`: tiling, rotation and offset of the blend mask.
///
/// Applied to the surface texcoords as `offset + R(rotation) · (scale ⊙ uv)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureTransform {
    /// Number of mask copies along s and t (the seed scales by 38 × 2).
    pub scale: Vec2,
    /// Translation of the mask in tile units.
    pub offset: Vec2,
    /// Rotation of the mask in degrees, counter-clockwise.
    pub rotation_deg: f32,
}

impl Default for TextureTransform {
    fn default() -> Self {
        Self::tiled(38.0, 2.0)
    }
}

impl TextureTransform {
    /// A plain tiling `s × t` with no offset or rotation.
    pub fn tiled(s: f32, t: f32) -> Self {
        Self { scale: Vec2::new(s, t), offset: Vec2::ZERO, rotation_deg: 0.0 }
    }
}

/// How a fragment's color is computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ShadingMode {
    /// The seed's per-fragment Phong with two materials blended by β (sections 3–4).
    #[default]
    TwoMaterialPhong,
    /// The seed's section 2 test: Phong lighting of material 0 per vertex,
    /// multiplied per fragment by the mask texel.
    Modulated,
    /// Shows β itself as grey, to see where each material goes.
    BlendMask,
}

/// How the blend mask is filtered when sampled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum MaskFilter {
    /// Nearest texel.
    Nearest,
    /// Bilinear between the four nearest texels.
    #[default]
    Bilinear,
    /// Bilinear within and linear between mip levels (the mask gets a mip chain).
    Trilinear,
    /// Trilinear with up to 16× anisotropic filtering.
    Anisotropic16,
    /// Chosen per view from the mask texels per pixel on screen (see
    /// `geometry::auto`): bilinear where the mask is magnified, trilinear or
    /// anisotropic where it is minified. Never reaches a sampler: the
    /// renderer resolves it to one of [`MaskFilter::ALL`] first.
    Auto,
}

impl MaskFilter {
    /// All fixed filters, cheapest first ([`MaskFilter::Auto`] picks one of them).
    pub const ALL: [MaskFilter; 4] =
        [MaskFilter::Nearest, MaskFilter::Bilinear, MaskFilter::Trilinear, MaskFilter::Anisotropic16];

    /// Whether the mask needs a mip chain for this filter (Auto may pick one that does).
    pub fn uses_mipmaps(self) -> bool {
        matches!(self, MaskFilter::Trilinear | MaskFilter::Anisotropic16 | MaskFilter::Auto)
    }

    /// Short name, for panels and reports.
    pub fn label(self) -> &'static str {
        match self {
            MaskFilter::Nearest => "nearest",
            MaskFilter::Bilinear => "bilinear",
            MaskFilter::Trilinear => "trilinear",
            MaskFilter::Anisotropic16 => "anisotropic 16×",
            MaskFilter::Auto => "auto",
        }
    }
}

/// Where the lighting is evaluated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Lighting {
    /// Per fragment, in tangent space (the seed's sections 3–4).
    #[default]
    PerFragment,
    /// Per vertex for both materials, mixed per fragment by β (the seed's
    /// section 2 idea, extended to two materials; Gouraud).
    PerVertex,
    /// Per fragment, with the tangent frame itself interpolated and the
    /// light and view directions projected on it per fragment (the seed
    /// projects them per vertex and interpolates the directions): what the
    /// f64 reference does on a model's triangles, so it converges there too.
    PerFragmentFrame,
}

impl Lighting {
    /// Whether the lighting runs per fragment (either frame).
    pub fn per_fragment(self) -> bool {
        self != Lighting::PerVertex
    }
}

/// Arithmetic precision of the fragment lighting.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Precision {
    /// 32-bit floats.
    #[default]
    F32,
    /// 16-bit floats where the adapter has `shader-f16` (else it falls back to f32).
    F16,
}

/// How the grid shapes' resolution N × M is chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Tessellation {
    /// The shape's own segment counts, as set.
    #[default]
    Fixed,
    /// Per view: the coarsest grid whose geometric error, projected to the
    /// screen, stays under `target_px` pixels (see `geometry::auto`).
    Auto {
        /// The largest allowed deviation of mesh from surface, in pixels.
        target_px: f32,
    },
}

impl Tessellation {
    /// The default Auto target: half a pixel.
    pub const DEFAULT_TARGET_PX: f32 = 0.5;

    /// Auto with the default target.
    pub fn auto() -> Self {
        Tessellation::Auto { target_px: Self::DEFAULT_TARGET_PX }
    }

    /// The Auto target in pixels, None for Fixed.
    pub fn target_px(self) -> Option<f32> {
        match self {
            Tessellation::Fixed => None,
            Tessellation::Auto { target_px } => Some(target_px),
        }
    }
}

/// How shadow maps are filtered (percentage-closer filtering).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ShadowFilter {
    /// One bilinear depth comparison (2 × 2 texels): sharp, stair-stepped edges.
    Bilinear,
    /// 3 × 3 bilinear comparisons (taken as four weighted taps): smooth edges, four times the lookups.
    #[default]
    Pcf,
}

/// How shadows are drawn where a scene casts them (see `shading::shadows`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Shadows {
    /// No shadows: every light reaches every surface that faces it.
    Off,
    /// A depth map rendered from each light that can cast a shadow.
    Map {
        /// Texels along each side of a light's map.
        resolution: u32,
        /// How the map is filtered.
        filter: ShadowFilter,
    },
}

impl Default for Shadows {
    fn default() -> Self {
        Shadows::Map { resolution: Self::DEFAULT_RESOLUTION, filter: ShadowFilter::Pcf }
    }
}

impl Shadows {
    /// The default map size.
    pub const DEFAULT_RESOLUTION: u32 = 1024;
    /// The map sizes offered.
    pub const RESOLUTIONS: [u32; 4] = [512, 1024, 2048, 4096];
}

/// Quality choices that trade accuracy for time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quality {
    /// Mask filtering.
    pub mask_filter: MaskFilter,
    /// Multisample count of the color target: 1 or 4.
    pub msaa: u32,
    /// Per-fragment or per-vertex lighting (two-material Phong only).
    #[serde(default)]
    pub lighting: Lighting,
    /// f32 or f16 fragment lighting (per-fragment two-material Phong only).
    #[serde(default)]
    pub precision: Precision,
    /// The grid resolution as set, or chosen per view (format 6; absent: Fixed).
    #[serde(default)]
    pub tessellation: Tessellation,
    /// Shadow maps (format 8; absent: the default 2048² PCF maps).
    #[serde(default)]
    pub shadows: Shadows,
}

impl Default for Quality {
    fn default() -> Self {
        Self {
            mask_filter: MaskFilter::Bilinear,
            msaa: 1,
            lighting: Lighting::PerFragment,
            precision: Precision::F32,
            tessellation: Tessellation::Fixed,
            shadows: Shadows::default(),
        }
    }
}

/// Everything that defines one rendered image, except the blend mask pixels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The surface and its tessellation.
    pub shape: Shape,
    /// The parameters of each shape kind, restored when switching back to it.
    #[serde(default)]
    pub shape_memory: ShapeMemory,
    /// Material 0 (β = 0) and material 1 (β = 1).
    pub materials: [Material; 2],
    /// The lights, 1 to [`MAX_LIGHTS`] (the seed's one point light by default).
    pub lights: Vec<Light>,
    /// The ambient light color (`ambientLight`).
    pub ambient_light: Vec3,
    /// The texture matrix applied to the surface texcoords.
    pub texture_transform: TextureTransform,
    /// Per-axis scale of the model matrix (1 = unscaled).
    pub model_scale: Vec3,
    /// The orbit camera.
    pub camera: Camera,
    /// Which shading the fragments get.
    pub shading: ShadingMode,
    /// Filtering and antialiasing.
    pub quality: Quality,
    /// What the preset is for, in the user's words (shown in the preset
    /// browser; stored at the preset file's top level, not in `scene`).
    #[serde(skip)]
    pub description: String,
}

impl Default for Scene {
    /// The seed's look: a tube tiled 38 × 2, glossy blue background, duller red pattern.
    fn default() -> Self {
        Self {
            shape: Shape::Tube(Tube::default()),
            shape_memory: ShapeMemory::default(),
            materials: [Material::glossy_blue(), Material::dull_red()],
            lights: vec![Light::default()],
            ambient_light: Vec3::splat(0.25),
            texture_transform: TextureTransform::default(),
            model_scale: Vec3::ONE,
            camera: Camera::default(),
            shading: ShadingMode::default(),
            quality: Quality::default(),
            description: String::new(),
        }
    }
}

impl Scene {
    /// The default scene on the given shape, with that shape's usual tiling and framing.
    pub fn with_shape(kind: ShapeKind) -> Self {
        let texture_transform = match kind {
            ShapeKind::Tube => TextureTransform::default(),
            ShapeKind::Sphere => TextureTransform::tiled(6.0, 3.0),
            ShapeKind::Plane | ShapeKind::Model => TextureTransform::tiled(3.0, 3.0),
        };
        Self { shape: Shape::default_of(kind), texture_transform, camera: Camera::framing(kind), ..Self::default() }
    }

    /// The lights that shine now (see [`shining`]).
    pub fn shining_lights(&self) -> impl Iterator<Item = &Light> {
        shining(&self.lights)
    }

    /// The radius of a sphere around the origin that contains the scaled surface.
    pub fn bounding_radius(&self) -> f32 {
        self.shape.bounding_radius() * self.model_scale.abs().max_element().max(1e-6)
    }

    /// The camera of [`Camera::framing`] for this shape, at the distance that
    /// shows the whole surface in a view of `aspect` (width / height).
    pub fn framed_camera(&self, aspect: f32) -> Camera {
        Camera::framed(self.shape.kind(), self.bounding_radius(), aspect)
    }

    /// This scene with `quality` and, for a grid shape, the resolution
    /// `(N, M)` (a given resolution makes the tessellation Fixed; an
    /// imported model keeps its triangles): a ladder level or a saved
    /// quality configuration applied.
    pub fn with_quality(&self, quality: Quality, resolution: Option<(u32, u32)>) -> Scene {
        let mut s = self.clone();
        s.quality = quality;
        if let Some((n, m)) = resolution {
            s.shape = s.shape.with_resolution(n, m);
            s.quality.tessellation = Tessellation::Fixed;
        }
        s
    }

    /// Switches the surface to `kind`, keeping the current shape's parameters
    /// and restoring the ones `kind` had (a no-op for the current kind).
    pub fn switch_shape(&mut self, kind: ShapeKind) {
        if self.shape.kind() != kind {
            self.shape_memory.keep(&self.shape);
            self.shape = self.shape_memory.recall(kind);
        }
    }
}
