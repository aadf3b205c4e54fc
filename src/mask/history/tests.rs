use super::*;
use crate::mask::{Brush, BrushMode, Dab, StrokeLayer};

fn stroke(history: &mut MaskHistory, mask: &mut BlendMask, brush: &Brush, centers: &[(f32, f32)]) -> u64 {
    let mut recorder = history.begin_stroke(mask);
    let dabs: Vec<Dab> = centers.iter().map(|c| Dab::at(brush, *c)).collect();
    let mut layer = StrokeLayer::new(mask.width(), mask.height());
    mask.paint(brush, &dabs, &mut layer, &mut |v, f| recorder.before_stamp(v, f));
    history.commit(recorder, mask)
}

#[test]
fn undo_and_redo_are_bit_exact() {
    let mut mask = BlendMask::from_values(100, 70, (0..7000).map(|i| (i as f32 * 0.37).sin() * 0.7 + 0.2).collect());
    let original = mask.clone();
    let mut history = MaskHistory::default();
    let brush = Brush { radius: 9.0, hardness: 0.3, flow: 0.6, value: 0.8, ..Brush::default() };
    stroke(&mut history, &mut mask, &brush, &[(10.0, 10.0), (14.0, 12.0), (99.0, 69.0)]);
    let after_one = mask.clone();
    stroke(&mut history, &mut mask, &Brush { mode: BrushMode::Erase, ..brush }, &[(50.0, 35.0)]);
    let after_two = mask.clone();
    assert!(history.undo(&mut mask));
    assert_eq!(mask.values(), after_one.values());
    assert!(history.undo(&mut mask));
    assert!(mask.values().iter().zip(original.values()).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(!history.undo(&mut mask));
    assert!(history.redo(&mut mask) && history.redo(&mut mask));
    assert!(mask.values().iter().zip(after_two.values()).all(|(a, b)| a.to_bits() == b.to_bits()));
}

#[test]
fn seek_reaches_any_kept_state_and_whole_mask_edits_undo() {
    let mut mask = BlendMask::filled(64, 64, 0.0);
    let mut history = MaskHistory::default();
    let brush = Brush::default();
    let first = stroke(&mut history, &mut mask, &brush, &[(5.0, 5.0)]);
    let painted = mask.clone();
    let previous = std::mem::replace(&mut mask, BlendMask::filled(16, 16, 1.0));
    let replaced = history.record_replace(previous);
    assert!(history.seek(&mut mask, 0));
    assert_eq!(mask, BlendMask::filled(64, 64, 0.0));
    assert!(history.seek(&mut mask, replaced));
    assert_eq!(mask, BlendMask::filled(16, 16, 1.0));
    assert!(history.seek(&mut mask, first));
    assert_eq!(mask, painted);
    assert!(!history.seek(&mut mask, 999));
}

#[test]
fn a_stroke_that_changes_nothing_is_no_step() {
    let mut mask = BlendMask::filled(64, 64, 1.0);
    let mut history = MaskHistory::default();
    stroke(&mut history, &mut mask, &Brush::default(), &[(5.0, 5.0)]);
    assert_eq!(history.undo_len(), 0);
}

#[test]
fn one_history_undoes_steps_on_several_planes_in_order() {
    let mut pattern = BlendMask::filled(64, 64, 0.0);
    let mut paint = BlendMask::filled(96, 40, 0.0);
    let mut coverage = BlendMask::filled(96, 40, 0.0);
    let mut history = MaskHistory::default();
    let brush = Brush::default();
    stroke(&mut history, &mut pattern, &brush, &[(5.0, 5.0)]);
    let mut recorder = history.begin_stroke_on(&[1, 2], 96, 40);
    recorder.before_stamp_planes(&[paint.values(), coverage.values()], (90, 0, 100, 10));
    paint.values_mut()[95] = 0.5;
    coverage.values_mut()[95] = 1.0;
    let painted = history.commit_planes(recorder, &[&pattern, &paint, &coverage]);
    let previous = [(1, paint.clone()), (2, coverage.clone())];
    paint = BlendMask::filled(10, 10, 0.25);
    coverage = BlendMask::filled(10, 10, 0.5);
    history.record_replace_planes(previous.to_vec());
    assert!(history.seek_planes(&mut [&mut pattern, &mut paint, &mut coverage], painted));
    assert_eq!((paint.width(), paint.texel(95, 0), coverage.texel(95, 0)), (96, 0.5, 1.0));
    assert!(history.seek_planes(&mut [&mut pattern, &mut paint, &mut coverage], 0));
    assert_eq!(pattern, BlendMask::filled(64, 64, 0.0));
    assert_eq!((paint.texel(95, 0), coverage.texel(95, 0)), (0.0, 0.0));
}
