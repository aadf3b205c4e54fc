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
        info: F::new(
            "flow",
            "Brush flow",
            "Flow",
            "How much one dab adds to the stroke; overlapping dabs build up to the opacity",
        )
        .range(0.0, 1.0)
        .widget(Widget::Slider),
        slot: |b: &mut Brush| Slot::Number(&mut b.flow),
    },
    FieldSpec {
        info: F::new(
            "opacity",
            "Brush opacity",
            "Opacity",
            "The most one stroke reaches, however often it overlaps itself",
        )
        .range(0.0, 1.0)
        .widget(Widget::Slider),
        slot: |b: &mut Brush| Slot::Number(&mut b.opacity),
    },
    FieldSpec {
        info: F::new("value", "Brush value", "Value β", "The β the brush paints: 0 = material 0, 1 = material 1")
            .range(0.0, 1.0)
            .widget(Widget::Slider),
        slot: |b: &mut Brush| Slot::Number(&mut b.value),
    },
    FieldSpec {
        info: F::new("spacing", "Brush spacing", "Spacing", "Distance between dabs along a stroke, in radii (r)")
            .range(0.02, 4.0)
            .unit(" × r")
            .widget(Widget::LogSlider),
        slot: |b: &mut Brush| Slot::Number(&mut b.spacing),
    },
    FieldSpec {
        info: F::new(
            "stabilizer",
            "Brush stabilizer",
            "Stabilizer",
            "Lazy mouse: the brush trails the pointer on a string this many radii (r) long (0 = off); \
             the string shows while painting",
        )
        .range(0.0, 10.0)
        .unit(" × r")
        .widget(Widget::Slider),
        slot: |b: &mut Brush| Slot::Number(&mut b.stabilizer),
    },
    FieldSpec {
        info: F::new(
            "jitter_size",
            "Brush size jitter",
            "Size jitter",
            "Each dab's radius shrinks by up to this fraction",
        )
        .range(0.0, 1.0)
        .widget(Widget::Slider),
        slot: |b: &mut Brush| Slot::Number(&mut b.jitter_size),
    },
    FieldSpec {
        info: F::new(
            "jitter_position",
            "Brush position jitter",
            "Scatter",
            "Position jitter: each dab moves up to this many radii (r) off the stroke",
        )
        .range(0.0, 2.0)
        .unit(" × r")
        .widget(Widget::Slider),
        slot: |b: &mut Brush| Slot::Number(&mut b.jitter_position),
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
