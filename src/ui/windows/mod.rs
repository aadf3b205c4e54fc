//! The editor's windows beside the main view: the accuracy ladder and its
//! plot, Auto quality, image export, the pixel inspector and the renderer's statistics.

pub(in crate::ui) mod accuracy_panel;
pub(in crate::ui) mod accuracy_plot;
pub(in crate::ui) mod auto_quality;
pub(in crate::ui) mod debug;
pub(in crate::ui) mod export;
pub(in crate::ui) mod inspector;

/// The windows room: the Accuracy window's panel, the image export and
/// whether Help → Keyboard shortcuts is open.
#[derive(Default)]
pub(in crate::ui) struct Windows {
    pub(in crate::ui) accuracy: accuracy_panel::AccuracyPanel,
    pub(in crate::ui) export: export::ImageExport,
    pub(in crate::ui) show_shortcuts: bool,
    pub(in crate::ui) inspector: inspector::PixelInspector,
}
