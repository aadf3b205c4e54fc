//! Which fields of the scene an edit changed, by path (`materials[0].shininess`):
//! an edit merges into the undo step before it only while it changes what
//! that step changed (the same slider, picker or handle), so two different
//! fields edited in quick succession stay two steps.

use std::collections::BTreeSet;

use ron::Value;

use crate::scene::Scene;

/// The paths of the leaves that differ between `a` and `b`; a value whose
/// kind changed (a shape of another kind) counts as one change at its path.
pub fn changed_fields(a: &Scene, b: &Scene) -> BTreeSet<String> {
    let mut changed = BTreeSet::new();
    match (as_value(a), as_value(b)) {
        (Some(a), Some(b)) => diff("", &a, &b, &mut changed),
        // Not expected (the scene always serializes): treat it as a change of everything.
        _ => {
            changed.insert(String::new());
        }
    }
    changed
}

/// `scene` as a RON value tree (its fields by name).
fn as_value(scene: &Scene) -> Option<Value> {
    let text = ron::to_string(scene).ok()?;
    ron::from_str(&text).ok()
}

fn diff(path: &str, a: &Value, b: &Value, changed: &mut BTreeSet<String>) {
    match (a, b) {
        (Value::Map(x), Value::Map(y)) if x.len() == y.len() => {
            for ((ka, va), (kb, vb)) in x.iter().zip(y.iter()) {
                if ka != kb {
                    changed.insert(path.to_owned());
                    return;
                }
                let key = match ka {
                    Value::String(name) => name.clone(),
                    other => format!("{other:?}"),
                };
                let inner = if path.is_empty() { key } else { format!("{path}.{key}") };
                diff(&inner, va, vb, changed);
            }
        }
        (Value::Seq(x), Value::Seq(y)) if x.len() == y.len() => {
            for (k, (va, vb)) in x.iter().zip(y).enumerate() {
                diff(&format!("{path}[{k}]"), va, vb, changed);
            }
        }
        (Value::Option(Some(x)), Value::Option(Some(y))) => diff(path, x, y, changed),
        _ if a == b => {}
        _ => {
            changed.insert(path.to_owned());
        }
    }
}

/// True when an edit that changed `latest` belongs to the step that so far
/// changed `step`: they share a field, a vector's components counting as
/// one (a colour drag moves r, g and b in turns; a handle x, y and z).
pub fn same_control(step: &BTreeSet<String>, latest: &BTreeSet<String>) -> bool {
    let step: BTreeSet<&str> = step.iter().map(|p| control(p)).collect();
    latest.iter().any(|p| step.contains(control(p)))
}

/// The field a leaf belongs to: a vector component's path without its index
/// (`materials[1].diffuse[2]` → `materials[1].diffuse`).
fn control(path: &str) -> &str {
    match path.strip_suffix(']').and_then(|p| p.rsplit_once('[')) {
        Some((field, index)) if index.bytes().all(|b| b.is_ascii_digit()) => field,
        _ => path,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Shape, Sphere};

    #[test]
    fn names_exactly_the_fields_an_edit_changed() {
        let a = Scene::default();
        let mut b = a.clone();
        b.materials[1].shininess += 1.0;
        b.lights[0].position.y = 9.0;
        let changed: Vec<String> = changed_fields(&a, &b).into_iter().collect();
        assert_eq!(changed, ["lights[0].position[1]", "materials[1].shininess"]);
        assert!(changed_fields(&a, &a).is_empty());
        let mut c = a.clone();
        c.shape = Shape::Sphere(Sphere::default());
        assert_eq!(changed_fields(&a, &c).len(), 1, "{:?}", changed_fields(&a, &c));
    }

    #[test]
    fn a_vectors_components_are_one_control_and_other_fields_are_not() {
        let set = |paths: &[&str]| paths.iter().map(|p| p.to_string()).collect::<BTreeSet<_>>();
        assert!(same_control(&set(&["materials[1].diffuse[0]"]), &set(&["materials[1].diffuse[2]"])));
        assert!(same_control(
            &set(&["lights[0].position[0]", "lights[0].position[1]"]),
            &set(&["lights[0].position[2]"])
        ));
        assert!(!same_control(&set(&["materials[1].diffuse[0]"]), &set(&["materials[0].diffuse[0]"])));
        assert!(!same_control(&set(&["materials[0].shininess"]), &set(&["materials[0].specular[0]"])));
        assert!(!same_control(&set(&["shape.segments_along"]), &set(&["shape.segments_around"])));
    }
}
