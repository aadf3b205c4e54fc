//! The README's field table, printed from the field table (a test keeps
//! the README's copy equal to it).

use super::field_table::{AUTO, LIGHT, MATERIAL, MODEL, NORMAL_MAP, PLANE, SCENE, SHADOW_MAP, SPHERE, TUBE};
use super::fields::{FieldSpec, Slot, Widget};
use super::{Light, ModelShape, NormalMapping, Plane, Scene, Shadows, Sphere, Tessellation, Tube};

/// The Markdown table of every field: its path in a preset's `scene`, the
/// editor's label, the valid range, what the editor's widget offers (a value
/// typed beyond it is clamped with a note), the default and the drag step.
pub fn markdown_table() -> String {
    let mut lines = vec![
        "| field (under `scene`) | editor label | valid in a file | the editor offers | default | step |".to_owned(),
        "| --- | --- | --- | --- | --- | --- |".to_owned(),
    ];
    let scene = Scene::default();
    rows(&mut lines, "shape.Tube", TUBE, &Tube::default());
    rows(&mut lines, "shape.Sphere", SPHERE, &Sphere::default());
    rows(&mut lines, "shape.Plane", PLANE, &Plane::default());
    rows(&mut lines, "shape.Model", MODEL, &ModelShape::default());
    for (index, material) in scene.materials.iter().enumerate() {
        rows(&mut lines, &format!("materials[{index}]"), MATERIAL, material);
    }
    rows(&mut lines, "materials[k].normal_map", NORMAL_MAP, &NormalMapping::default());
    rows(&mut lines, "lights[k]", LIGHT, &Light::default());
    rows(&mut lines, "", SCENE, &scene);
    rows(&mut lines, "quality.tessellation.Auto", AUTO, &Tessellation::DEFAULT_TARGET_PX);
    rows(&mut lines, "quality.shadows.Map", SHADOW_MAP, &Shadows::DEFAULT_RESOLUTION);
    lines.join("\n") + "\n"
}

fn rows<T: Clone>(lines: &mut Vec<String>, prefix: &str, table: &[FieldSpec<T>], default: &T) {
    for spec in table {
        let info = &spec.info;
        let path = if prefix.is_empty() { info.path.to_owned() } else { format!("{prefix}.{}", info.path) };
        let mut owner = default.clone();
        let (default, per) = match (spec.slot)(&mut owner) {
            Slot::Number(v) => (format!("{v}{}", info.unit), ""),
            Slot::Count(v) => (v.to_string(), ""),
            Slot::Vec3(v) => (format!("({}, {}, {})", v.x, v.y, v.z), " each"),
        };
        let valid = if !info.choices.is_empty() {
            let listed: Vec<String> = info.choices.iter().map(u32::to_string).collect();
            listed.join(" or ")
        } else {
            let low = if info.above_min { "above " } else { "" };
            format!("{low}{} to {}{}{per}", info.min, info.max, info.unit)
        };
        let (lo, hi) = info.offered_range();
        let offered = match info.widget {
            _ if info.in_viewport => "orbit, pan and zoom in the viewport".to_owned(),
            _ if info.choices.len() > 1 => "the choices".to_owned(),
            Widget::Slider | Widget::LogSlider => format!("{lo} to {hi}{} (slider)", info.unit),
            _ => format!("{lo} to {hi}{}", info.unit),
        };
        lines.push(format!("| `{path}` | {} | {valid} | {offered} | {default} | {} |", info.label, info.step));
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_field_has_one_row() {
        let table = super::markdown_table();
        assert!(
            table.contains("| `shape.Tube.segments_along` | Segments along (N) | 3 to 65536 | 3 to 8192 |"),
            "{table}"
        );
        assert!(table.contains("| `materials[1].shininess` |"), "{table}");
        assert!(table.contains("| `quality.msaa` | Antialiasing | 1 or 4 |"), "{table}");
    }
}
