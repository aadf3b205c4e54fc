//! Crash safety: a child process saves a large preset in a loop and is killed
//! with SIGKILL at random moments; after every kill the files on disk are
//! complete and hold either the old or the new document — its scene, its
//! mask, its paint layer and its imported model (one document has neither)
//! from the same save. The durable order of every step is checked through
//! the writer's hook, not left to chance.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use phongmix::fsio::{Op, Writer};
use phongmix::mask::{BlendLayers, BlendMask, PaintLayer};
use phongmix::preset;
use phongmix::scene::{Scene, Shape};

const CHILD_DIR: &str = "PHONGMIX_CRASH_CHILD_DIR";
const KILLS: usize = 50;

/// One of the two documents: a scene, its mask, and a paint layer or none.
type Doc = (Scene, BlendMask, Option<PaintLayer>);

fn layers(doc: &Doc) -> BlendLayers<'_> {
    BlendLayers { pattern: &doc.1, paint: doc.2.as_ref() }
}

/// The two documents the child alternates between: large 16-bit masks so a
/// save takes long enough to be interrupted in the middle; the second also
/// has a paint layer and shades an imported model, the first neither (its
/// save removes the other's files).
fn documents() -> [Doc; 2] {
    let side = 768u32;
    let mask = |phase: f32| {
        let values = (0..side * side).map(|i| (i as f32 * 0.618_034 + phase).sin() * 0.5 + 0.5).collect();
        // As it reads back from its 16-bit PNG.
        let png = BlendMask::from_values(side, side, values).to_png();
        BlendMask::from_image(&image::load_from_memory(&png).expect("own PNG decodes"))
    };
    let mut b = Scene::default();
    let model =
        (phongmix::geometry::adopt_model(phongmix::geometry::model_samples::rounded_box(1.6, 0.25, 24))).shape();
    b.shape = Shape::Model(model);
    b.shape_memory.model = Some(model);
    b.materials[0].shininess = 12.5;
    b.texture_transform.scale.x = 77.0;
    let (w, h) = (1024u32, 64u32);
    let wave = |k: u32| (k as f32 * 0.37).sin() * 0.5 + 0.5;
    let values: Vec<f32> = (0..w * h).map(wave).collect();
    let coverages: Vec<f32> = (0..w * h).map(|k| wave(k * 7 + 3)).collect();
    let png = PaintLayer::from_straight(w, h, &values, &coverages).to_png();
    let paint = PaintLayer::decode_png(Path::new("paint"), &png).expect("own PNG decodes");
    [(Scene::default(), mask(0.0), None), (b, mask(1.0), Some(paint))]
}

/// Runs only inside the child process: saves forever until killed.
#[test]
fn child_saver() {
    let Some(dir) = std::env::var_os(CHILD_DIR) else { return };
    let path = PathBuf::from(dir).join("big.ron");
    let docs = documents();
    for i in 0.. {
        let doc = &docs[i % 2];
        preset::save(&path, &doc.0, layers(doc)).expect("save");
    }
}

