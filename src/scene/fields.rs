//! The field table's types and walks: every number a user or a file can set
//! is declared once (`field_table`) with its path, label, tooltip, range,
//! step and unit; its default is its owner's `Default`. Validation, the
//! panel rows, the grammar fuzz and the README's field table all read it.

use glam::Vec3;

use super::{Scene, Shadows, Shape, Tessellation};
use crate::scene::field_table::{AUTO, LIGHT, MATERIAL, MODEL, NORMAL_MAP, PLANE, SCENE, SHADOW_MAP, SPHERE, TUBE};

/// Largest magnitude of a length, position or tiling factor.
pub const MAX_MAGNITUDE: f32 = 1.0e6;

/// How the editor shows a field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Widget {
    /// A drag value (or three, for a vector).
    Drag,
    /// A colour: swatch with picker, then three numbers.
    Color,
    /// A slider over the offered range.
    Slider,
    /// A logarithmic slider over the offered range.
    LogSlider,
    /// A mesh resolution: a whole number applied on Enter, shown only for
    /// fixed tessellation.
    Resolution,
}

/// What one field is: everything but where its value lives.
#[derive(Clone, Copy, Debug)]
pub struct FieldInfo {
    /// Path under its owner, e.g. `shininess` (the scene path adds the
    /// owner's place, `materials[1].shininess`).
    pub path: &'static str,
    /// Accessible name in the editor (an owner's prefix may come before it).
    pub name: &'static str,
    /// The label the panel shows.
    pub label: &'static str,
    /// What it does, for the tooltip.
    pub help: &'static str,
    /// Unit after the number (`°`, ` px`), empty for none.
    pub unit: &'static str,
    /// Smallest valid value (a file may hold it).
    pub min: f32,
    /// Largest valid value.
    pub max: f32,
    /// The value must be greater than `min`, not equal to it.
    pub above_min: bool,
    /// Whole numbers that are the only valid ones (empty: any in range).
    pub choices: &'static [u32],
    /// The narrower range the editor's widget offers, if any; a typed value
    /// outside it is clamped, and the editor says so.
    pub offered: Option<(f32, f32)>,
    /// Drag speed per pixel.
    pub step: f32,
    /// How the editor shows it.
    pub widget: Widget,
    /// Edited in the viewport (orbit, pan, zoom), not by a panel row.
    pub in_viewport: bool,
}

impl FieldInfo {
    /// A field of any finite magnitude up to [`MAX_MAGNITUDE`], dragged in steps of 0.01.
    pub const fn new(path: &'static str, name: &'static str, label: &'static str, help: &'static str) -> Self {
        Self {
            path,
            name,
            label,
            help,
            unit: "",
            min: -MAX_MAGNITUDE,
            max: MAX_MAGNITUDE,
            above_min: false,
            choices: &[],
            offered: None,
            step: 0.01,
            widget: Widget::Drag,
            in_viewport: false,
        }
    }

    /// Valid from `min` to `max`, both included.
    pub const fn range(mut self, min: f32, max: f32) -> Self {
        self.min = min;
        self.max = max;
        self
    }

    /// Valid above 0 up to `max`.
    pub const fn positive(mut self, max: f32) -> Self {
        self.min = 0.0;
        self.max = max;
        self.above_min = true;
        self
    }

    /// The editor offers only `min..=max`.
    pub const fn offered(mut self, min: f32, max: f32) -> Self {
        self.offered = Some((min, max));
        self
    }

    /// Drag speed per pixel.
    pub const fn step(mut self, step: f32) -> Self {
        self.step = step;
        self
    }

    /// Unit shown after the number.
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = unit;
        self
    }

    /// How the editor shows it.
    pub const fn widget(mut self, widget: Widget) -> Self {
        self.widget = widget;
        self
    }

    /// Edited in the viewport, not by a panel row.
    pub const fn in_viewport(mut self) -> Self {
        self.in_viewport = true;
        self
    }

    /// Only these whole numbers are valid.
    pub const fn choices(mut self, choices: &'static [u32]) -> Self {
        self.choices = choices;
        self
    }

    /// The range the editor's widget offers.
    pub fn offered_range(&self) -> (f32, f32) {
        self.offered.unwrap_or((self.min, self.max))
    }

    /// Why `value` is invalid for this field, if it is.
    pub fn problem(&self, value: f32) -> Option<String> {
        if !value.is_finite() {
            Some(format!("must be finite (got {value})"))
        } else if value < self.min || value > self.max {
            Some(format!("must be in [{}, {}] (got {value})", self.min, self.max))
        } else if self.above_min && value == self.min {
            Some(format!("must be greater than {}", self.min))
        } else {
            None
        }
    }

    /// Why the whole number `value` is invalid for this field, if it is.
    pub fn count_problem(&self, value: u32) -> Option<String> {
        if let Some((last, rest)) = self.choices.split_last() {
            let listed: Vec<String> = rest.iter().map(u32::to_string).collect();
            return (!self.choices.contains(&value))
                .then(|| format!("must be {} or {last} (got {value})", listed.join(", ")));
        }
        let (min, max) = (self.min as u32, self.max as u32);
        (!(min..=max).contains(&value)).then(|| format!("must be in [{min}, {max}] (got {value})"))
    }
}

/// Where a field's value lives, borrowed for editing.
pub enum Slot<'a> {
    /// One real number.
    Number(&'a mut f32),
    /// One whole number.
    Count(&'a mut u32),
    /// Three real numbers (x, y, z or red, green, blue), each with the field's range.
    Vec3(&'a mut Vec3),
}

/// Which kind of value a field holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// One real number.
    Number,
    /// One whole number.
    Count,
    /// Three real numbers.
    Vec3,
}

impl Slot<'_> {
    /// The kind of value it holds.
    pub fn kind(&self) -> Kind {
        match self {
            Slot::Number(_) => Kind::Number,
            Slot::Count(_) => Kind::Count,
            Slot::Vec3(_) => Kind::Vec3,
        }
    }
}

