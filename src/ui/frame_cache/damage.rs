//! Which parts of the window a frame changes: each shape egui painted is
//! traced (a fingerprint of everything that decides its pixels, and the
//! area it can touch) and the frame's sequence is diffed with the last
//! painted one; the areas of the shapes that do not match are what must be
//! drawn again. Texture uploads and the 3D viewport's own image are added
//! where they are known (`ui::frame_cache`).

use std::hash::{Hash, Hasher};
use std::sync::Arc;

use eframe::egui::{self, epaint};

/// At most this many separate areas; more are merged into their bounding
/// boxes (each area redraws every draw that touches it).
pub const MAX_AREAS: usize = 8;

/// One painted shape as the diff sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeTrace {
    /// Equal for two shapes that paint the same pixels (the paint callback
    /// of the viewport: the same rectangle; its image is tracked apart).
    pub fingerprint: u64,
    /// Where it can paint, in points (its visual bounds within its clip).
    pub area: egui::Rect,
}

/// One frame's traces, layer by layer in painting order, with the shared
/// parts they point to kept alive (a fingerprint holds a galley's
/// address, which must not be reused by a different one while the
/// traces are compared).
#[derive(Default)]
pub struct FrameTraces {
    traces: Vec<ShapeTrace>,
    kept_alive: Vec<KeptAlive>,
}

/// A shared part (a text's galley) a fingerprint points to.
type KeptAlive = Arc<dyn std::any::Any + Send + Sync>;

impl FrameTraces {
    /// Adds a layer's shapes (in painting order).
    pub fn add(&mut self, shapes: &[epaint::ClippedShape]) {
        for shape in shapes {
            let trace = trace(shape, &mut self.kept_alive);
            self.traces.push(trace);
        }
    }
}

/// The traces of the last frame planned for the frame cache.
#[derive(Default)]
pub struct DamageTracker {
    last: FrameTraces,
    serial: Option<u64>,
}

impl DamageTracker {
    /// Records the frame planned as `serial` and returns where it differs
    /// from the previous plan: None (everything) when there was none or it
    /// was not painted (`painted` is the serial the painter last drew).
    pub fn next(&mut self, traces: FrameTraces, serial: u64, painted: u64) -> Option<Vec<egui::Rect>> {
        let damage = (self.serial == Some(painted)).then(|| changed_areas(&self.last.traces, &traces.traces));
        *self = Self { last: traces, serial: Some(serial) };
        damage
    }

    /// Forgets the last frame: the next one is drawn whole.
    pub fn reset(&mut self) {
        *self = Self::default();
    }
}

/// The areas (points) where `new` paints differently from `old`: the old
/// and new areas of every shape the two sequences do not share in order.
pub fn changed_areas(old: &[ShapeTrace], new: &[ShapeTrace]) -> Vec<egui::Rect> {
    let old_keys: Vec<u64> = old.iter().map(|t| t.fingerprint).collect();
    let new_keys: Vec<u64> = new.iter().map(|t| t.fingerprint).collect();
    let mut areas = Vec::new();
    for op in similar::capture_diff_slices(similar::Algorithm::Myers, &old_keys, &new_keys) {
        if op.tag() != similar::DiffTag::Equal {
            areas.extend(old[op.old_range()].iter().chain(&new[op.new_range()]).map(|t| t.area));
        }
    }
    merged(areas.into_iter().filter(|a| a.is_positive()).collect())
}

/// `areas` with at most [`MAX_AREAS`] (the pair whose joined box adds the
/// least area is joined first) and any two joined whose box is no larger
/// than the two (one inside the other, or nearly). Other overlaps stay
/// apart: each area is emptied and drawn whole, so an overlap is only
/// drawn twice, never wrongly.
pub fn merged(mut areas: Vec<egui::Rect>) -> Vec<egui::Rect> {
    loop {
        let mut best: Option<(usize, usize, f32)> = None;
        for i in 0..areas.len() {
            for j in i + 1..areas.len() {
                let (a, b) = (areas[i], areas[j]);
                let waste = a.union(b).area() - a.area() - b.area();
                let joins = waste <= 0.0 || areas.len() > MAX_AREAS;
                if joins && best.is_none_or(|(_, _, w)| waste < w) {
                    best = Some((i, j, waste));
                }
            }
        }
        let Some((i, j, _)) = best else { return areas };
        let joined = areas[i].union(areas.swap_remove(j));
        areas[i] = joined;
    }
}

