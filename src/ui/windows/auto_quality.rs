//! Auto quality in the Accuracy window: the user states a goal (an error
//! target or a frame-time budget), the quality search measures whole
//! configurations in the background, the choice is applied as one undo
//! step, and the window says when the scene has changed enough since that
//! the choice is stale.

use eframe::egui;

use crate::accuracy::ladder::{Level, LevelResult};
use crate::accuracy::search::Goal;
use crate::mask::TexturesRevision;
use crate::scene::{Camera, Quality, Scene};
use crate::ui::windows::accuracy_panel::{AccuracyDesk, AccuracyPanel};
use crate::ui::work::Work;

/// How far the camera may move before a choice counts as stale: the
/// distance by this factor, the angles by [`STALE_ANGLE_DEG`].
const STALE_DISTANCE: f32 = 1.25;
/// See [`STALE_DISTANCE`].
const STALE_ANGLE_DEG: f32 = 15.0;

/// Which goal the user states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum GoalKind {
    /// An error target (FLIP mean).
    Error,
    /// A frame-time budget on this adapter.
    Time,
}

/// What the last search chose.
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    /// The configuration's name.
    pub name: String,
    /// Its FLIP mean against the reference.
    pub flip_mean: f32,
    /// Its frame time, ms.
    pub time_ms: f64,
    /// Whether it meets the goal (else it is the closest measured).
    pub met: bool,
    /// The goal searched for.
    pub goal: Goal,
}

/// The Auto quality state of the Accuracy window.
#[derive(Debug)]
pub struct AutoQuality {
    kind: GoalKind,
    target_flip: f32,
    budget_ms: f64,
    /// A finished search's choice, applied at the end of the frame.
    pending: Option<Level>,
    /// The closest configuration a search found when none met its goal:
    /// offered, never applied unasked.
    closest: Option<Level>,
    /// The last choice.
    pub last: Option<Choice>,
    /// The scene and layer revisions the last search measured.
    measured: Option<(Scene, TexturesRevision)>,
}

impl Default for AutoQuality {
    fn default() -> Self {
        Self {
            kind: GoalKind::Error,
            target_flip: 0.02,
            budget_ms: 16.0,
            pending: None,
            closest: None,
            last: None,
            measured: None,
        }
    }
}

impl AutoQuality {
    fn goal(&self) -> Goal {
        match self.kind {
            GoalKind::Error => Goal::TargetFlip(self.target_flip),
            GoalKind::Time => Goal::BudgetMs(self.budget_ms),
        }
    }

    /// Takes a finished run's outcome: a search's choice that meets its goal
    /// is kept to apply; when none does, the closest is only offered.
    pub(in crate::ui) fn finished(&mut self, search: Option<(Goal, Option<usize>, bool)>, results: &[LevelResult]) {
        let Some((goal, chosen, met)) = search else { return };
        let Some(r) = chosen.and_then(|k| results.get(k)) else { return };
        if met {
            (self.pending, self.closest) = (Some(r.level.clone()), None);
        } else {
            (self.pending, self.closest) = (None, Some(r.level.clone()));
        }
        self.last = Some(Choice { name: r.level.name.clone(), flip_mean: r.flip_mean, time_ms: r.time_ms, met, goal });
    }
}

/// The scene without what a choice sets and without the view: its quality,
/// the grid's resolution and the camera.
fn content(scene: &Scene) -> Scene {
    Scene {
        quality: Quality::default(),
        shape: scene.shape.clone().with_resolution(0, 0),
        camera: Camera::default(),
        description: String::new(),
        ..scene.clone()
    }
}

/// True when `a` and `b` differ at most in what a quality choice sets and in the view.
pub(in crate::ui) fn same_content(a: &Scene, b: &Scene) -> bool {
    content(a) == content(b)
}

/// True when the camera has moved far enough from `then` that what was
/// measured no longer describes the view.
fn moved_enough(then: &Camera, now: &Camera) -> bool {
    let ratio = now.distance / then.distance.max(1e-6);
    !(1.0 / STALE_DISTANCE..=STALE_DISTANCE).contains(&ratio)
        || (now.yaw_deg - then.yaw_deg).abs() > STALE_ANGLE_DEG
        || (now.pitch_deg - then.pitch_deg).abs() > STALE_ANGLE_DEG
        || (now.fov_y_deg - then.fov_y_deg).abs() > 1.0
        || (now.target - then.target).length() > 0.1 * then.distance
}

