//! Recovery copies of unsaved work, so a crash, an OOM kill or a power cut
//! loses at most the last few seconds.
//!
//! Each running editor claims a folder of its own under the recovery root
//! (`<pid>-<start nanoseconds>`), holds an exclusive lock on its `lock`
//! file for as long as it runs (the operating system drops the lock when
//! the process dies, however it dies), and writes each copy as a new
//! *generation*: a folder `g<N>` holding the document as a preset (through
//! [`super::save`]: scene, mask, paint layer, model, one commit point) and
//! `meta.ron` (the document's file, its title, when). The file `current`,
//! replaced atomically last, names the newest complete generation; older
//! ones are removed after it. A crash at any moment leaves `current`
//! naming a whole generation — never a mix of two.
//!
//! On start, the folders whose lock can be taken belong to editors that no
//! longer run: they are the [`Orphan`]s offered back. An orphan's lock is
//! held while it is offered, so two editors starting together never offer
//! (or discard) the same copy.

use std::fs::{self, File};
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

use super::{LoadedPreset, PresetError};
use crate::fsio::{self, FileError, Writer, shown};
use crate::mask::SceneTextures;
use crate::scene::Scene;

/// The lock file each editor holds in its own recovery folder.
const LOCK: &str = "lock";
/// The file naming the newest complete generation.
const CURRENT: &str = "current";
/// The document's preset in a generation.
const DOCUMENT: &str = "document.ron";
/// What the copy is of, in a generation.
const META: &str = "meta.ron";
/// Largest `current` or `meta.ron` read back.
const MAX_META_BYTES: u64 = 64 * 1024;

/// Why recovery copies could not be kept or read.
#[derive(Debug, thiserror::Error)]
pub enum RecoveryError {
    /// The recovery folder could not be made or locked.
    #[error("recovery folder `{}`: {source}", shown(path))]
    Folder {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file of the copy could not be written or read.
    #[error("recovery copy: {0}")]
    File(#[from] FileError),
    /// The document could not be written as a preset.
    #[error("recovery copy: {0}")]
    Preset(#[from] PresetError),
    /// A file of the copy is not what a copy holds.
    #[error("recovery copy `{}`: {problem}", shown(path))]
    Broken {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        problem: String,
    },
}

/// What a recovery copy is of.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecoveryMeta {
    /// The document's own file (None: untitled).
    pub document: Option<PathBuf>,
    /// The window title the editor showed.
    pub title: String,
    /// When the copy was taken, in milliseconds since the Unix epoch.
    pub saved_unix_ms: u64,
}

/// An immutable view of the document to copy: the scene (a clone) and its
/// images (the copy-on-write bundle: no pixel is copied to take it).
#[derive(Clone)]
pub struct Snapshot {
    /// The working copy (content and camera).
    pub scene: Scene,
    /// The pattern and the paint layer.
    pub textures: SceneTextures,
    /// What the copy is of.
    pub meta: RecoveryMeta,
}

impl Snapshot {
    /// A snapshot of `scene` and `textures`, of the file `document` shown as `title`, taken now.
    pub fn new(scene: Scene, textures: SceneTextures, document: Option<PathBuf>, title: String) -> Self {
        let saved_unix_ms = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_millis() as u64);
        Self { scene, textures, meta: RecoveryMeta { document, title, saved_unix_ms } }
    }

    /// The snapshot with pixels of its own (see [`SceneTextures::detached`]):
    /// a worker calls it first, so the editor's next stroke copies nothing.
    pub fn detached(self) -> Self {
        Self { textures: self.textures.detached(), ..self }
    }
}

/// This editor's own recovery folder, locked while it runs.
#[derive(Debug)]
pub struct RecoveryFolder {
    dir: PathBuf,
    _lock: File,
    generation: u64,
}

fn folder_error(path: &Path) -> impl FnOnce(std::io::Error) -> RecoveryError + '_ {
    move |source| RecoveryError::Folder { path: path.to_owned(), source }
}

