//! The brush's editable numbers, declared once like the scene's (see
//! `scene::field_table`): the Mask tab's rows take their label, tooltip,
//! range, default (right-click resets) and clamping note from here.

use super::brush::{Brush, RADIUS_RANGE};
use crate::scene::fields::{FieldInfo as F, FieldSpec, Slot, Widget};

/// The brush's fields, in the Mask tab's order.
pub const BRUSH_FIELDS: &[FieldSpec<Brush>] = &[
    FieldSpec {
        info: F::new(
            "radius",
            "Brush radius",
            "Radius",
            "The brush's radius in texels of the layer painted. [ and ] change it",
        )
        .range(RADIUS_RANGE.0, RADIUS_RANGE.1)
        .unit(" texels")
        .widget(Widget::LogSlider),
        slot: |b: &mut Brush| Slot::Number(&mut b.radius),
    },
    FieldSpec {
        info: F::new(
            "hardness",
            "Brush hardness",
            "Hardness",
            "Fraction of the radius painted at full strength; the edge fades to 0",
        )
        .range(0.0, 1.0)
        .widget(Widget::Slider),
        slot: |b: &mut Brush| Slot::Number(&mut b.hardness),
    },
    FieldSpec {
        info: F::new("strength", "Brush strength", "Strength", "How far one stamp moves β toward the value")
            .range(0.0, 1.0)
            .widget(Widget::Slider),
        slot: |b: &mut Brush| Slot::Number(&mut b.strength),
    },
    FieldSpec {
        info: F::new("value", "Brush value", "Value β", "The β the brush paints: 0 = material 0, 1 = material 1")
            .range(0.0, 1.0)
            .widget(Widget::Slider),
        slot: |b: &mut Brush| Slot::Number(&mut b.value),
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_brush_default_is_within_its_field() {
        let mut brush = Brush::default();
        for spec in BRUSH_FIELDS {
            let Slot::Number(v) = (spec.slot)(&mut brush) else { panic!("{}", spec.info.path) };
            assert_eq!(spec.info.problem(*v), None, "{}", spec.info.path);
        }
    }
}
