//! Preset thumbnails kept on disk between sessions, by content: the key is
//! a hash of everything the thumbnail shows (the scene, its mask and paint
//! layer, the model's and normal maps' content keys), its size in pixels
//! and this build of the program, so an edited preset, another screen
//! scale or a new build renders afresh and nothing else does. A browser
//! whose thumbnails are all here starts no GPU device for them.
//!
//! The cache is best effort: a file that cannot be read, decoded or is of
//! another size is a miss, and a write that fails is forgotten (the
//! thumbnail was still shown). Writes are atomic, so two editors sharing
//! the folder never read half a file.

use std::hash::{DefaultHasher, Hash, Hasher};
use std::io::Cursor;
use std::path::PathBuf;
use std::sync::OnceLock;

use crate::fsio;
use crate::preset::LoadedPreset;
use crate::scene::Shape;

/// The largest cache file read back (a 4 × thumbnail is well under it).
const MAX_FILE_BYTES: u64 = 4 << 20;
/// Files kept; past this the oldest go when a new one is written.
const MAX_FILES: usize = 512;

/// A folder of rendered thumbnails, one PNG per key.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ThumbnailCache {
    dir: PathBuf,
    limit: usize,
}

impl ThumbnailCache {
    /// A cache in `dir` (created when the first thumbnail is written).
    pub fn new(dir: PathBuf) -> Self {
        Self { dir, limit: MAX_FILES }
    }

    /// The user's cache: `$XDG_CACHE_HOME/phongmix/thumbnails` (else
    /// `~/.cache/…`) on Linux and the BSDs, `thumbnails/` in the editor's
    /// data folder elsewhere; None where neither is known.
    pub fn user() -> Option<Self> {
        let xdg = std::env::var_os("XDG_CACHE_HOME").map(PathBuf::from).filter(|p| p.is_absolute());
        let unix = cfg!(all(unix, not(target_os = "macos")));
        let home_cache = || std::env::home_dir().map(|home| home.join(".cache"));
        let root = if unix { xdg.or_else(home_cache).map(|c| c.join("phongmix")) } else { None };
        let root = root.or_else(|| eframe::storage_dir("phongmix"))?;
        Some(Self::new(root.join("thumbnails")))
    }

    fn path(&self, key: u64) -> PathBuf {
        self.dir.join(format!("{key:016x}.png"))
    }

