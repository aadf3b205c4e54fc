//! The surfaces phongmix shades, with their parameters and tessellation.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::model::StoredModel;

/// The seed's tube: a disc of `radius` swept along a toroidal spiral.
///
/// Center curve `C(t) = ((a + b cos qt) cos pt, (a + b cos qt) sin pt, b sin qt)`, t ∈ [0, 2π).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tube {
    /// Turns around the Z axis.
    pub p: u32,
    /// Windings around the torus core.
    pub q: u32,
    /// Radius of the torus core circle.
    pub a: f32,
    /// Radius of the spiral around the core.
    pub b: f32,
    /// Radius of the swept disc.
    pub radius: f32,
    /// Segments along the curve (the seed's `TUBE_N`).
    pub segments_along: u32,
    /// Segments around the disc (the seed's `TUBE_M`).
    pub segments_around: u32,
    /// Which frame sweeps the disc along the curve.
    #[serde(default)]
    pub frame: TubeFrame,
}

impl Default for Tube {
    fn default() -> Self {
        Self {
            p: 2,
            q: 5,
            a: 1.0,
            b: 0.38,
            radius: 0.12,
            segments_along: 600,
            segments_around: 32,
            frame: TubeFrame::Auto,
        }
    }
}

/// The moving frame along the tube's center curve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum TubeFrame {
    /// The seed's Frenet frame (T, N, B): undefined where the curvature
    /// vanishes, and it spins half a turn across an inflection.
    Frenet,
    /// A rotation-minimizing frame (double reflection, Wang et al. 2008),
    /// twist-corrected so it closes on itself.
    RotationMinimizing,
    /// Frenet where it is well defined over the whole curve, else rotation-minimizing.
    #[default]
    Auto,
}

/// A latitude/longitude sphere centred at the origin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sphere {
    /// Sphere radius.
    pub radius: f32,
    /// Segments around the Z axis (longitude; texcoord s).
    pub segments_around: u32,
    /// Segments from pole to pole (latitude; texcoord t).
    pub segments_pole_to_pole: u32,
}

impl Default for Sphere {
    fn default() -> Self {
        Self { radius: 1.0, segments_around: 96, segments_pole_to_pole: 48 }
    }
}

/// A square in the z = 0 plane, centred at the origin, facing +Z.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plane {
    /// Edge length.
    pub size: f32,
    /// Segments along each edge.
    pub segments: u32,
}

impl Default for Plane {
    fn default() -> Self {
        Self { size: 2.0, segments: 16 }
    }
}

/// The content hash of an imported model (see `model::key_of`); 0 names none.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ModelKey(pub u64);

/// The imported model a shape shows, held by the shape itself (shared, not
/// copied): none until a file is loaded. Two are equal when they hold the
/// same content (the same key).
pub type ModelRef = super::AssetRef<StoredModel>;

impl super::Asset for StoredModel {
    type Key = ModelKey;
    const KIND: &'static str = "ModelRef";

    fn content_key(&self) -> ModelKey {
        self.key
    }

    fn asset_name(&self) -> &str {
        &self.data.name
    }
}

/// An imported triangle mesh (OBJ or glTF), held by the shape; the preset
/// stores the file's path beside the scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelShape {
    /// Where the file has no normals, faces meeting at more than this angle
    /// (degrees) get separate normals: 0 shades every face flat, 180 smooths all.
    pub crease_angle_deg: f32,
    /// Shade the other side: normals reversed (and the winding with them),
    /// for a model whose file has them facing inward.
    #[serde(default, skip_serializing_if = "is_false")]
    pub flip_normals: bool,
    /// The model (set when the file is loaded).
    #[serde(skip)]
    pub model: ModelRef,
    /// Radius of a sphere around the origin that holds the model (it is
    /// centred on import); 1 until the file is loaded.
    #[serde(skip, default = "unit_radius")]
    pub radius: f32,
}

impl ModelShape {
    /// The shape that shades `model`, with the default crease angle.
    pub fn of(model: &Arc<StoredModel>) -> Self {
        Self { model: ModelRef::new(Arc::clone(model)), radius: model.radius, ..Self::default() }
    }
}

/// The crease angle a new import uses, degrees (Blender's auto-smooth default).
pub const DEFAULT_CREASE_DEG: f32 = 30.0;

fn unit_radius() -> f32 {
    1.0
}

fn is_false(value: &bool) -> bool {
    !*value
}

impl Default for ModelShape {
    fn default() -> Self {
        Self { crease_angle_deg: DEFAULT_CREASE_DEG, flip_normals: false, model: ModelRef::default(), radius: 1.0 }
    }
}

/// The surface of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// The seed's toroidal-spiral tube.
    Tube(Tube),
    /// A sphere (poles are a hard case: ∂P/∂φ vanishes there).
    Sphere(Sphere),
    /// A flat square.
    Plane(Plane),
    /// The user's own model.
    Model(ModelShape),
}

/// The parameters each shape kind returns to when the user switches back to
/// it: switching tube → sphere → tube keeps p, q, N and M.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ShapeMemory {
    /// The tube's parameters.
    pub tube: Tube,
    /// The sphere's parameters.
    pub sphere: Sphere,
    /// The plane's parameters.
    pub plane: Plane,
    /// The model imported last, while the document has one (not saved
    /// here: a preset names its model file at its top level).
    #[serde(skip)]
    pub model: Option<ModelShape>,
}