/// The trace of one clipped shape; the galleys it points to go to `kept_alive`.
fn trace(clipped: &epaint::ClippedShape, kept_alive: &mut Vec<KeptAlive>) -> ShapeTrace {
    let mut hasher = std::hash::DefaultHasher::new();
    hash_rect(&mut hasher, clipped.clip_rect);
    hash_shape(&mut hasher, &clipped.shape, kept_alive);
    let area = match &clipped.shape {
        epaint::Shape::Noop => egui::Rect::NOTHING,
        shape => shape.visual_bounding_rect().intersect(clipped.clip_rect),
    };
    ShapeTrace { fingerprint: hasher.finish(), area }
}

fn hash_shape(hasher: &mut impl Hasher, shape: &epaint::Shape, kept_alive: &mut Vec<KeptAlive>) {
    use epaint::Shape;
    std::mem::discriminant(shape).hash(hasher);
    let mut feed = Feed(hasher);
    match shape {
        Shape::Noop => {}
        Shape::Vec(shapes) => shapes.iter().for_each(|s| hash_shape(feed.0, s, kept_alive)),
        Shape::Text(text) => {
            (Arc::as_ptr(&text.galley) as usize).hash(feed.0);
            kept_alive.push(Arc::clone(&text.galley) as KeptAlive);
            feed.floats(&[text.pos.x, text.pos.y, text.opacity_factor, text.angle]);
            feed.stroke(text.underline);
            feed.color(text.fallback_color);
            text.override_text_color.map(|c| c.to_array()).hash(feed.0);
        }
        // Often made anew each frame (scroll fades): by content.
        Shape::Mesh(mesh) => {
            mesh.texture_id.hash(feed.0);
            feed.0.write(bytemuck::cast_slice(&mesh.vertices));
            feed.0.write(bytemuck::cast_slice(&mesh.indices));
        }
        // The viewport's image is tracked by its own revision.
        Shape::Callback(callback) => feed.rect(callback.rect),
        Shape::Circle(c) => {
            feed.floats(&[c.center.x, c.center.y, c.radius]);
            feed.color(c.fill);
            feed.stroke(c.stroke);
        }
        Shape::Ellipse(e) => {
            feed.floats(&[e.center.x, e.center.y, e.radius.x, e.radius.y, e.angle]);
            feed.color(e.fill);
            feed.stroke(e.stroke);
        }
        Shape::LineSegment { points, stroke } => {
            feed.points(points);
            feed.stroke(*stroke);
        }
        Shape::Path(p) => feed.outline(&p.points, p.closed, p.fill, &p.stroke, kept_alive),
        Shape::Band(b) => {
            for point in &b.points {
                feed.floats(&[point.x, point.y.min, point.y.max]);
            }
            feed.color(b.fill);
            feed.stroke(b.stroke);
            std::mem::discriminant(&b.stroke_kind).hash(feed.0);
            feed.floats(&[b.angle]);
        }
        Shape::Rect(r) => {
            feed.rect(r.rect);
            r.corner_radius.hash(feed.0);
            feed.color(r.fill);
            feed.stroke(r.stroke);
            std::mem::discriminant(&r.stroke_kind).hash(feed.0);
            r.round_to_pixels.hash(feed.0);
            feed.floats(&[r.blur_width, r.angle]);
            if let Some(brush) = &r.brush {
                brush.fill_texture_id.hash(feed.0);
                feed.rect(brush.uv);
            }
        }
        Shape::QuadraticBezier(q) => feed.outline(&q.points, q.closed, q.fill, &q.stroke, kept_alive),
        Shape::CubicBezier(c) => feed.outline(&c.points, c.closed, c.fill, &c.stroke, kept_alive),
    }
}

fn hash_rect(hasher: &mut impl Hasher, rect: egui::Rect) {
    Feed(hasher).rect(rect);
}

/// Feeds a shape's fields to a hasher, field by field (never through their
/// `Debug` text): floats by their bits, colours by their bytes.
struct Feed<'h, H: Hasher>(&'h mut H);

