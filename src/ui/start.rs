//! Starting the editor: the checks before a window opens, and messages for
//! what stops it (no display, no GPU driver) in the user's terms.

use std::path::PathBuf;

use eframe::egui;

use super::EditorApp;

/// Why the editor could not start, in words for the user.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct StartError(String);

/// Opens the editor window on `preset` (or the last session's file); blocks until it closes.
pub fn run(preset: Option<PathBuf>) -> Result<(), StartError> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"].iter().any(|v| std::env::var_os(v).is_some_and(|d| !d.is_empty()));
    if !has_display {
        return Err(StartError(
            "no display: neither DISPLAY nor WAYLAND_DISPLAY is set. Without a display, `phongmix render` draws \
             a preset to a PNG; `xvfb-run -a phongmix` runs the editor on a virtual display"
                .to_owned(),
        ));
    }
    run_window(preset).map_err(|e| StartError(start_failure(&e.to_string())))
}

/// The editor's start-up failure in words for the user: the cause without
/// source locations, and for a missing GPU driver what to install.
fn start_failure(error: &str) -> String {
    let cause = without_source_paths(error);
    let lower = cause.to_lowercase();
    let gpu = ["surface", "adapter", "backend", "wgpu", "vulkan", "egl", "opengl"].iter().any(|w| lower.contains(w));
    if gpu {
        format!(
            "the editor could not start: no GPU driver could draw its window ({cause}). {}",
            crate::gpu::NO_DRIVER_HELP
        )
    } else {
        format!("the editor could not start: {cause}")
    }
}

/// Drops the ` at /path/to/file.rs:123:45` locations some errors carry.
fn without_source_paths(message: &str) -> String {
    message
        .split(' ')
        .filter(|word| !(word.contains(".rs:") && word.contains('/')))
        .collect::<Vec<_>>()
        .join(" ")
        .replace(" at :", ":")
        .replace(" at ", " ")
}

fn run_window(preset: Option<PathBuf>) -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1280.0, 800.0]).with_title("phongmix"),
        renderer: eframe::Renderer::Wgpu,
        // The editor's painter does not dither (see `gpu::UiPainter`); egui's
        // own frames (the first ones) match it.
        dithering: false,
        ..Default::default()
    };
    eframe::run_native("phongmix", options, Box::new(|cc| Ok(Box::new(EditorApp::new(cc, preset)))))
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_missing_driver_says_what_to_install() {
        let message = super::start_failure("Failed to create surface for any enabled backend: {}");
        assert!(message.contains("mesa-vulkan-drivers") && message.contains("WGPU_BACKEND=gl"), "{message}");
        assert!(!super::start_failure("window closed").contains("mesa"));
        let located = super::start_failure("oops at /home/x/src/main.rs:12:5");
        assert!(!located.contains("main.rs"), "{located}");
    }
}