impl ShapeMemory {
    /// Remembers `shape`'s parameters for its kind.
    pub fn keep(&mut self, shape: &Shape) {
        match shape {
            Shape::Tube(t) => self.tube = *t,
            Shape::Sphere(s) => self.sphere = *s,
            Shape::Plane(p) => self.plane = *p,
            Shape::Model(m) => self.model = Some(m.clone()),
        }
    }

    /// The shape of `kind` with the parameters it had last.
    pub fn recall(&self, kind: ShapeKind) -> Shape {
        match kind {
            ShapeKind::Tube => Shape::Tube(self.tube),
            ShapeKind::Sphere => Shape::Sphere(self.sphere),
            ShapeKind::Plane => Shape::Plane(self.plane),
            ShapeKind::Model => Shape::Model(self.model.clone().unwrap_or_default()),
        }
    }
}

/// Which kind of surface a `Shape` is, without its parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ShapeKind {
    /// See [`Tube`].
    Tube,
    /// See [`Sphere`].
    Sphere,
    /// See [`Plane`].
    Plane,
    /// See [`ModelShape`].
    Model,
}

impl ShapeKind {
    /// The parametric kinds (a scene can start from any of them), in menu order.
    pub const ALL: [ShapeKind; 3] = [ShapeKind::Tube, ShapeKind::Sphere, ShapeKind::Plane];

    /// Capitalized name, for menus and panels.
    pub fn label(self) -> &'static str {
        match self {
            ShapeKind::Tube => "Tube",
            ShapeKind::Sphere => "Sphere",
            ShapeKind::Plane => "Plane",
            ShapeKind::Model => "Model",
        }
    }

    /// Lower-case name, as used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Tube => "tube",
            ShapeKind::Sphere => "sphere",
            ShapeKind::Plane => "plane",
            ShapeKind::Model => "model",
        }
    }
}

impl Shape {
    /// The default parameters of a shape kind.
    pub fn default_of(kind: ShapeKind) -> Self {
        match kind {
            ShapeKind::Tube => Shape::Tube(Tube::default()),
            ShapeKind::Sphere => Shape::Sphere(Sphere::default()),
            ShapeKind::Plane => Shape::Plane(Plane::default()),
            ShapeKind::Model => Shape::Model(ModelShape::default()),
        }
    }

    /// The radius of a sphere around the origin that contains the surface
    /// (before the model scale): the tube's curve reaches at most a + b from
    /// the origin, plus the tube's radius; the plane's half-diagonal.
    pub fn bounding_radius(&self) -> f32 {
        match self {
            Shape::Tube(t) => t.a + t.b + t.radius,
            Shape::Sphere(s) => s.radius,
            Shape::Plane(p) => p.size * std::f32::consts::FRAC_1_SQRT_2,
            Shape::Model(m) => m.radius,
        }
    }

    /// Which texture axes (u, v) close on themselves: the tube in both (its
    /// seams at u = 0/1 and v = 0/1 join), the sphere around its axis only,
    /// the plane and an imported model in neither. The paint layer wraps a periodic axis and clamps
    /// the others, on the GPU and in the reference alike.
    pub fn periodic(&self) -> (bool, bool) {
        match self {
            Shape::Tube(_) => (true, true),
            Shape::Sphere(_) => (true, false),
            Shape::Plane(_) | Shape::Model(_) => (false, false),
        }
    }

    /// The kind of this shape.
    pub fn kind(&self) -> ShapeKind {
        match self {
            Shape::Tube(_) => ShapeKind::Tube,
            Shape::Sphere(_) => ShapeKind::Sphere,
            Shape::Plane(_) => ShapeKind::Plane,
            Shape::Model(_) => ShapeKind::Model,
        }
    }

    /// Grid resolution `(N, M)`: the mesh has (N + 1) × (M + 1) vertices.
    /// An imported model has no grid: (0, 0).
    pub fn resolution(&self) -> (u32, u32) {
        match self {
            Shape::Tube(t) => (t.segments_along, t.segments_around),
            Shape::Sphere(s) => (s.segments_around, s.segments_pole_to_pole),
            Shape::Plane(p) => (p.segments, p.segments),
            Shape::Model(_) => (0, 0),
        }
    }

    /// True for a shape with an exact parametric surface and a grid (not an imported model).
    pub fn is_parametric(&self) -> bool {
        !matches!(self, Shape::Model(_))
    }

    /// The same shape with another grid resolution `(N, M)` (a plane takes
    /// `N`; an imported model keeps its triangles).
    pub fn with_resolution(mut self, n: u32, m: u32) -> Self {
        match &mut self {
            Shape::Tube(t) => {
                t.segments_along = n;
                t.segments_around = m;
            }
            Shape::Sphere(s) => {
                s.segments_around = n;
                s.segments_pole_to_pole = m;
            }
            Shape::Plane(p) => p.segments = n,
            Shape::Model(_) => {}
        }
        self
    }
}
