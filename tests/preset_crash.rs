//! Crash safety: a child process saves a large preset in a loop and is killed
//! with SIGKILL at random moments; after every kill the files on disk are
//! complete and hold either the old or the new document — its scene and its
//! mask from the same save. The durable order of every step is checked
//! through the writer's hook, not left to chance.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use phongmix::fsio::{Op, Writer};
use phongmix::mask::BlendMask;
use phongmix::preset;
use phongmix::scene::Scene;

const CHILD_DIR: &str = "PHONGMIX_CRASH_CHILD_DIR";
const KILLS: usize = 50;

/// The two documents the child alternates between: large 16-bit masks so a
/// save takes long enough to be interrupted in the middle.
fn documents() -> [(Scene, BlendMask); 2] {
    let side = 768u32;
    let mask = |phase: f32| {
        let values = (0..side * side).map(|i| (i as f32 * 0.618_034 + phase).sin() * 0.5 + 0.5).collect();
        // As it reads back from its 16-bit PNG.
        let png = BlendMask::from_values(side, side, values).to_png();
        BlendMask::from_image(&image::load_from_memory(&png).expect("own PNG decodes"))
    };
    let mut b = Scene::default();
    b.materials[0].shininess = 12.5;
    b.texture_transform.scale.x = 77.0;
    [(Scene::default(), mask(0.0)), (b, mask(1.0))]
}

/// Runs only inside the child process: saves forever until killed.
#[test]
fn child_saver() {
    let Some(dir) = std::env::var_os(CHILD_DIR) else { return };
    let path = PathBuf::from(dir).join("big.ron");
    let docs = documents();
    for i in 0.. {
        let (scene, mask) = &docs[i % 2];
        preset::save(&path, scene, mask).expect("save");
    }
}

/// A small xorshift generator: kill moments differ run to run.
fn next(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

fn which(path: &Path, docs: &[(Scene, BlendMask); 2]) -> (usize, usize) {
    let loaded = preset::load(path).unwrap_or_else(|e| panic!("the preset parses after a kill: {e}"));
    assert_eq!(loaded.mask_problem, None, "the mask is complete after a kill");
    let scene = docs.iter().position(|(s, _)| *s == loaded.scene).expect("the scene is the old or the new one");
    let mask = docs.iter().position(|(_, m)| *m == loaded.mask).expect("the mask is the old or the new one");
    (scene, mask)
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
    preset::save(&path, &docs[0].0, &docs[0].1).unwrap();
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
        let (scene, mask) = which(&path, &docs);
        assert_eq!(scene, mask, "the scene and the mask come from the same save");
        seen[scene] += 1;
    }
    assert!(seen[0] > 0 && seen[1] > 0, "the child really saved between kills: {seen:?}");
}

/// Every file is synced before its rename, every rename is followed by a
/// sync of its folder before anything else happens, and the preset's rename
/// (the commit) comes after the mask is durable; old masks go only after it.
#[test]
fn saves_take_their_steps_in_durable_order() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("durable-order");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("doc.ron");
    let docs = documents();
    preset::save(&path, &docs[0].0, &docs[0].1).unwrap();
    let mut log = Vec::new();
    let mut writer = Writer::with_hook(|op| {
        log.push(op.clone());
        Ok(())
    });
    preset::save_with(&mut writer, &path, &docs[1].0, &docs[1].1).unwrap();
    drop(writer);
    let names: Vec<String> = log.iter().map(|op| format!("{op:?}")).collect();
    let position = |want: &dyn Fn(&Op) -> bool| log.iter().position(want).unwrap_or_else(|| panic!("{names:#?}"));
    let is_preset = |p: &Path| p == path;
    let commit = position(&|op| matches!(op, Op::Rename { dest } if is_preset(dest)));
    let mask_rename = position(&|op| matches!(op, Op::Rename { dest } if !is_preset(dest)));
    assert!(mask_rename < commit, "the mask is in place before the commit: {names:#?}");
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
    assert!(log.iter().any(|op| matches!(op, Op::Remove { .. })), "the old mask is removed: {names:#?}");
    let (scene, mask) = which(&path, &docs);
    assert_eq!((scene, mask), (1, 1));
}
