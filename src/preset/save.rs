//! Saving a preset with a single commit point.
//!
//! The mask, where anything is painted the paint layer, and where the scene
//! shades an imported model that model (as binary glTF) are written first,
//! each under a new name derived from its content (`NAME.mask-<hash>.png`,
//! `NAME.paint-<hash>.png`, `NAME.model-<hash>.glb`) that only the new
//! preset text references; then the preset text replaces the old one — that
//! rename is the commit. A crash before it leaves the old preset naming its
//! old, untouched files; a crash after it leaves the new preset naming its
//! complete new ones. Files no preset names any more (the old ones,
//! leftovers of a killed save) are removed after the commit and on the next
//! save or open. An empty paint layer writes no file.

use std::fs;
use std::path::{Path, PathBuf};

use super::PresetError;
use super::files::{FileSlot, MASK, MODEL, NORMAL_MAPS, PAINT, SLOTS};
use super::format::{FORMAT_VERSION, PresetFile, located, to_text};
use super::paths::stem;
use crate::fsio::{self, FileError, Writer};
use crate::mask::{BlendLayers, MaskError};
use crate::scene::Scene;

/// Longest file name most file systems allow, in bytes.
const MAX_NAME_BYTES: usize = 255;

/// Saves `scene` as `path` with `layers` beside it — its mask, and its paint
/// layer if anything is painted — with one commit point (see the module
/// docs). On failure the previous preset and its files are intact and the
/// error says which file failed.
pub fn save<'a>(path: &Path, scene: &Scene, layers: impl Into<BlendLayers<'a>>) -> Result<(), PresetError> {
    save_with(&mut Writer::default(), path, scene, layers)
}

/// [`save`] through a given writer (tests observe and fail its steps).
pub fn save_with<'a>(
    writer: &mut Writer,
    path: &Path,
    scene: &Scene,
    layers: impl Into<BlendLayers<'a>>,
) -> Result<(), PresetError> {
    let layers = layers.into();
    if let Err(invalid) = scene.validate() {
        return Err(PresetError::Invalid { path: path.to_owned(), problems: located("", invalid) });
    }
    let dest = fsio::resolve_destination(path).map_err(PresetError::Write)?;
    let old = referenced_files(&dest);
    let mask = Layer::new(&dest, MASK, layers.pattern.to_png());
    let paint = layers.painted().map(|p| Layer::new(&dest, PAINT, p.to_png()));
    let model = model_file(path, scene)?.map(|glb| Layer::new(&dest, MODEL, glb));
    let normal_maps: [Option<Layer>; 2] = [0, 1].map(|k| {
        let map = scene.materials[k].normal_map.map()?;
        Some(Layer::new(&dest, NORMAL_MAPS[k], map.to_png()))
    });
    let description = scene.description.clone();
    let file = PresetFile {
        version: FORMAT_VERSION,
        description,
        mask: mask.name(),
        paint: paint.as_ref().map(Layer::name),
        model: model.as_ref().map(Layer::name),
        normal_maps: normal_maps.each_ref().map(|layer| layer.as_ref().map(Layer::name)),
        scene: scene.clone(),
    };
    let text = to_text(&file).map_err(|e| PresetError::Encode { path: path.to_owned(), problem: e.to_string() })?;
    let files: Vec<&Layer> =
        std::iter::once(&mask).chain(&paint).chain(&model).chain(normal_maps.iter().flatten()).collect();
    for layer in &files {
        if !same_content(&layer.path, &layer.bytes) {
            writer.write(&layer.path, &layer.bytes).map_err(|e| PresetError::MaskWrite(MaskError::File(e)))?;
        }
    }
    writer.write(&dest, text.as_bytes()).map_err(PresetError::Write)?;
    let keep: Vec<&Path> = files.iter().map(|l| l.path.as_path()).collect();
    remove_unreferenced(writer, &dest, &keep, &old);
    Ok(())
}

/// The imported model `scene` names (its shape's, or the one its shape
/// memory holds), as the binary glTF a save writes beside the preset: the
/// preset keeps its own exact copy, wherever the model was imported from.
fn model_file(path: &Path, scene: &Scene) -> Result<Option<Vec<u8>>, PresetError> {
    let model = match &scene.shape {
        crate::scene::Shape::Model(m) => Some(m),
        _ => scene.shape_memory.model.as_ref(),
    };
    let Some(model) = model else { return Ok(None) };
    match model.model.get() {
        Some(stored) => Ok(Some(crate::model::export::to_glb(&stored.data))),
        None => Err(PresetError::Encode {
            path: path.to_owned(),
            problem: "the scene names a model but holds none (import it again)".to_owned(),
        }),
    }
}

/// One file a save writes beside the preset: where, and its bytes.
struct Layer {
    path: PathBuf,
    bytes: Vec<u8>,
}

impl Layer {
    fn new(preset: &Path, slot: FileSlot, bytes: Vec<u8>) -> Self {
        Self { path: fresh_path(preset, slot, &bytes), bytes }
    }

    fn name(&self) -> String {
        self.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
    }
}

/// The mask and paint files the preset now at `preset` names, if it is readable and valid.
pub(super) fn referenced_files(preset: &Path) -> Vec<PathBuf> {
    let Ok(text) = super::read_text(preset) else { return Vec::new() };
    let Ok(file) = super::parse_unvalidated(preset, &text) else { return Vec::new() };
    file.named_files().into_iter().filter_map(|(_, named)| super::mask_location(preset, named).ok()).collect()
}