/// A small xorshift generator: kill moments differ run to run.
fn next(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

/// Which document's scene, mask and paint layer are on disk.
fn which(path: &Path, docs: &[Doc; 2]) -> (usize, usize, usize) {
    let loaded = preset::load(path).unwrap_or_else(|e| panic!("the preset parses after a kill: {e}"));
    assert_eq!(loaded.mask_problem, None, "the mask is complete after a kill");
    assert_eq!(loaded.paint_problem, None, "the paint layer is complete after a kill");
    assert_eq!(loaded.model_problem, None, "the model is complete after a kill");
    let scene = docs.iter().position(|d| d.0 == loaded.scene).expect("the scene is the old or the new one");
    let mask = docs.iter().position(|d| d.1 == loaded.mask).expect("the mask is the old or the new one");
    let paint = docs.iter().position(|d| d.2 == loaded.paint).expect("the paint layer is the old or the new one");
    (scene, mask, paint)
}

#[test]
fn killed_saves_leave_the_old_or_the_new_file() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("crash-test");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.ron");
    let docs = documents();
    // Kill moments scale with how long one save takes here, so they land
    // both inside saves and between them on fast and slow disks alike.
    let started = std::time::Instant::now();
    preset::save(&path, &docs[0].0, layers(&docs[0])).unwrap();
    let save_ms = (started.elapsed().as_millis() as u64).max(10);
    let mut rng = SystemTime::now().duration_since(UNIX_EPOCH).map_or(88, |d| d.as_nanos() as u64) | 1;
    let mut seen = [0usize; 2];
    for _ in 0..KILLS {
        let mut child = Command::new(std::env::current_exe().unwrap())
            .args(["child_saver", "--exact", "--nocapture", "--test-threads=1"])
            .env(CHILD_DIR, &dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("spawn the saving child");
        std::thread::sleep(Duration::from_millis(40 + save_ms + next(&mut rng) % (4 * save_ms)));
        child.kill().expect("SIGKILL");
        child.wait().unwrap();
        let (scene, mask, paint) = which(&path, &docs);
        assert_eq!((scene, scene), (mask, paint), "the scene, the mask and the paint layer come from the same save");
        seen[scene] += 1;
    }
    assert!(seen[0] > 0 && seen[1] > 0, "the child really saved between kills: {seen:?}");
}

/// Every file is synced before its rename, every rename is followed by a
/// sync of its folder before anything else happens, and the preset's rename
/// (the commit) comes after the mask and the paint layer are durable; old
/// files go only after it — in both directions (adding a paint layer, and
/// dropping it, which removes its file).
#[test]
fn saves_take_their_steps_in_durable_order() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("durable-order");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("doc.ron");
    let docs = documents();
    preset::save(&path, &docs[0].0, layers(&docs[0])).unwrap();
    for (k, doc) in [(1, &docs[1]), (0, &docs[0])] {
        check_durable_order(&path, doc);
        assert_eq!(which(&path, &docs), (k, k, k));
    }
}

fn check_durable_order(path: &Path, doc: &Doc) {
    let mut log = Vec::new();
    let mut writer = Writer::with_hook(|op| {
        log.push(op.clone());
        Ok(())
    });
    preset::save_with(&mut writer, path, &doc.0, layers(doc)).unwrap();
    drop(writer);
    let names: Vec<String> = log.iter().map(|op| format!("{op:?}")).collect();
    let position = |want: &dyn Fn(&Op) -> bool| log.iter().position(want).unwrap_or_else(|| panic!("{names:#?}"));
    let is_preset = |p: &Path| p == path;
    let commit = position(&|op| matches!(op, Op::Rename { dest } if is_preset(dest)));
    let images = log.iter().enumerate().filter(|(_, op)| matches!(op, Op::Rename { dest } if !is_preset(dest)));
    let has_model = matches!(doc.0.shape, Shape::Model(_));
    let expected = 1 + usize::from(doc.2.is_some()) + usize::from(has_model);
    assert_eq!(images.clone().count(), expected, "mask, paint layer and model written: {names:#?}");
    assert!(images.clone().all(|(k, _)| k < commit), "the images are in place before the commit: {names:#?}");
    for (k, op) in log.iter().enumerate() {
        match op {
            Op::Rename { dest } => {
                let synced = log[..k].iter().rposition(|o| matches!(o, Op::SyncFile { dest: d } if d == dest));
                let written = log[..k].iter().rposition(|o| matches!(o, Op::Write { dest: d } if d == dest));
                assert!(
                    synced > written && written.is_some(),
                    "{dest:?}: fsync after write, before rename: {names:#?}"
                );
                assert!(
                    matches!(log.get(k + 1), Some(Op::SyncDir { .. })),
                    "folder fsync right after the rename: {names:#?}"
                );
            }
            Op::Remove { .. } => assert!(k > commit + 1, "old files go only after the commit is durable: {names:#?}"),
            _ => {}
        }
    }
    let removed = log.iter().filter(|op| matches!(op, Op::Remove { .. })).count();
    assert!(removed >= 1, "the old files are removed: {names:#?}");
}