/// Opens `dir`'s lock file and takes its lock without waiting: None while
/// another process (or another claim in this one) holds it.
fn try_lock(dir: &Path) -> Result<Option<File>, RecoveryError> {
    let path = dir.join(LOCK);
    let file = File::options().create(true).truncate(false).write(true).open(&path).map_err(folder_error(&path))?;
    match file.try_lock() {
        Ok(()) => Ok(Some(file)),
        Err(fs::TryLockError::WouldBlock) => Ok(None),
        Err(fs::TryLockError::Error(e)) => Err(folder_error(&path)(e)),
    }
}

impl RecoveryFolder {
    /// Claims a new folder for this editor under `root` (made if missing).
    pub fn claim(root: &Path) -> Result<Self, RecoveryError> {
        let nanos = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        let dir = root.join(format!("{}-{nanos}", std::process::id()));
        fs::create_dir_all(&dir).map_err(folder_error(&dir))?;
        let lock = try_lock(&dir)?.ok_or_else(|| {
            folder_error(&dir)(std::io::Error::new(std::io::ErrorKind::WouldBlock, "locked by another editor"))
        })?;
        Ok(Self { dir, _lock: lock, generation: 0 })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Writes `snapshot` as the newest copy (see the module docs); the
    /// previous copy stays the current one until this one is whole.
    pub fn write(&mut self, snapshot: &Snapshot) -> Result<(), RecoveryError> {
        self.write_with(&mut Writer::default(), snapshot)
    }

    /// [`RecoveryFolder::write`] through a given writer (tests fail its steps).
    pub fn write_with(&mut self, writer: &mut Writer, snapshot: &Snapshot) -> Result<(), RecoveryError> {
        let name = format!("g{}", self.generation + 1);
        let generation = self.dir.join(&name);
        fs::create_dir_all(&generation).map_err(folder_error(&generation))?;
        let meta = ron::ser::to_string_pretty(&snapshot.meta, Default::default())
            .map_err(|e| RecoveryError::Broken { path: generation.join(META), problem: e.to_string() })?;
        writer.write(&generation.join(META), meta.as_bytes())?;
        super::save::save_with(writer, &generation.join(DOCUMENT), &snapshot.scene, snapshot.textures.layers())?;
        writer.write(&self.dir.join(CURRENT), name.as_bytes())?;
        self.generation += 1;
        self.remove_generations_but(Some(&name));
        Ok(())
    }

    /// Removes every copy (the document has no unsaved changes any more);
    /// the folder and its lock stay for the next copy.
    pub fn clear(&mut self) {
        let _ = fs::remove_file(self.dir.join(CURRENT));
        self.remove_generations_but(None);
    }

    /// Removes the folder (a clean quit): nothing is left to recover.
    pub fn remove(self) {
        let _ = fs::remove_dir_all(&self.dir);
    }

    fn remove_generations_but(&self, keep: Option<&str>) {
        let Ok(entries) = fs::read_dir(&self.dir) else { return };
        for entry in entries.flatten() {
            let name = entry.file_name();
            let name = name.to_string_lossy();
            if name.starts_with('g') && Some(name.as_ref()) != keep && entry.path().is_dir() {
                let _ = fs::remove_dir_all(entry.path());
            }
        }
    }
}

/// A recovery copy left by an editor that no longer runs, locked while it
/// is offered; dropping it releases the lock and keeps the copy.
#[derive(Debug)]
pub struct Orphan {
    dir: PathBuf,
    _lock: File,
    /// The copy's document preset, read from `current` once when found (the
    /// folder is locked meanwhile, so it cannot change).
    document: Result<PathBuf, RecoveryError>,
    /// What the copy is of, or why it cannot be read.
    pub meta: Result<RecoveryMeta, RecoveryError>,
}

impl Orphan {
    /// The folder the copy is in.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The copy's document preset, if the folder names a whole generation.
    pub fn document_path(&self) -> Result<&Path, &RecoveryError> {
        self.document.as_deref()
    }

