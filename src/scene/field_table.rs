//! The field table itself: each editable number of a scene, declared once.
//! Order is the panel's and validation's order.

use super::camera::MAX_PITCH_DEG;
use super::fields::{FieldInfo as F, FieldSpec, Slot, Widget};
use super::{Light, Material, ModelShape, NormalMapping, Plane, Scene, Sphere, Tube};

/// Largest segment count along any grid direction.
pub const MAX_SEGMENTS: u32 = 1 << 16;
/// Largest segment count the editor's panel offers along a direction.
pub const MAX_PANEL_SEGMENTS: u32 = 8192;
/// Largest shininess exponent accepted.
pub const MAX_SHININESS: f32 = 1.0e4;
/// Largest color or reflectance component accepted (HDR values allowed).
pub const MAX_COLOR: f32 = 1.0e3;
/// Smallest Auto tessellation target, pixels (finer asks for more than any mesh limit gives).
pub const MIN_TARGET_PX: f32 = 0.05;
/// Largest Auto tessellation target, pixels.
pub const MAX_TARGET_PX: f32 = 50.0;

/// One table row: the owner type, the slot kind, the member path, its info.
macro_rules! field {
    ($owner:ty, $kind:ident, $($member:ident).+ => $info:expr) => {
        FieldSpec::<$owner> { info: $info, slot: |o: &mut $owner| Slot::$kind(&mut o.$($member).+) }
    };
}

const fn color(path: &'static str, name: &'static str, label: &'static str, help: &'static str) -> F {
    F::new(path, name, label, help).range(0.0, MAX_COLOR).offered(0.0, 10.0).step(0.005).widget(Widget::Color)
}

const fn segments(path: &'static str, name: &'static str, label: &'static str, help: &'static str) -> F {
    F::new(path, name, label, help)
        .range(3.0, MAX_SEGMENTS as f32)
        .offered(3.0, MAX_PANEL_SEGMENTS as f32)
        .step(1.0)
        .widget(Widget::Resolution)
}

const fn length(path: &'static str, name: &'static str, label: &'static str, help: &'static str) -> F {
    F::new(path, name, label, help).positive(super::fields::MAX_MAGNITUDE).offered(0.001, 100.0)
}

/// A material's fields (accessible names follow "Material N").
pub const MATERIAL: &[FieldSpec<Material>] = &[
    field!(Material, Vec3, ambient => color("ambient", "ambient", "Ambient",
        "Colour reflected from the ambient light (materialAmbient)")),
    field!(Material, Vec3, diffuse => color("diffuse", "diffuse", "Diffuse",
        "Colour reflected evenly in all directions (materialDiffuse)")),
    field!(Material, Vec3, specular => color("specular", "specular", "Specular",
        "Colour of the highlight (materialSpecular)")),
    field!(Material, Number, shininess => F::new("shininess", "shininess", "Shininess",
        "How tight the highlight is (materialShininess, the Phong exponent): higher is smaller and sharper")
        .range(0.0, MAX_SHININESS).widget(Widget::LogSlider)),
];

/// Largest normal-map strength accepted.
pub const MAX_NORMAL_STRENGTH: f32 = 16.0;

/// A material's normal-map settings (walked as `materials[i].normal_map`).
pub const NORMAL_MAP: &[FieldSpec<NormalMapping>] =
    &[field!(NormalMapping, Number, strength => F::new("strength", "normal strength", "Strength",
        "How far the normal map bends the normal: 0 is flat, 1 the map as painted, more exaggerates it")
        .range(0.0, MAX_NORMAL_STRENGTH).offered(0.0, 4.0).step(0.01))];

/// The tube's fields.
pub const TUBE: &[FieldSpec<Tube>] = &[
    field!(Tube, Count, p => F::new("p", "Tube p", "Turns (p)",
        "How many times the curve goes around the torus's axis").range(0.0, 64.0).step(1.0)),
    field!(Tube, Count, q => F::new("q", "Tube q", "Windings (q)",
        "How many times the curve winds around the torus's core").range(0.0, 64.0).step(1.0)),
    field!(Tube, Number, a => F::new("a", "Tube a", "Core radius (a)",
        "Distance from the centre to the torus's core circle").range(0.0, super::fields::MAX_MAGNITUDE)
        .offered(0.0, 100.0)),
    field!(Tube, Number, b => F::new("b", "Tube b", "Spiral radius (b)",
        "Distance of the curve from the core circle").range(0.0, super::fields::MAX_MAGNITUDE).offered(0.0, 100.0)),
    field!(Tube, Number, radius => length("radius", "Tube radius", "Radius",
        "Radius of the disc swept along the curve").step(0.005)),
    field!(Tube, Count, segments_along => segments("segments_along", "Segments along", "Segments along (N)",
        "Mesh resolution along the curve")),
    field!(Tube, Count, segments_around => segments("segments_around", "Segments around", "Segments around (M)",
        "Mesh resolution around the tube")),
];

