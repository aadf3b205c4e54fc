//! Driving the editor in tests: a settled harness, the viewport's pixels, dropped files.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use image::RgbaImage;
use phongmix::ui::EditorApp;

/// The editor as the binary starts it (no preset, no stored session),
/// settled. Its browser thumbnails are kept in this test process's own
/// cache, as the binary keeps them in the user's: the first editor renders
/// them, the others read them back.
pub fn editor() -> Harness<'static, EditorApp> {
    editor_sized(1100.0, 720.0)
}

/// [`editor`] in a window of `width` × `height` points.
pub fn editor_sized(width: f32, height: f32) -> Harness<'static, EditorApp> {
    let mut harness = Harness::builder()
        .with_size(egui::vec2(width, height))
        .with_step_dt(0.05)
        .with_max_steps(24)
        .with_render_every_step(true)
        .renderer(crate::support::renderer::KeptTargetRenderer::new())
        .build_eframe(|cc| app(cc, recovery_root()));
    settle(&mut harness);
    harness
}

/// The editor a test harness starts: copies kept under `recovery_root`,
/// this test process's own "My presets" folder and thumbnail cache — set
/// before its first frames, so no thumbnail is made for another folder or
/// cache (the browser would wait for that worker's render to end).
pub fn app(cc: &mut eframe::CreationContext<'_>, recovery_root: PathBuf) -> EditorApp {
    let mut app = EditorApp::with_recovery_root(cc, None, recovery_root);
    app.set_presets_dir(presets_dir());
    app.set_thumbnail_cache(Some(thumbnail_cache()));
    app
}

/// The thumbnail cache of this test process (empty when it starts).
pub fn thumbnail_cache() -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| crate::support::temp_dir(&format!("thumbnail-cache-{}", std::process::id()))).clone()
}

/// A fresh recovery folder for one editor of this test process (never the user's own).
pub fn recovery_root() -> PathBuf {
    static COUNTER: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("recovery-{}-{n}", std::process::id()))
}

/// A fresh "My presets" folder for this test process (never the user's own).
pub fn presets_dir() -> PathBuf {
    static COUNTER: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("my-presets-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// Steps until the preset browser's thumbnails and any file being read have
/// arrived and nothing asks for a repaint.
pub fn settle(harness: &mut Harness<'static, EditorApp>) {
    harness.step();
    let start = Instant::now();
    while harness.state().thumbnails_pending() || harness.state().loading_pending() {
        assert!(start.elapsed() < Duration::from_secs(60), "thumbnails never arrived");
        std::thread::sleep(Duration::from_millis(5));
        harness.step();
    }
    harness.run();
}

/// A file dropped on the window.
#[derive(Debug)]
pub struct Dropped(pub PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// Drops `path` onto the editor window and lets it react.
pub fn drop_file(harness: &mut Harness<'static, EditorApp>, path: &Path) {
    harness.input_mut().dropped_files.push(Arc::new(Dropped(path.to_owned())));
    settle(harness);
}

/// The viewport's pixels from a full render of the window.
pub fn viewport_pixels(harness: &mut Harness<'static, EditorApp>) -> RgbaImage {
    let rect = harness.get_by_label("3D viewport").rect();
    let image = harness.render().unwrap_or_else(|e| panic!("render: {e}"));
    let ppp = harness.ctx.pixels_per_point();
    let (x, y) = ((rect.min.x * ppp) as u32, (rect.min.y * ppp) as u32);
    let (w, h) = ((rect.width() * ppp) as u32, (rect.height() * ppp) as u32);
    image::imageops::crop_imm(&image, x, y, w, h).to_image()
}

/// Presses the left button at `from`, drags to `to` in eight steps and releases.
pub fn drag(harness: &mut Harness<'static, EditorApp>, from: egui::Pos2, to: egui::Pos2) {
    harness.hover_at(from);
    harness.drag_at(from);
    harness.step();
    for k in 1..=8 {
        harness.hover_at(from + (to - from) * (k as f32 / 8.0));
        harness.step();
    }
    harness.drop_at(to);
    harness.step();
}

/// Answers the built-in file dialog that is open: goes to `folder`, types
/// `name` and presses `verb` ("Open" or "Save").
pub fn answer_built_in_dialog(harness: &mut Harness<'static, EditorApp>, folder: &Path, name: &str, verb: &str) {
    harness.get_by_label("Folder").set_text_value_accesskit(folder.to_str().expect("a UTF-8 folder"));
    harness.get_by_label("Folder").focus();
    harness.run();
    harness.key_press(egui::Key::Enter);
    harness.run();
    harness.get_by_label("File name").set_text_value_accesskit(name);
    harness.run();
    harness.get_by_label(verb).click();
}