/// Tidies the folder of the preset at `preset`, whose files `keep` loaded:
/// removes what killed saves left (their temporary files, and masks and
/// paint layers under this preset's saved names that no preset names).
/// Errors are ignored (a read-only folder simply stays as it is).
pub fn tidy_folder(preset: &Path, keep: &[&Path]) {
    remove_unreferenced(&mut Writer::default(), preset, keep, &[]);
}

/// Removes this preset's saved files other than `keep` that no other preset
/// in the folder names: every `STEM.mask-<hash>.png` and
/// `STEM.paint-<hash>.png` (only saves write those), and the older
/// `STEM.mask.png` / `STEM.paint.png` only when `old` (what the replaced text
/// named) has it, so a file the user put there is never taken.
fn remove_unreferenced(writer: &mut Writer, preset: &Path, keep: &[&Path], old: &[PathBuf]) {
    let dir = fsio::folder(preset);
    fsio::remove_stale_temporaries(dir);
    let Ok(entries) = fs::read_dir(dir) else { return };
    let stem = stem(preset);
    let kept = |name: &str| keep.iter().any(|k| k.file_name() == Some(std::ffi::OsStr::new(name)));
    let plain = |name: &str| SLOTS.iter().any(|s| name == format!("{stem}.{}.{}", s.tag, s.ext));
    let candidates: Vec<(PathBuf, String)> = entries
        .flatten()
        .map(|e| (e.path(), e.file_name().to_string_lossy().into_owned()))
        .filter(|(_, name)| !kept(name) && is_saved_file_name(&stem, name))
        .filter(|(path, name)| !plain(name) || old.iter().any(|o| same_file(o, path)))
        .collect();
    if candidates.is_empty() {
        return;
    }
    // A preset copied by hand may still name one of them: those stay.
    let others = other_preset_texts(dir, preset);
    for (path, name) in candidates {
        if !others.iter().any(|text| text.contains(&name)) {
            let _ = writer.remove(&path);
        }
    }
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (fs::canonicalize(a), fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// The texts of the other presets in `dir` (unreadable ones are skipped).
pub(super) fn other_preset_texts(dir: &Path, preset: &Path) -> Vec<String> {
    let this = preset.file_name();
    super::list(dir)
        .into_iter()
        .filter(|p| p.file_name() != this)
        .filter_map(|p| fsio::read_regular(&p, "preset", fsio::MAX_PRESET_BYTES).ok())
        .map(|bytes| String::from_utf8_lossy(&bytes).into_owned())
        .collect()
}

/// `STEM.TAG.EXT` (older saves, shipped files) or `STEM.TAG-<16 hex>[-N].EXT`
/// (this writer's names), for `mask.png`, `paint.png` and `model.glb`.
pub(super) fn is_saved_file_name(stem: &str, name: &str) -> bool {
    let Some(rest) = name.strip_prefix(stem) else { return false };
    SLOTS.iter().any(|&FileSlot { tag, ext, .. }| {
        if rest == format!(".{tag}.{ext}") {
            return true;
        }
        let Some(tag) = rest.strip_prefix(&format!(".{tag}-")).and_then(|r| r.strip_suffix(&format!(".{ext}"))) else {
            return false;
        };
        let (hash, counter) = tag.split_once('-').unwrap_or((tag, "0"));
        hash.len() == 16 && hash.chars().all(|c| c.is_ascii_hexdigit()) && counter.chars().all(|c| c.is_ascii_digit())
    })
}

/// A name `STEM.TAG-<hash>.EXT` for these bytes that no other file
/// occupies: the content hash, with a counter when a different file (or a
/// planted link) holds it.
fn fresh_path(preset: &Path, FileSlot { tag, ext, .. }: FileSlot, bytes: &[u8]) -> PathBuf {
    let hash = format!("{:016x}", fnv1a(bytes));
    let mut stem = stem(preset);
    let longest_suffix = ".".len() + tag.len() + "-".len() + 16 + "-99".len() + ".".len() + ext.len();
    while stem.len() + longest_suffix > MAX_NAME_BYTES {
        stem.pop();
    }
    let candidate = |k: usize| {
        let counter = if k == 0 { String::new() } else { format!("-{k}") };
        preset.with_file_name(format!("{stem}.{tag}-{hash}{counter}.{ext}"))
    };
    (0..100)
        .map(candidate)
        .find(|p| same_content(p, bytes) || fs::symlink_metadata(p).is_err())
        .unwrap_or(candidate(99))
}

/// True when `path` is a regular file (not a link) holding exactly `bytes`.
fn same_content(path: &Path, bytes: &[u8]) -> bool {
    let regular = fs::symlink_metadata(path).is_ok_and(|m| m.is_file() && m.len() == bytes.len() as u64);
    regular && fsio::read_regular(path, "saved file", bytes.len() as u64).is_ok_and(|old| old == bytes)
}

/// 64-bit FNV-1a: a content tag for mask file names (not a security hash).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

impl From<FileError> for PresetError {
    fn from(e: FileError) -> Self {
        Self::File(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saved_file_names_are_recognised_exactly() {
        for saved in ["a.mask.png", "a.mask-0123456789abcdef.png", "a.mask-0123456789abcdef-3.png", "a.paint.png"] {
            assert!(is_saved_file_name("a", saved), "{saved}");
        }
        assert!(is_saved_file_name("a", "a.paint-0123456789abcdef-12.png"));
        assert!(is_saved_file_name("a", "a.model-0123456789abcdef.glb"));
        assert!(!is_saved_file_name("a", "a.model-0123456789abcdef.png"), "a model is a .glb");
        for other in ["a.mask.mask.png", "ab.mask.png", "a.mask-xyz.png", "a.png", "shared.png", "a.paintx.png"] {
            assert!(!is_saved_file_name("a", other), "{other}");
        }
    }
}