    /// Reads the copy's document, fully checked like any preset.
    pub fn load(&self) -> Result<LoadedPreset, RecoveryError> {
        let broken = |e: &RecoveryError| RecoveryError::Broken { path: self.dir.join(CURRENT), problem: e.to_string() };
        Ok(super::load(self.document_path().map_err(broken)?)?)
    }

    /// Removes the copy (the user discarded it, or it is restored and saved).
    pub fn discard(self) {
        let _ = fs::remove_dir_all(&self.dir);
    }
}

/// The document preset of the generation `dir`'s `current` names.
fn current_document(dir: &Path) -> Result<PathBuf, RecoveryError> {
    let current = dir.join(CURRENT);
    let name = fsio::read_regular(&current, "recovery copy", MAX_META_BYTES)?;
    let name = String::from_utf8(name).unwrap_or_default();
    let valid = name.len() > 1 && name.starts_with('g') && name[1..].bytes().all(|b| b.is_ascii_digit());
    if !valid {
        return Err(RecoveryError::Broken { path: current, problem: "does not name a copy".to_owned() });
    }
    Ok(dir.join(name).join(DOCUMENT))
}

fn read_meta(dir: &Path, document: &Path) -> Result<RecoveryMeta, RecoveryError> {
    let path = document.parent().unwrap_or(dir).join(META);
    let bytes = fsio::read_regular(&path, "recovery copy", MAX_META_BYTES)?;
    let text = String::from_utf8_lossy(&bytes);
    ron::from_str(&text).map_err(|e| RecoveryError::Broken { path, problem: e.to_string() })
}

/// The copies under `root` whose editors no longer run, newest first; each
/// stays locked (offered to this editor only) until dropped or discarded.
/// A folder with no copy (an editor that died before its first) is removed.
pub fn orphans(root: &Path) -> Vec<Orphan> {
    let Ok(entries) = fs::read_dir(root) else { return Vec::new() };
    let mut found: Vec<Orphan> = entries
        .flatten()
        .filter(|e| e.path().is_dir())
        .filter_map(|entry| {
            let dir = entry.path();
            let lock = try_lock(&dir).ok()??;
            if !dir.join(CURRENT).exists() {
                // No whole copy: the editor died before its first, or after a save.
                let _ = fs::remove_dir_all(&dir);
                return None;
            }
            let document = current_document(&dir);
            let meta = match &document {
                Ok(doc) => read_meta(&dir, doc),
                Err(e) => Err(RecoveryError::Broken { path: dir.join(CURRENT), problem: e.to_string() }),
            };
            Some(Orphan { dir, _lock: lock, document, meta })
        })
        .collect();
    found.sort_by_key(|o| std::cmp::Reverse(o.meta.as_ref().map_or(0, |m| m.saved_unix_ms)));
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mask::{BlendMask, PaintLayer};

    fn root(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("phongmix-recovery-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        dir
    }

    fn snapshot(shininess: f32, beta: f32) -> Snapshot {
        let mut scene = Scene::default();
        scene.materials[0].shininess = shininess;
        let textures = SceneTextures::new(BlendMask::filled(8, 8, beta), PaintLayer::empty(4, 4));
        Snapshot::new(scene, textures, Some(PathBuf::from("/somewhere/doc.ron")), "doc.ron".to_owned())
    }

    #[test]
    fn a_copy_is_read_back_whole_and_only_the_newest_generation_stays() {
        let root = root("whole");
        let mut folder = RecoveryFolder::claim(&root).unwrap();
        folder.write(&snapshot(10.0, 0.25)).unwrap();
        folder.write(&snapshot(20.0, 0.75)).unwrap();
        let generations: Vec<_> = fs::read_dir(folder.dir()).unwrap().flatten().filter(|e| e.path().is_dir()).collect();
        assert_eq!(generations.len(), 1, "older generations are removed");
        assert!(orphans(&root).is_empty(), "a running editor's copy is never offered");
        drop(folder);
        let found = orphans(&root);
        assert_eq!(found.len(), 1);
        let meta = found[0].meta.as_ref().unwrap();
        assert_eq!((meta.title.as_str(), meta.document.as_deref()), ("doc.ron", Some(Path::new("/somewhere/doc.ron"))));
        let loaded = found[0].load().unwrap();
        assert_eq!(loaded.scene.materials[0].shininess, 20.0);
        assert!((loaded.mask.values()[0] - 0.75).abs() <= 1.0 / 65535.0, "16-bit PNG");
        found.into_iter().for_each(Orphan::discard);
        assert!(orphans(&root).is_empty());
    }

    #[test]
    fn a_copy_cut_short_leaves_the_previous_one_current() {
        let root = root("cut");
        let mut folder = RecoveryFolder::claim(&root).unwrap();
        folder.write(&snapshot(10.0, 0.25)).unwrap();
        // The write of `current` (the commit) fails: the new generation is not named.
        let mut writer = Writer::with_hook(|op| match op {
            fsio::Op::Rename { dest } if dest.ends_with(CURRENT) => Err(std::io::Error::other("power cut")),
            _ => Ok(()),
        });
        assert!(folder.write_with(&mut writer, &snapshot(99.0, 0.5)).is_err());
        drop(folder);
        let found = orphans(&root);
        assert_eq!(found[0].load().unwrap().scene.materials[0].shininess, 10.0);
    }

    #[test]
    fn two_editors_never_take_each_others_copy() {
        let root = root("two");
        let mut a = RecoveryFolder::claim(&root).unwrap();
        let mut b = RecoveryFolder::claim(&root).unwrap();
        a.write(&snapshot(1.0, 0.0)).unwrap();
        b.write(&snapshot(2.0, 0.0)).unwrap();
        assert!(orphans(&root).is_empty(), "both still run");
        drop(a);
        let offered = orphans(&root);
        assert_eq!(offered.len(), 1);
        assert_eq!(offered[0].load().unwrap().scene.materials[0].shininess, 1.0);
        assert!(orphans(&root).is_empty(), "an offered copy is locked by the editor offering it");
        drop(offered);
        assert_eq!(orphans(&root).len(), 1, "dropping the offer keeps the copy");
        b.clear();
        drop(b);
        assert_eq!(orphans(&root).len(), 1, "a cleared folder has nothing to offer and is removed");
        assert_eq!(fs::read_dir(&root).unwrap().count(), 1);
    }

    #[test]
    fn a_corrupt_copy_is_offered_as_broken() {
        let root = root("corrupt");
        let mut folder = RecoveryFolder::claim(&root).unwrap();
        folder.write(&snapshot(1.0, 0.0)).unwrap();
        let document = current_document(folder.dir()).unwrap();
        fs::write(&document, b"PresetFile(version: 8, \xff garbage").unwrap();
        fs::write(document.with_file_name(META), b"not ron at all (").unwrap();
        drop(folder);
        let found = orphans(&root);
        assert!(found[0].meta.is_err());
        assert!(found[0].load().is_err());
        let dir = root.join("garbage-current");
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join(CURRENT), b"../../etc").unwrap();
        let found = orphans(&root);
        let broken = found.iter().find(|o| o.dir() == dir).unwrap();
        assert!(matches!(broken.document_path(), Err(RecoveryError::Broken { .. })));
    }

    #[test]
    fn an_unwritable_root_is_an_error_not_a_crash() {
        let file = root("unwritable");
        fs::create_dir_all(file.parent().unwrap()).unwrap();
        fs::write(&file, b"a file where the folder should be").unwrap();
        let e = RecoveryFolder::claim(&file.join("recovery")).unwrap_err();
        assert!(e.to_string().contains("recovery folder"), "{e}");
        assert!(orphans(&file).is_empty());
    }
}