impl AccuracyDesk<'_> {
    /// The Auto quality row: the goal, Find and apply, and the last choice.
    pub(in crate::ui) fn auto_quality_section(&mut self, ui: &mut egui::Ui, ctx: &egui::Context) {
        let running = self.accuracy.is_running();
        let auto = &mut self.accuracy.auto;
        let mut start = false;
        ui.horizontal_wrapped(|ui| {
            ui.strong("Auto quality")
                .on_hover_text("Searches whole configurations (lighting, mesh, filter, MSAA, precision) for your goal");
            ui.radio_value(&mut auto.kind, GoalKind::Error, "error at most");
            ui.add_enabled(
                auto.kind == GoalKind::Error,
                egui::DragValue::new(&mut auto.target_flip).range(0.001..=1.0).speed(0.001).prefix("FLIP "),
            )
            .on_hover_text("The cheapest configuration whose FLIP error against the exact render is at most this");
            ui.radio_value(&mut auto.kind, GoalKind::Time, "best within");
            ui.add_enabled(
                auto.kind == GoalKind::Time,
                egui::DragValue::new(&mut auto.budget_ms).range(0.1..=1000.0).speed(0.1).suffix(" ms"),
            )
            .on_hover_text("The most accurate configuration whose frame time on this adapter is at most this");
            start = ui.add_enabled(!running, egui::Button::new("Find and apply")).clicked();
        });
        if start {
            let goal = self.accuracy.auto.goal();
            self.accuracy.auto.measured = Some((self.work.scene.clone(), self.work.textures_revision()));
            self.start_measuring(ctx, Some(goal));
        }
        let Some(choice) = self.accuracy.auto.last.clone() else { return };
        if choice.met {
            ui.label(format!(
                "Applied, meets {}: {} — FLIP {:.4}, {:.2} ms",
                choice.goal, choice.name, choice.flip_mean, choice.time_ms
            ));
        } else {
            ui.horizontal_wrapped(|ui| {
                ui.colored_label(
                    ui.visuals().warn_fg_color,
                    format!(
                        "Nothing measured meets {}; the closest is {} — FLIP {:.4}, {:.2} ms ({})",
                        choice.goal,
                        choice.name,
                        choice.flip_mean,
                        choice.time_ms,
                        if self.accuracy.auto.closest.is_some() { "not applied" } else { "applied as you asked" }
                    ),
                );
                if self.accuracy.auto.closest.is_some() && ui.button("Apply it anyway").clicked() {
                    self.accuracy.auto.pending = self.accuracy.auto.closest.take();
                }
            });
        }
        if self.auto_choice_is_stale() {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                "The scene or the view has changed enough since that this choice may no longer fit: find again.",
            );
        }
    }

    /// Applies a finished search's choice as one undo step of its own.
    pub(in crate::ui) fn apply_auto_choice(&mut self) {
        let Some(level) = self.accuracy.auto.pending.take() else { return };
        self.work.take_edits();
        self.apply_level(&level);
        self.work.document.edit_apart(&self.work.scene, self.work.now);
    }

    /// True when the last choice may no longer fit (see [`choice_is_stale`]).
    pub fn auto_choice_is_stale(&self) -> bool {
        choice_is_stale(self.accuracy, self.work)
    }

    /// Starts an Auto quality search for a FLIP target (for tests and scripts).
    pub fn find_quality_for_flip(&mut self, ctx: &egui::Context, target: f32) {
        self.accuracy.auto.kind = GoalKind::Error;
        self.accuracy.auto.target_flip = target;
        self.accuracy.auto.measured = Some((self.work.scene.clone(), self.work.textures_revision()));
        self.start_measuring(ctx, Some(Goal::TargetFlip(target)));
    }
}

/// True when the scene (other than what the choice set), its mask or
/// paint layer, or the view has changed enough since the search measured.
pub(in crate::ui) fn choice_is_stale(accuracy: &AccuracyPanel, work: &Work) -> bool {
    let Some((scene, revisions)) = &accuracy.auto.measured else { return false };
    accuracy.auto.last.is_some()
        && (!same_content(scene, &work.scene)
            || *revisions != work.textures_revision()
            || moved_enough(&scene.camera, &work.scene.camera))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_orbit_is_not_stale_and_a_zoom_is() {
        let then = Camera::default();
        let mut now = then;
        now.yaw_deg += 5.0;
        assert!(!moved_enough(&then, &now));
        now.distance *= 1.5;
        assert!(moved_enough(&then, &now));
        let mut turned = then;
        turned.pitch_deg -= 20.0;
        assert!(moved_enough(&then, &turned));
    }

    #[test]
    fn what_a_choice_sets_is_not_a_change_of_content() {
        let scene = Scene::default();
        let mut chosen = scene.clone();
        chosen.quality.msaa = 4;
        chosen.shape = chosen.shape.with_resolution(128, 12);
        assert_eq!(content(&scene), content(&chosen));
        chosen.materials[0].shininess = 3.0;
        assert_ne!(content(&scene), content(&chosen));
    }
}