/// The sphere's fields.
pub const SPHERE: &[FieldSpec<Sphere>] = &[
    field!(Sphere, Number, radius => length("radius", "Sphere radius", "Radius", "The sphere's radius")),
    field!(Sphere, Count, segments_around => segments("segments_around", "Segments around", "Segments around (N)",
        "Mesh resolution around the axis")),
    field!(Sphere, Count, segments_pole_to_pole => segments("segments_pole_to_pole", "Segments pole to pole",
        "Segments pole to pole (M)", "Mesh resolution from pole to pole")),
];

/// The plane's fields.
pub const PLANE: &[FieldSpec<Plane>] = &[
    field!(Plane, Number, size => length("size", "Plane size", "Size", "Edge length of the square")),
    field!(Plane, Count, segments => segments("segments", "Plane segments", "Segments",
        "Mesh resolution along each edge")),
];

/// An imported model's fields.
pub const MODEL: &[FieldSpec<ModelShape>] = &[field!(ModelShape, Number, crease_angle_deg =>
    F::new("crease_angle_deg", "Crease angle", "Crease angle (°)",
        "The file has no normals: faces that meet at more than this angle are shaded apart (0 flat, 180 smooth)")
        .range(0.0, 180.0).step(0.5).unit("°"))];

/// The Auto tessellation target (present while Auto is on).
pub const AUTO_TARGET: FieldSpec<f32> = FieldSpec {
    info: F::new(
        "target_px",
        "Auto tessellation target",
        "Target",
        "The largest deviation between mesh and exact surface Auto allows, in pixels",
    )
    .range(MIN_TARGET_PX, MAX_TARGET_PX)
    .unit(" px")
    .widget(Widget::LogSlider),
    slot: |target: &mut f32| Slot::Number(target),
};

/// The fields under `quality.tessellation.Auto`.
pub const AUTO: &[FieldSpec<f32>] = &[AUTO_TARGET];

/// A shadow map's size (present while shadows are on).
pub const SHADOW_RESOLUTION: FieldSpec<u32> = FieldSpec {
    info: F::new(
        "resolution",
        "Shadow map size",
        "Shadow map",
        "Texels along each side of a light's shadow map: larger is sharper and more exact, and slower",
    )
    .range(512.0, 4096.0)
    .choices(&super::Shadows::RESOLUTIONS)
    .unit(" px")
    .step(1.0),
    slot: |resolution: &mut u32| Slot::Count(resolution),
};

/// The fields under `quality.shadows.Map`.
pub const SHADOW_MAP: &[FieldSpec<u32>] = &[SHADOW_RESOLUTION];

/// Where a light is (or, for a directional light, where it comes from).
pub const LIGHT_POSITION: FieldSpec<Light> = field!(Light, Vec3, position => F::new("position", "position", "Position",
        "Where the point light is (light0Position), or the direction a directional light comes from, in the frame chosen below")
        .offered(-1.0e4, 1.0e4).step(0.05));
/// A light's colour.
pub const LIGHT_COLOR: FieldSpec<Light> = field!(Light, Vec3, color => color("color", "colour", "Colour",
        "Colour of the light (light0Color)"));
/// A light's intensity.
pub const LIGHT_INTENSITY: FieldSpec<Light> = field!(Light, Number, intensity => F::new("intensity", "intensity", "Intensity",
        "Factor on the colour: 0 is dark, 1 the colour as it is").range(0.0, MAX_COLOR).offered(0.0, 10.0).step(0.01));
/// A light's fields (accessible names follow "Light N").
pub const LIGHT: &[FieldSpec<Light>] = &[LIGHT_POSITION, LIGHT_COLOR, LIGHT_INTENSITY];
/// The ambient light's colour.
pub const AMBIENT_LIGHT: FieldSpec<Scene> = field!(Scene, Vec3, ambient_light => color("ambient_light", "Ambient light", "Ambient",
        "Colour of the light that reaches everywhere (ambientLight)"));