    /// The thumbnail stored under `key`, if it is there, whole and `size` pixels.
    pub fn get(&self, key: u64, size: (u32, u32)) -> Option<image::RgbaImage> {
        let bytes = fsio::read_regular(&self.path(key), "thumbnail", MAX_FILE_BYTES).ok()?;
        let reader = image::ImageReader::with_format(Cursor::new(&bytes), image::ImageFormat::Png);
        if reader.into_dimensions().ok()? != size {
            return None;
        }
        let image = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png).ok()?;
        Some(image.to_rgba8())
    }

    /// Stores `image` under `key` (atomically; a failure is ignored), and
    /// removes the oldest files past the limit ([`MAX_FILES`]).
    pub fn put(&self, key: u64, image: &image::RgbaImage) {
        let mut png = Vec::new();
        if image.write_to(&mut Cursor::new(&mut png), image::ImageFormat::Png).is_err()
            || std::fs::create_dir_all(&self.dir).is_err()
        {
            return;
        }
        if fsio::Writer::default().write(&self.path(key), &png).is_ok() {
            self.prune();
        }
    }

    fn prune(&self) {
        let Ok(entries) = std::fs::read_dir(&self.dir) else { return };
        let mut files: Vec<(std::time::SystemTime, PathBuf)> = entries
            .flatten()
            .filter(|e| e.path().extension().is_some_and(|x| x == "png"))
            .filter_map(|e| Some((e.metadata().ok()?.modified().ok()?, e.path())))
            .collect();
        if files.len() <= self.limit {
            return;
        }
        files.sort();
        for (_, path) in &files[..files.len() - self.limit] {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// The key of `loaded`'s thumbnail at `size` pixels: equal presets (to
/// the texel) at one size give one key in one build of the program.
pub fn key(loaded: &LoadedPreset, size: (u32, u32)) -> u64 {
    let mut hasher = DefaultHasher::new();
    program_identity().hash(&mut hasher);
    size.hash(&mut hasher);
    let scene = &loaded.scene;
    ron::to_string(scene).unwrap_or_default().hash(&mut hasher);
    if let Shape::Model(model) = &scene.shape {
        model.model.key().hash(&mut hasher);
    }
    scene.materials.iter().for_each(|m| m.normal_map.image.key().hash(&mut hasher));
    texels(&mut hasher, loaded.mask.values());
    if let Some(paint) = loaded.paint.as_ref().filter(|p| !p.is_empty()) {
        texels(&mut hasher, paint.values().values());
        texels(&mut hasher, paint.coverage().values());
    }
    hasher.finish()
}

fn texels(hasher: &mut DefaultHasher, values: &[f32]) {
    values.len().hash(hasher);
    hasher.write(bytemuck::cast_slice(values));
}

/// This build of the program: its executable's size and modification time
/// (a rebuilt or updated editor renders its thumbnails afresh).
fn program_identity() -> (u64, u128) {
    static IDENTITY: OnceLock<(u64, u128)> = OnceLock::new();
    *IDENTITY.get_or_init(|| {
        let meta = std::env::current_exe().and_then(std::fs::metadata).ok();
        let modified = meta.as_ref().and_then(|m| m.modified().ok());
        let since = modified.and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok());
        (meta.map_or(0, |m| m.len()), since.map_or(0, |d| d.as_nanos()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mask::BlendMask;
    use crate::scene::Scene;

    fn preset(scene: Scene, mask: BlendMask) -> LoadedPreset {
        LoadedPreset::without_paint(scene, mask, PathBuf::from("look.mask.png"))
    }

    fn temp_cache(name: &str) -> ThumbnailCache {
        let dir = std::env::temp_dir().join(format!("phongmix-thumbs-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        ThumbnailCache::new(dir)
    }

    #[test]
    fn the_key_follows_what_the_thumbnail_shows() {
        let base = preset(Scene::default(), BlendMask::default());
        let k = key(&base, (96, 72));
        assert_eq!(k, key(&preset(Scene::default(), BlendMask::default()), (96, 72)), "equal content, equal key");
        assert_ne!(k, key(&base, (192, 144)), "another size");
        let mut scene = Scene::default();
        scene.materials[1].shininess += 1.0;
        assert_ne!(k, key(&preset(scene, BlendMask::default()), (96, 72)), "a material");
        let mut mask = BlendMask::default();
        mask.values_mut()[7] = 1.0 - mask.values()[7];
        assert_ne!(k, key(&preset(Scene::default(), mask), (96, 72)), "one texel of the mask");
        let described = Scene { description: "another text".into(), ..Scene::default() };
        assert_eq!(k, key(&preset(described, BlendMask::default()), (96, 72)), "the description is not drawn");
    }

    #[test]
    fn a_stored_thumbnail_reads_back_and_anything_else_is_a_miss() {
        let cache = temp_cache("roundtrip");
        let image = image::RgbaImage::from_fn(12, 9, |x, y| image::Rgba([x as u8 * 20, y as u8 * 25, 7, 255]));
        assert!(cache.get(1, (12, 9)).is_none(), "nothing stored yet");
        cache.put(1, &image);
        assert_eq!(cache.get(1, (12, 9)).as_ref(), Some(&image));
        assert!(cache.get(1, (24, 18)).is_none(), "another size is a miss");
        std::fs::write(cache.path(2), b"\x89PNG truncated").unwrap();
        assert!(cache.get(2, (12, 9)).is_none(), "a broken file is a miss");
        std::fs::create_dir_all(cache.path(3)).unwrap();
        assert!(cache.get(3, (12, 9)).is_none(), "a folder in the file's place is a miss");
        cache.put(3, &image);
        assert!(cache.get(3, (12, 9)).is_none(), "and cannot be written over");
    }

    #[test]
    fn an_unwritable_cache_is_forgotten() {
        let blocked = temp_cache("blocked");
        std::fs::write(&blocked.dir, b"a file where the folder would be").unwrap();
        let image = image::RgbaImage::new(4, 3);
        blocked.put(5, &image);
        assert!(blocked.get(5, (4, 3)).is_none());
        let _ = std::fs::remove_file(&blocked.dir);
    }

    #[test]
    fn the_oldest_files_go_past_the_limit() {
        let cache = ThumbnailCache { limit: 5, ..temp_cache("prune") };
        let image = image::RgbaImage::new(2, 2);
        for k in 0..8 {
            cache.put(k, &image);
        }
        let count = std::fs::read_dir(&cache.dir).unwrap().count();
        assert_eq!(count, 5);
        assert!(cache.get(7, (2, 2)).is_some(), "the newest stays");
        let _ = std::fs::remove_dir_all(&cache.dir);
    }
}
