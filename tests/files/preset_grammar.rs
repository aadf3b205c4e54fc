//! Grammar-aware fuzzing of presets: random valid scenes are written with
//! the real writer; then every numeric field of the text is set, at the
//! position `locate` gives for it, to each boundary of its documented range
//! and to each invalid class (just outside, NaN, ±inf, 0 where it must be
//! positive). Checks that `locate` finds every field's value (the parser
//! reads the new value into exactly that field) and that validation accepts
//! exactly the values the documented ranges allow, naming the field and
//! its position otherwise. Prints how many inputs reached each stage.

use std::path::Path;

use glam::Vec3;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

use phongmix::preset::{self, PresetError};
use phongmix::scene::{MaskFilter, ModelShape, Plane, Scene, Shape, Sphere, Tessellation, Tube};

/// A number field's documented range, and where it lives in a `Scene`.
struct Field {
    path: String,
    lo: f64,
    hi: f64,
    /// Must be greater than `lo` (0), not equal to it.
    open_low: bool,
    integer: bool,
    get: Accessor,
}

/// Reaches one number field of a scene (None: the field of another shape).
type Accessor = Box<dyn Fn(&mut Scene) -> Option<Number<'_>>>;

enum Number<'a> {
    F(&'a mut f32),
    U(&'a mut u32),
}

const MAG: f64 = 1.0e6;
const COLOR: f64 = 1.0e3;

fn float(path: &str, lo: f64, hi: f64, get: impl Fn(&mut Scene) -> Option<&mut f32> + 'static) -> Field {
    Field { path: path.into(), lo, hi, open_low: false, integer: false, get: Box::new(move |s| get(s).map(Number::F)) }
}

fn positive(path: &str, get: impl Fn(&mut Scene) -> Option<&mut f32> + 'static) -> Field {
    Field { open_low: true, ..float(path, 0.0, MAG, get) }
}

fn integer(path: &str, lo: f64, hi: f64, get: impl Fn(&mut Scene) -> Option<&mut u32> + 'static) -> Field {
    Field { path: path.into(), lo, hi, open_low: false, integer: true, get: Box::new(move |s| get(s).map(Number::U)) }
}

fn vec3(out: &mut Vec<Field>, path: &str, lo: f64, hi: f64, get: fn(&mut Scene) -> &mut Vec3) {
    out.push(float(&format!("{path}.x"), lo, hi, move |s| Some(&mut get(s).x)));
    out.push(float(&format!("{path}.y"), lo, hi, move |s| Some(&mut get(s).y)));
    out.push(float(&format!("{path}.z"), lo, hi, move |s| Some(&mut get(s).z)));
}

/// The documented ranges of every number in a preset (README "Presets").
fn fields() -> Vec<Field> {
    let mut f = vec![
        integer("shape.Tube.p", 0.0, 64.0, |s| if let Shape::Tube(t) = &mut s.shape { Some(&mut t.p) } else { None }),
        integer("shape.Tube.q", 0.0, 64.0, |s| if let Shape::Tube(t) = &mut s.shape { Some(&mut t.q) } else { None }),
        float("shape.Tube.a", 0.0, MAG, |s| if let Shape::Tube(t) = &mut s.shape { Some(&mut t.a) } else { None }),
        float("shape.Tube.b", 0.0, MAG, |s| if let Shape::Tube(t) = &mut s.shape { Some(&mut t.b) } else { None }),
        positive("shape.Tube.radius", |s| if let Shape::Tube(t) = &mut s.shape { Some(&mut t.radius) } else { None }),
        integer("shape.Tube.segments_along", 3.0, 65536.0, |s| {
            if let Shape::Tube(t) = &mut s.shape { Some(&mut t.segments_along) } else { None }
        }),
        integer("shape.Tube.segments_around", 3.0, 65536.0, |s| {
            if let Shape::Tube(t) = &mut s.shape { Some(&mut t.segments_around) } else { None }
        }),
        positive(
            "shape.Sphere.radius",
            |s| if let Shape::Sphere(t) = &mut s.shape { Some(&mut t.radius) } else { None },
        ),
        integer("shape.Sphere.segments_around", 3.0, 65536.0, |s| {
            if let Shape::Sphere(t) = &mut s.shape { Some(&mut t.segments_around) } else { None }
        }),
        integer("shape.Sphere.segments_pole_to_pole", 3.0, 65536.0, |s| {
            if let Shape::Sphere(t) = &mut s.shape { Some(&mut t.segments_pole_to_pole) } else { None }
        }),
        positive("shape.Plane.size", |s| if let Shape::Plane(t) = &mut s.shape { Some(&mut t.size) } else { None }),
        float("shape.Model.crease_angle_deg", 0.0, 180.0, |s| {
            if let Shape::Model(m) = &mut s.shape { Some(&mut m.crease_angle_deg) } else { None }
        }),
        integer("shape.Plane.segments", 3.0, 65536.0, |s| {
            if let Shape::Plane(t) = &mut s.shape { Some(&mut t.segments) } else { None }
        }),
        float("materials[0].shininess", 0.0, 1.0e4, |s| Some(&mut s.materials[0].shininess)),
        float("materials[1].shininess", 0.0, 1.0e4, |s| Some(&mut s.materials[1].shininess)),
        float("texture_transform.scale.x", -MAG, MAG, |s| Some(&mut s.texture_transform.scale.x)),
        float("texture_transform.scale.y", -MAG, MAG, |s| Some(&mut s.texture_transform.scale.y)),
        float("texture_transform.offset.x", -MAG, MAG, |s| Some(&mut s.texture_transform.offset.x)),
        float("texture_transform.offset.y", -MAG, MAG, |s| Some(&mut s.texture_transform.offset.y)),
        float("texture_transform.rotation_deg", -MAG, MAG, |s| Some(&mut s.texture_transform.rotation_deg)),
        float("camera.yaw_deg", -MAG, MAG, |s| Some(&mut s.camera.yaw_deg)),
        float("camera.pitch_deg", -89.0, 89.0, |s| Some(&mut s.camera.pitch_deg)),
        positive("camera.distance", |s| Some(&mut s.camera.distance)),
        float("camera.fov_y_deg", 1.0, 170.0, |s| Some(&mut s.camera.fov_y_deg)),
        integer("quality.msaa", 1.0, 4.0, |s| Some(&mut s.quality.msaa)),
        float("quality.tessellation.Auto.target_px", 0.05, 50.0, |s| match &mut s.quality.tessellation {
            Tessellation::Auto { target_px } => Some(target_px),
            Tessellation::Fixed => None,
        }),
    ];
    vec3(&mut f, "materials[0].ambient", 0.0, COLOR, |s| &mut s.materials[0].ambient);
    vec3(&mut f, "materials[0].diffuse", 0.0, COLOR, |s| &mut s.materials[0].diffuse);
    vec3(&mut f, "materials[0].specular", 0.0, COLOR, |s| &mut s.materials[0].specular);
    vec3(&mut f, "materials[1].ambient", 0.0, COLOR, |s| &mut s.materials[1].ambient);
    vec3(&mut f, "materials[1].diffuse", 0.0, COLOR, |s| &mut s.materials[1].diffuse);
    vec3(&mut f, "materials[1].specular", 0.0, COLOR, |s| &mut s.materials[1].specular);
    vec3(&mut f, "light.position", -MAG, MAG, |s| &mut s.light.position);
    vec3(&mut f, "light.color", 0.0, COLOR, |s| &mut s.light.color);
    vec3(&mut f, "ambient_light", 0.0, COLOR, |s| &mut s.ambient_light);
    vec3(&mut f, "model_scale", -MAG, MAG, |s| &mut s.model_scale);
    vec3(&mut f, "camera.target", -MAG, MAG, |s| &mut s.camera.target);
    f
}

/// Whether the documented range allows `value` for `field`.
fn allowed(field: &Field, value: f64) -> bool {
    if field.path == "quality.msaa" {
        return value == 1.0 || value == 4.0;
    }
    value.is_finite() && value >= field.lo && value <= field.hi && !(field.open_low && value <= field.lo)
}

/// The boundary and invalid values tried for `field`, as RON literals with their numbers.
fn probes(field: &Field) -> Vec<(String, f64)> {
    if field.integer {
        let mut out: Vec<(String, f64)> =
            [field.lo, field.hi, field.hi + 1.0, 2.0].map(|v| (format!("{v}"), v)).to_vec();
        if field.lo >= 1.0 {
            out.push((format!("{}", field.lo - 1.0), field.lo - 1.0));
        }
        return out;
    }
    let delta = |v: f64| (v.abs() * 1e-3).max(1e-3);
    let mut values = vec![field.lo, field.hi, field.lo - delta(field.lo), field.hi + delta(field.hi)];
    values.push(0.5 * (field.lo + field.hi));
    let mut out: Vec<(String, f64)> =
        values.into_iter().map(|v| (format!("{:?}", v as f32), f64::from(v as f32))).collect();
    out.extend([
        ("NaN".to_owned(), f64::NAN),
        ("inf".to_owned(), f64::INFINITY),
        ("-inf".to_owned(), f64::NEG_INFINITY),
    ]);
    out
}

/// `text` with the number that starts at `line:col` replaced by `literal`.
fn replace_at(text: &str, line: usize, col: usize, literal: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let chars: Vec<char> = lines[line - 1].chars().collect();
    let start = col - 1;
    let end = start + chars[start..].iter().take_while(|c| c.is_alphanumeric() || "+-.".contains(**c)).count();
    let new: String =
        chars[..start].iter().chain(literal.chars().collect::<Vec<_>>().iter()).chain(&chars[end..]).collect();
    lines[line - 1] = new;
    lines.join("\n") + "\n"
}

fn scene_strategy() -> impl Strategy<Value = Scene> {
    let color = || (0.0f32..2.0, 0.0f32..2.0, 0.0f32..2.0).prop_map(|(x, y, z)| Vec3::new(x, y, z));
    let shape = prop_oneof![
        (0u32..8, 0u32..8, 0.1f32..3.0, 0.0f32..1.0, 0.01f32..0.5, 3u32..700, 3u32..64).prop_map(
            |(p, q, a, b, radius, n, m)| Shape::Tube(Tube {
                p,
                q,
                a,
                b,
                radius,
                segments_along: n,
                segments_around: m,
                ..Tube::default()
            })
        ),
        (0.1f32..5.0, 3u32..300, 3u32..300).prop_map(|(radius, n, m)| Shape::Sphere(Sphere {
            radius,
            segments_around: n,
            segments_pole_to_pole: m
        })),
        (0.1f32..1.0e4, 3u32..300).prop_map(|(size, segments)| Shape::Plane(Plane { size, segments })),
        (0.0f32..180.0)
            .prop_map(|crease_angle_deg| Shape::Model(ModelShape { crease_angle_deg, ..ModelShape::default() })),
    ];
    let auto = prop::option::of(0.05f32..50.0);
    (shape, color(), color(), 0.0f32..500.0, -80.0f32..80.0, 0.1f32..50.0, prop::bool::ANY, auto).prop_map(
        |(shape, ambient, diffuse, shininess, pitch, distance, msaa4, auto)| {
            let mut scene = Scene { shape, ..Scene::default() };
            scene.materials[0].ambient = ambient;
            scene.materials[1].diffuse = diffuse;
            scene.materials[1].shininess = shininess;
            scene.camera.pitch_deg = pitch;
            scene.camera.distance = distance;
            scene.quality.msaa = if msaa4 { 4 } else { 1 };
            if let Some(target_px) = auto {
                scene.quality.tessellation = Tessellation::Auto { target_px };
                scene.quality.mask_filter = MaskFilter::Auto;
            }
            scene
        },
    )
}

#[test]
fn every_field_is_located_and_validated_exactly_by_its_documented_range() {
    let path = Path::new("grammar.ron");
    let fields = fields();
    let counts = std::cell::Cell::new([0usize; 5]);
    let count = |k: usize| {
        let mut c = counts.get();
        c[k] += 1;
        counts.set(c);
    };
    let mut runner = TestRunner::new(Config { cases: 60, failure_persistence: None, ..Config::default() });
    runner
        .run(&scene_strategy(), |scene| {
            let file = preset::PresetFile {
                version: preset::FORMAT_VERSION,
                description: String::new(),
                mask: "m.png".into(),
                paint: Some("m.paint.png".into()),
                model: matches!(scene.shape, Shape::Model(_)).then(|| "m.glb".into()),
                scene,
            };
            let text = preset::to_text(&file).unwrap();
            let base = preset::parse(path, &text).expect("the writer writes valid presets");
            prop_assert_eq!(base.paint.as_deref(), Some("m.paint.png"), "the paint layer's file round trips");
            prop_assert!(preset::locate(&text, "paint").is_some(), "`paint` is located");
            prop_assert_eq!(&base.model, &file.model, "the model's file round trips");
            prop_assert_eq!(preset::locate(&text, "model").is_some(), file.model.is_some(), "`model` is located");
            prop_assert_eq!(&base.scene, &file.scene, "round trip");
            count(0);
            for field in &fields {
                let mut probe_scene = base.scene.clone();
                if (field.get)(&mut probe_scene).is_none() {
                    continue; // a field of another shape
                }
                let full = format!("scene.{}", field.path);
                let at = preset::locate(&text, &full).unwrap_or_else(|| panic!("{full} is located"));
                for (literal, value) in probes(field) {
                    count(1);
                    let edited = replace_at(&text, at.line, at.col, &literal);
                    let mut expected = base.scene.clone();
                    match (field.get)(&mut expected) {
                        Some(Number::F(v)) => *v = value as f32,
                        Some(Number::U(v)) => *v = value as u32,
                        None => unreachable!(),
                    }
                    // The parser puts the new value into exactly this field: `locate` was right.
                    let read =
                        preset::parse_unvalidated(path, &edited).unwrap_or_else(|e| panic!("{full}={literal}: {e}"));
                    count(2);
                    let same = |a: &Scene, b: &Scene| format!("{a:?}") == format!("{b:?}");
                    prop_assert!(same(&read.scene, &expected), "{} = {}: located at {:?}", full, literal, at);
                    match preset::parse(path, &edited) {
                        Ok(_) => {
                            count(3);
                            prop_assert!(
                                allowed(field, value),
                                "{} = {} is accepted but outside its range",
                                full,
                                literal
                            );
                        }
                        Err(PresetError::Invalid { problems, .. }) => {
                            count(4);
                            prop_assert!(!allowed(field, value), "{} = {} is in range but rejected", full, literal);
                            prop_assert_eq!(problems.len(), 1);
                            prop_assert_eq!(&problems[0].field, &full);
                            prop_assert_eq!(problems[0].position, Some(at));
                        }
                        Err(e) => panic!("{full} = {literal}: {e}"),
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    let [documents, inputs, parsed, accepted, rejected] = counts.get();
    println!(
        "{documents} written scenes; {inputs} field edits, {parsed} parsed into the right field, {accepted} accepted, {rejected} rejected with the field and its position"
    );
    assert_eq!(parsed, inputs);
    assert!(accepted > 1000 && rejected > 1000, "both classes are reached");
}
