//! What the editor says: the banner across the viewport (errors and
//! warnings, until dismissed or solved) and the status bar's short
//! confirmation ("Saved FILE", for a few seconds). Every room reports here.

use eframe::egui;

use crate::ui::files::Banner;

/// How long a confirmation such as "Saved FILE" shows.
const NOTICE_SECONDS: f64 = 4.0;

/// The banner, the confirmation and the drawing problem the banner shows.
#[derive(Default)]
pub(in crate::ui) struct Messages {
    pub(in crate::ui) banner: Option<Banner>,
    /// A short confirmation in the status bar and when it disappears.
    notice: Option<(String, f64)>,
    /// The drawing problem the banner shows (to clear it when it is gone).
    shown_problem: Option<String>,
}

impl Messages {
    /// Shows `error` in the banner (the scene stays as it is); returns false, for `… => say.error(e)`.
    pub(in crate::ui) fn error(&mut self, error: impl std::fmt::Display) -> bool {
        self.banner = Some(Banner { message: error.to_string(), is_error: true });
        false
    }

    /// Shows `message` in the banner as a warning.
    pub(in crate::ui) fn warn(&mut self, message: String) {
        self.banner = Some(Banner { message, is_error: false });
    }

    /// A short confirmation in the status bar, from `now` for a few seconds.
    pub(in crate::ui) fn notify(&mut self, now: f64, message: String) {
        self.notice = Some((message, now + NOTICE_SECONDS));
    }

    /// The status bar's confirmation, while it shows.
    pub(in crate::ui) fn notice(&self) -> Option<&str> {
        self.notice.as_ref().map(|(message, _)| message.as_str())
    }

    /// The confirmation to show at `now` and when it goes (None once it has gone).
    pub(in crate::ui) fn notice_at(&mut self, now: f64) -> Option<(&str, f64)> {
        if self.notice.as_ref().is_some_and(|(_, until)| now >= *until) {
            self.notice = None;
        }
        self.notice.as_ref().map(|(message, until)| (message.as_str(), *until))
    }

    /// The status bar's confirmation and the banner: what the editor says now.
    pub(in crate::ui) fn said(&self) -> (Option<String>, Option<Banner>) {
        (self.notice().map(str::to_owned), self.banner.clone())
    }

    /// Shows why the scene's mesh is not the one on screen (over the memory
    /// budget, or beyond the device's limits) in the banner, whole, and
    /// clears that banner once the problem is gone.
    pub(in crate::ui) fn show_problem(&mut self, problem: Option<String>) {
        if problem == self.shown_problem {
            return;
        }
        if let Some(message) = &problem {
            self.banner = Some(Banner { message: message.clone(), is_error: true });
        } else if self.banner.as_ref().map(|b| &b.message) == self.shown_problem.as_ref() {
            self.banner = None;
        }
        self.shown_problem = problem;
    }

    /// The banner, over the bottom of the viewport `rect`: a message never
    /// takes layout space, so it never shrinks the view or moves it under
    /// the user.
    pub(in crate::ui) fn show_banner(&mut self, ui: &egui::Ui, rect: egui::Rect) {
        let Some(banner) = &self.banner else { return };
        let color = if banner.is_error { ui.visuals().error_fg_color } else { ui.visuals().warn_fg_color };
        let mut close = false;
        let width = (rect.width() - 16.0).max(80.0);
        egui::Area::new(egui::Id::unique("banner"))
            .pivot(egui::Align2::LEFT_BOTTOM)
            .fixed_pos(rect.left_bottom() + egui::vec2(8.0, -8.0))
            .order(egui::Order::Middle)
            .show(ui.ctx(), |ui| {
                ui.set_max_width(width);
                egui::Frame::popup(ui.style()).fill(ui.visuals().extreme_bg_color).inner_margin(6.0).show(ui, |ui| {
                    ui.set_max_width(width - 12.0);
                    ui.horizontal(|ui| {
                        close = ui.button("Dismiss").clicked();
                        ui.add(egui::Label::new(egui::RichText::new(&banner.message).color(color)).wrap());
                    });
                });
            });
        if close {
            self.banner = None;
        }
    }
}