impl<H: Hasher> Feed<'_, H> {
    fn floats(&mut self, values: &[f32]) {
        values.iter().for_each(|v| v.to_bits().hash(self.0));
    }

    fn points(&mut self, points: &[egui::Pos2]) {
        points.len().hash(self.0);
        points.iter().for_each(|p| self.floats(&[p.x, p.y]));
    }

    fn rect(&mut self, rect: egui::Rect) {
        self.floats(&[rect.min.x, rect.min.y, rect.max.x, rect.max.y]);
    }

    fn color(&mut self, color: egui::Color32) {
        color.to_array().hash(self.0);
    }

    fn stroke(&mut self, stroke: egui::Stroke) {
        self.floats(&[stroke.width]);
        self.color(stroke.color);
    }

    /// A path or curve: its points, whether it is closed, its fill and stroke.
    fn outline(
        &mut self,
        points: &[egui::Pos2],
        closed: bool,
        fill: egui::Color32,
        stroke: &epaint::PathStroke,
        kept_alive: &mut Vec<KeptAlive>,
    ) {
        self.points(points);
        closed.hash(self.0);
        self.color(fill);
        self.path_stroke(stroke, kept_alive);
    }

    /// A path's stroke; a colour callback by its address (kept alive like a galley).
    fn path_stroke(&mut self, stroke: &epaint::PathStroke, kept_alive: &mut Vec<KeptAlive>) {
        self.floats(&[stroke.width]);
        std::mem::discriminant(&stroke.kind).hash(self.0);
        match &stroke.color {
            epaint::ColorMode::Solid(color) => self.color(*color),
            epaint::ColorMode::UV(callback) => {
                (Arc::as_ptr(callback) as *const () as usize).hash(self.0);
                kept_alive.push(Arc::new(Arc::clone(callback)) as KeptAlive);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use eframe::egui::{self, epaint};

    use super::{DamageTracker, FrameTraces, MAX_AREAS, merged};

    fn rect(x: f32, y: f32, w: f32, h: f32) -> egui::Rect {
        egui::Rect::from_min_size(egui::pos2(x, y), egui::vec2(w, h))
    }

    fn filled(area: egui::Rect, color: egui::Color32) -> epaint::ClippedShape {
        let screen = rect(0.0, 0.0, 1000.0, 1000.0);
        epaint::ClippedShape::new(screen, epaint::Shape::rect_filled(area, 0.0, color))
    }

    fn traces(shapes: &[epaint::ClippedShape]) -> FrameTraces {
        let mut traces = FrameTraces::default();
        traces.add(shapes);
        traces
    }

    /// The damage of `after` following `before`, both painted.
    fn damage(before: &[epaint::ClippedShape], after: &[epaint::ClippedShape]) -> Vec<egui::Rect> {
        let mut tracker = DamageTracker::default();
        assert_eq!(tracker.next(traces(before), 1, 0), None, "the first frame is drawn whole");
        tracker.next(traces(after), 2, 1).unwrap_or_else(|| panic!("the previous frame was painted"))
    }

    #[test]
    fn every_field_that_decides_a_shapes_pixels_changes_its_fingerprint() {
        let print = |shape: epaint::Shape| {
            let screen = rect(0.0, 0.0, 100.0, 100.0);
            super::trace(&epaint::ClippedShape::new(screen, shape), &mut Vec::new()).fingerprint
        };
        let base = || epaint::RectShape::filled(rect(1.0, 2.0, 30.0, 40.0), 2.0, egui::Color32::RED);
        let reference = print(base().into());
        assert_eq!(print(base().into()), reference, "the same shape, the same fingerprint");
        let variants: [epaint::RectShape; 5] = [
            epaint::RectShape { blur_width: 1.0, ..base() },
            epaint::RectShape { corner_radius: 3.into(), ..base() },
            epaint::RectShape { stroke: egui::Stroke::new(1.0, egui::Color32::BLUE), ..base() },
            epaint::RectShape { angle: 0.1, ..base() },
            epaint::RectShape { rect: rect(1.0, 2.0, 30.0, 40.5), ..base() },
        ];
        for variant in variants {
            assert_ne!(print(variant.clone().into()), reference, "{variant:?}");
        }
        let circle = |radius| print(epaint::Shape::circle_filled(egui::pos2(5.0, 5.0), radius, egui::Color32::RED));
        assert_ne!(circle(3.0), circle(3.5));
        let line = |y| {
            print(epaint::Shape::line_segment([egui::pos2(0.0, 0.0), egui::pos2(9.0, y)], (1.0, egui::Color32::RED)))
        };
        assert_ne!(line(1.0), line(2.0));
    }

    #[test]
    fn only_the_shapes_that_differ_are_damaged() {
        let (red, blue) = (egui::Color32::RED, egui::Color32::BLUE);
        let a = [filled(rect(0.0, 0.0, 10.0, 10.0), red), filled(rect(100.0, 0.0, 10.0, 10.0), red)];
        assert_eq!(damage(&a, &a), Vec::<egui::Rect>::new(), "an identical frame redraws nothing");
        let hovered = [a[0].clone(), filled(rect(100.0, 0.0, 10.0, 10.0), blue)];
        assert_eq!(damage(&a, &hovered), vec![rect(100.0, 0.0, 10.0, 10.0)]);
        // A shape inserted before others damages only itself (the diff re-aligns).
        let mut inserted = vec![filled(rect(50.0, 50.0, 5.0, 5.0), blue)];
        inserted.extend(a.iter().cloned());
        assert_eq!(damage(&a, &inserted), vec![rect(50.0, 50.0, 5.0, 5.0)]);
        // Moved: where it was and where it is.
        let moved = [a[0].clone(), filled(rect(200.0, 0.0, 10.0, 10.0), red)];
        let mut areas = damage(&a, &moved);
        areas.sort_by(|p, q| p.min.x.total_cmp(&q.min.x));
        assert_eq!(areas, vec![rect(100.0, 0.0, 10.0, 10.0), rect(200.0, 0.0, 10.0, 10.0)]);
    }

    #[test]
    fn a_frame_after_one_not_painted_is_drawn_whole() {
        let a = [filled(rect(0.0, 0.0, 10.0, 10.0), egui::Color32::RED)];
        let mut tracker = DamageTracker::default();
        assert_eq!(tracker.next(traces(&a), 1, 0), None);
        assert!(tracker.next(traces(&a), 2, 1).is_some());
        // Plan 3 is never painted (the painter still reports 2).
        assert!(tracker.next(traces(&a), 3, 2).is_some());
        assert_eq!(tracker.next(traces(&a), 4, 2), None);
        tracker.reset();
        assert_eq!(tracker.next(traces(&a), 5, 4), None, "reset: drawn whole");
    }

    #[test]
    fn text_and_meshes_are_compared_by_what_they_paint() {
        let ctx = egui::Context::default();
        let mut shapes = Vec::new();
        let _ = ctx.run_ui(egui::RawInput::default(), |ui| {
            let galley = ui.painter().layout_no_wrap("label".into(), egui::FontId::default(), egui::Color32::WHITE);
            let text = |color| epaint::Shape::galley(egui::pos2(5.0, 5.0), galley.clone(), color);
            let mesh = || {
                let mut mesh = epaint::Mesh::default();
                mesh.add_colored_rect(rect(20.0, 20.0, 4.0, 4.0), egui::Color32::RED);
                epaint::Shape::mesh(mesh)
            };
            let screen = rect(0.0, 0.0, 100.0, 100.0);
            shapes = [text(egui::Color32::WHITE), text(egui::Color32::GRAY), mesh(), mesh()]
                .map(|shape| epaint::ClippedShape::new(screen, shape))
                .to_vec();
        });
        let print = |shapes: &[epaint::ClippedShape]| traces(shapes).traces[0].fingerprint;
        assert_ne!(print(&shapes[0..1]), print(&shapes[1..2]), "the text's colour counts");
        // Two meshes made apart with the same content are the same.
        assert_eq!(print(&shapes[2..3]), print(&shapes[3..4]));
    }

    #[test]
    fn merging_keeps_few_areas_and_does_not_join_far_ones() {
        // An L of two thin strips stays two areas (their box would be large).
        let strips = vec![rect(0.0, 0.0, 300.0, 10.0), rect(290.0, 0.0, 10.0, 700.0)];
        assert_eq!(merged(strips.clone()).len(), 2);
        // One inside another is joined.
        assert_eq!(
            merged(vec![rect(0.0, 0.0, 50.0, 50.0), rect(10.0, 10.0, 5.0, 5.0)]),
            vec![rect(0.0, 0.0, 50.0, 50.0)]
        );
        let many: Vec<egui::Rect> = (0..20).map(|i| rect(40.0 * i as f32, 0.0, 10.0, 10.0)).collect();
        let joined = merged(many.clone());
        assert!(joined.len() <= MAX_AREAS);
        for area in &many {
            assert!(joined.iter().any(|j| j.contains_rect(*area)), "{area:?} still covered");
        }
    }
}