/// Tiling along s.
pub const TILING_S: FieldSpec<Scene> = field!(Scene, Number, texture_transform.scale.x => F::new("texture_transform.scale.x", "Tiling s",
        "Repeats along (s)", "How many times the mask repeats along the surface (the texture matrix's s scale)")
        .step(0.1));
/// Tiling around t.
pub const TILING_T: FieldSpec<Scene> = field!(Scene, Number, texture_transform.scale.y => F::new("texture_transform.scale.y", "Tiling t",
        "Repeats around (t)", "How many times the mask repeats around the surface (t scale)").step(0.05));
/// Offset along s.
pub const OFFSET_S: FieldSpec<Scene> = field!(Scene, Number, texture_transform.offset.x => F::new("texture_transform.offset.x", "Offset s",
        "Shift along (s)", "Shifts the mask along the surface, in repeats"));
/// Offset around t.
pub const OFFSET_T: FieldSpec<Scene> = field!(Scene, Number, texture_transform.offset.y => F::new("texture_transform.offset.y", "Offset t",
        "Shift around (t)", "Shifts the mask around the surface, in repeats"));
/// Rotation of the texture matrix.
pub const ROTATION: FieldSpec<Scene> = field!(Scene, Number, texture_transform.rotation_deg => F::new("texture_transform.rotation_deg", "Rotation",
        "Rotation", "Turns the mask on the surface").offered(-180.0, 180.0).unit("°").widget(Widget::Slider));
/// The model matrix's scale.
pub const MODEL_SCALE: FieldSpec<Scene> = field!(Scene, Vec3, model_scale => F::new("model_scale", "Model scale", "Model scale",
        "Stretches the model along x, y, z (the model matrix; 1 = as built, units of the scene)")
        .offered(-1.0e4, 1.0e4));
/// The orbit camera's target.
pub const CAMERA_TARGET: FieldSpec<Scene> = field!(Scene, Vec3, camera.target => F::new("camera.target", "Camera target", "Target",
        "The point the camera looks at and orbits around").in_viewport());
/// The orbit camera's yaw.
pub const CAMERA_YAW: FieldSpec<Scene> = field!(Scene, Number, camera.yaw_deg => F::new("camera.yaw_deg", "Camera yaw", "Yaw",
        "Rotation of the orbit around the world Z axis").unit("°").step(0.5).in_viewport());
/// The orbit camera's pitch.
pub const CAMERA_PITCH: FieldSpec<Scene> = field!(Scene, Number, camera.pitch_deg => F::new("camera.pitch_deg", "Camera pitch", "Pitch",
        "Elevation of the eye above the XY plane").range(-MAX_PITCH_DEG, MAX_PITCH_DEG).unit("°").step(0.5).in_viewport());
/// The orbit camera's distance.
pub const CAMERA_DISTANCE: FieldSpec<Scene> = field!(Scene, Number, camera.distance => F::new("camera.distance", "Camera distance", "Distance",
        "Distance from the eye to the target").positive(super::fields::MAX_MAGNITUDE).in_viewport());
/// The vertical field of view.
pub const FIELD_OF_VIEW: FieldSpec<Scene> = field!(Scene, Number, camera.fov_y_deg => F::new("camera.fov_y_deg", "Field of view", "Field of view (°)",
        "Vertical angle the camera sees: small is a telephoto, large a wide angle")
        .range(1.0, 170.0).offered(5.0, 120.0).unit("°").step(0.2));
/// Multisampling.
pub const MSAA: FieldSpec<Scene> = field!(Scene, Count, quality.msaa => F::new("quality.msaa", "Antialiasing", "Antialiasing",
        "Multisampling: 4× smooths edges at some cost").range(1.0, 4.0).choices(&[1, 4]).step(1.0));

/// The scene's own fields: ambient light, texture matrix, model matrix, camera, quality.
pub const SCENE: &[FieldSpec<Scene>] = &[
    AMBIENT_LIGHT,
    TILING_S,
    TILING_T,
    OFFSET_S,
    OFFSET_T,
    ROTATION,
    MODEL_SCALE,
    CAMERA_TARGET,
    CAMERA_YAW,
    CAMERA_PITCH,
    CAMERA_DISTANCE,
    FIELD_OF_VIEW,
    MSAA,
];
