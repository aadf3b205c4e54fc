//! What goes in and out of files and the command line: presets, their
//! grammar and fuzzing, crash-safe saves, hostile input, model import and
//! its limits, mask assets, and the `phongmix` CLI. One test binary (see
//! docs/testing.md, "Where a test goes").

#[path = "../support/mod.rs"]
mod support;

mod cli;
mod export;
mod field_table;
mod fuzz_crashers;
mod gltf_accessors;
mod hostile_input;
mod light_format;
mod mask_asset;
mod model_import;
mod model_limits;
mod model_nodes;
mod model_presets;
mod normal_maps;
mod obj_grammar;
mod preset_crash;
mod preset_fuzz;
mod preset_grammar;
mod presets;
