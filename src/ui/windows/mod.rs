//! The editor's windows beside the main view: the accuracy ladder and its
//! plot, Auto quality, image export, and the renderer's statistics.

pub(in crate::ui) mod accuracy_panel;
pub(in crate::ui) mod accuracy_plot;
pub(in crate::ui) mod auto_quality;
pub(in crate::ui) mod debug;
pub(in crate::ui) mod export;
