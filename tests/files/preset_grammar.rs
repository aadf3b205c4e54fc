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
use phongmix::scene::fields::{self, Number};
use phongmix::scene::{MaskFilter, ModelShape, Plane, Scene, Shape, Sphere, Tessellation, Tube};

/// A number field's documented range (the field table's, which the
/// README's table prints), and its path in a `Scene`.
struct Field {
    path: String,
    lo: f64,
    hi: f64,
    /// Must be greater than `lo` (0), not equal to it.
    open_low: bool,
    integer: bool,
    /// The only valid whole numbers, if listed.
    choices: &'static [u32],
}

/// Every number `scene` holds, from the field table.
fn fields(scene: &Scene) -> Vec<Field> {
    let mut out = Vec::new();
    fields::each_number_mut(&mut scene.clone(), &mut |path, info, number| {
        out.push(Field {
            path: path.to_owned(),
            lo: f64::from(info.min),
            hi: f64::from(info.max),
            open_low: info.above_min,
            integer: matches!(number, Number::Whole(_)),
            choices: info.choices,
        })
    });
    out
}

/// `scene` with the number at `path` set to `value`.
fn set(scene: &mut Scene, path: &str, value: f64) {
    let mut found = false;
    fields::each_number_mut(scene, &mut |at, _, number| {
        if at == path {
            found = true;
            match number {
                Number::Real(v) => *v = value as f32,
                Number::Whole(v) => *v = value as u32,
            }
        }
    });
    assert!(found, "{path} is a field");
}

/// Whether the documented range allows `value` for `field`.
fn allowed(field: &Field, value: f64) -> bool {
    if !field.choices.is_empty() {
        return field.choices.iter().any(|&c| f64::from(c) == value);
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
                normal_maps: [None, Some("m.normal1.png".into())],
                scene,
            };
            let text = preset::to_text(&file).unwrap();
            let base = preset::parse(path, &text).expect("the writer writes valid presets");
            prop_assert_eq!(base.paint.as_deref(), Some("m.paint.png"), "the paint layer's file round trips");
            prop_assert!(preset::locate(&text, "paint").is_some(), "`paint` is located");
            prop_assert_eq!(&base.model, &file.model, "the model's file round trips");
            prop_assert_eq!(preset::locate(&text, "model").is_some(), file.model.is_some(), "`model` is located");
            prop_assert_eq!(&base.normal_maps, &file.normal_maps, "the normal maps' files round trip");
            prop_assert!(preset::locate(&text, "normal_maps[1]").is_some(), "`normal_maps[1]` is located");
            prop_assert_eq!(&base.scene, &file.scene, "round trip");
            count(0);
            for field in fields(&base.scene) {
                let full = format!("scene.{}", field.path);
                let at = preset::locate(&text, &full).unwrap_or_else(|| panic!("{full} is located"));
                for (literal, value) in probes(&field) {
                    count(1);
                    let edited = replace_at(&text, at.line, at.col, &literal);
                    let mut expected = base.scene.clone();
                    set(&mut expected, &field.path, value);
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
                                allowed(&field, value),
                                "{} = {} is accepted but outside its range",
                                full,
                                literal
                            );
                        }
                        Err(PresetError::Invalid { problems, .. }) => {
                            count(4);
                            prop_assert!(!allowed(&field, value), "{} = {} is in range but rejected", full, literal);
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