/// One number of a field (a vector field has three).
pub enum Number<'a> {
    /// A real number.
    Real(&'a mut f32),
    /// A whole number.
    Whole(&'a mut u32),
}

impl<'a> Slot<'a> {
    /// The field's numbers with their path suffixes (`""`, or `.x` `.y` `.z`).
    pub fn numbers(self) -> Vec<(&'static str, Number<'a>)> {
        match self {
            Slot::Number(v) => vec![("", Number::Real(v))],
            Slot::Count(v) => vec![("", Number::Whole(v))],
            Slot::Vec3(v) => {
                let [x, y, z] = v.as_mut();
                vec![(".x", Number::Real(x)), (".y", Number::Real(y)), (".z", Number::Real(z))]
            }
        }
    }
}

/// One field of an owner type `T` (a material, a tube, the scene): what it
/// is and how to reach its value.
pub struct FieldSpec<T: 'static> {
    /// What the field is.
    pub info: FieldInfo,
    /// Its value in an owner.
    pub slot: fn(&mut T) -> Slot<'_>,
}

/// Visits one field: its full scene path, what it is and its value.
pub type Visit<'v> = dyn FnMut(&str, &FieldInfo, Slot<'_>) + 'v;

fn walk<T>(prefix: &str, table: &[FieldSpec<T>], owner: &mut T, visit: &mut Visit<'_>) {
    for spec in table {
        let path = if prefix.is_empty() { spec.info.path.to_owned() } else { format!("{prefix}.{}", spec.info.path) };
        visit(&path, &spec.info, (spec.slot)(owner));
    }
}

/// Visits every field the scene holds now (the shown shape's, every
/// remembered shape's, both materials', each light's, the scene's own, the Auto target
/// when Auto is on, the shadow map size when shadows are), in the order
/// validation reports them.
pub fn each_mut(scene: &mut Scene, visit: &mut Visit<'_>) {
    match &mut scene.shape {
        Shape::Tube(t) => walk("shape.Tube", TUBE, t, visit),
        Shape::Sphere(s) => walk("shape.Sphere", SPHERE, s, visit),
        Shape::Plane(p) => walk("shape.Plane", PLANE, p, visit),
        Shape::Model(m) => walk("shape.Model", MODEL, m, visit),
    }
    let memory = &mut scene.shape_memory;
    walk("shape_memory.tube", TUBE, &mut memory.tube, visit);
    walk("shape_memory.sphere", SPHERE, &mut memory.sphere, visit);
    walk("shape_memory.plane", PLANE, &mut memory.plane, visit);
    if let Some(model) = &mut memory.model {
        walk("shape_memory.model", MODEL, model, visit);
    }
    for (index, material) in scene.materials.iter_mut().enumerate() {
        walk(&format!("materials[{index}]"), MATERIAL, material, visit);
        walk(&format!("materials[{index}].normal_map"), NORMAL_MAP, &mut material.normal_map, visit);
    }
    for (index, light) in scene.lights.iter_mut().enumerate() {
        walk(&format!("lights[{index}]"), LIGHT, light, visit);
    }
    walk("", SCENE, scene, visit);
    if let Tessellation::Auto { target_px } = &mut scene.quality.tessellation {
        walk("quality.tessellation.Auto", AUTO, target_px, visit);
    }
    if let Shadows::Map { resolution, .. } = &mut scene.quality.shadows {
        walk("quality.shadows.Map", SHADOW_MAP, resolution, visit);
    }
}

/// Visits every single number of the scene (vectors as `.x`, `.y`, `.z`)
/// with its full path and its field.
pub fn each_number_mut(scene: &mut Scene, visit: &mut dyn FnMut(&str, &FieldInfo, Number<'_>)) {
    each_mut(scene, &mut |path, info, slot| {
        for (suffix, number) in slot.numbers() {
            visit(&format!("{path}{suffix}"), info, number);
        }
    });
}

/// The field at a scene path (`shape.Tube.p`, `lights[2].position`,
/// `quality.tessellation.Auto.target_px`) in any scene that can hold it,
/// and the kind of value it holds.
pub fn lookup(path: &str) -> Option<(FieldInfo, Kind)> {
    use super::{ModelShape, ShapeKind};
    let mut found = None;
    for kind in ShapeKind::ALL.into_iter().chain([ShapeKind::Model]) {
        let mut scene = Scene::with_shape(kind);
        scene.quality.tessellation = Tessellation::auto();
        scene.shape_memory.model = Some(ModelShape::default());
        scene.lights = vec![super::Light::default(); super::MAX_LIGHTS];
        each_mut(&mut scene, &mut |at, info, slot| {
            if at == path {
                found = Some((*info, slot.kind()));
            }
        });
        if found.is_some() {
            break;
        }
    }
    found
}

/// The problem of each invalid number of the scene: (path, problem), in field order.
pub fn problems(scene: &Scene) -> Vec<(String, String)> {
    let mut copy = scene.clone();
    let mut found = Vec::new();
    each_number_mut(&mut copy, &mut |path, info, number| {
        let problem = match number {
            Number::Real(v) => info.problem(*v),
            Number::Whole(v) => info.count_problem(*v),
        };
        found.extend(problem.map(|p| (path.to_owned(), p)));
    });
    found
}
