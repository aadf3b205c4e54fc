//! Crash safety: a child process saves a large preset in a loop and is killed
//! with SIGKILL at random moments; after every kill the files on disk are
//! complete and hold either the old or the new document — its scene, its
//! mask, its paint layer and its imported model (one document has neither)
//! from the same save. The durable order of every step is checked through
//! the writer's hook, not left to chance.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use phongmix::fsio::{Op, Writer};
use phongmix::mask::{BlendLayers, BlendMask, PaintLayer};
use phongmix::preset;
use phongmix::scene::{Scene, Shape};

const CHILD_DIR: &str = "PHONGMIX_CRASH_CHILD_DIR";
const KILLS: usize = 50;
/// The child's progress lines start with this.
const PROGRESS: &str = "crash-child:";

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
        BlendMask::from_image(&image::load_from_memory(&png).expect("own PNG decodes")).expect("fits")
    };
    let mut b = Scene::default();
    let model = phongmix::scene::ModelShape::of(&phongmix::geometry::adopt_model(
        phongmix::geometry::model_samples::rounded_box(1.6, 0.25, 24),
    ));
    b.shape = Shape::Model(model.clone());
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

/// Runs only inside the child process: saves forever until killed, saying
/// on its standard output when each save begins and ends, so the parent
/// times its kills by the child's own progress, not by a clock.
#[test]
fn child_saver() {
    use std::io::Write;
    let Some(dir) = std::env::var_os(CHILD_DIR) else { return };
    let path = PathBuf::from(dir).join("big.ron");
    let docs = documents();
    let mut out = std::io::stdout().lock();
    for i in 0.. {
        let doc = &docs[i % 2];
        writeln!(out, "{PROGRESS} begin {i}").and_then(|()| out.flush()).expect("report progress");
        preset::save(&path, &doc.0, layers(doc)).expect("save");
        writeln!(out, "{PROGRESS} end {i}").and_then(|()| out.flush()).expect("report progress");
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

/// One line of the child's progress: `(begin, i)`; `None` at its end of output.
fn progress(lines: &mut impl Iterator<Item = std::io::Result<String>>) -> Option<(bool, usize)> {
    for line in lines.by_ref() {
        let line = line.ok()?;
        let Some(rest) = line.strip_prefix(PROGRESS) else { continue };
        let mut words = rest.split_whitespace();
        let begin = words.next() == Some("begin");
        return Some((begin, words.next()?.parse().ok()?));
    }
    None
}

/// Starts a saving child and kills it a random moment into its save number
/// `target` (1 or 2: the first save has finished, so the old document on
/// disk is whole); the moment is a random fraction of how long the child's
/// previous save took, so kills land inside saves however loaded the machine is.
fn kill_during_save(dir: &Path, target: usize, fraction: f64) {
    use std::io::BufRead;
    let test = crate::support::test_path(module_path!(), "child_saver");
    let mut child = Command::new(std::env::current_exe().expect("the test binary"))
        .args([test.as_str(), "--exact", "--nocapture", "--test-threads=1"])
        .env(CHILD_DIR, dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn the saving child");
    let mut lines = std::io::BufReader::new(child.stdout.take().expect("piped")).lines();
    let mut began = Instant::now();
    let mut last_save = Duration::ZERO;
    loop {
        match progress(&mut lines) {
            Some((true, i)) if i == target => break,
            Some((true, _)) => began = Instant::now(),
            Some((false, _)) => last_save = began.elapsed(),
            None => panic!("the saving child stopped before save {target}: {:?}", child.wait()),
        }
    }
    std::thread::sleep(last_save.mul_f64(fraction));
    child.kill().expect("SIGKILL");
    child.wait().expect("reap the child");
}

#[test]
fn killed_saves_leave_the_old_or_the_new_file() {
    let dir = crate::support::temp_dir("crash-test");
    let path = dir.join("big.ron");
    let docs = documents();
    preset::save(&path, &docs[0].0, layers(&docs[0])).unwrap();
    let mut rng = SystemTime::now().duration_since(UNIX_EPOCH).map_or(88, |d| d.as_nanos() as u64) | 1;
    let mut seen = [0usize; 2];
    for _ in 0..KILLS {
        let target = 1 + (next(&mut rng) % 2) as usize;
        let fraction = (next(&mut rng) % 1000) as f64 / 1000.0 * 1.1;
        kill_during_save(&dir, target, fraction);
        let (scene, mask, paint) = which(&path, &docs);
        assert_eq!((scene, scene), (mask, paint), "the scene, the mask and the paint layer come from the same save");
        seen[scene] += 1;
    }
    assert!(seen[0] > 0 && seen[1] > 0, "the kills landed both before and after saves committed: {seen:?}");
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
    // Each file the saved text names (the preset's one list of its files) is one of them.
    let text = std::fs::read_to_string(path).unwrap();
    let saved = preset::parse(path, &text).unwrap();
    assert_eq!(saved.named_files().len(), expected, "{names:#?}");
    for (slot, name) in saved.named_files() {
        let renamed = images.clone().any(|(_, op)| matches!(op, Op::Rename { dest } if dest.ends_with(name)));
        assert!(renamed, "the {} `{name}` is written before the commit: {names:#?}", slot.what);
    }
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

/// Runs only inside the child process: the two saves the strace test watches.
#[test]
fn durable_saver() {
    let Some(dir) = std::env::var_os(TRACED_DIR) else { return };
    let path = PathBuf::from(dir).join("doc.ron");
    let docs = documents();
    for doc in [&docs[1], &docs[0]] {
        preset::save(&path, &doc.0, layers(doc)).expect("save");
    }
}

const TRACED_DIR: &str = "PHONGMIX_TRACED_SAVE_DIR";

/// One system call of the trace that touches the test's folder.
#[derive(Debug)]
enum Call {
    /// `fsync` or `fdatasync` of the file or folder at this path.
    Sync(String),
    /// A rename from the first path to the second.
    Rename(String, String),
    /// A removal.
    Unlink(String),
}

/// The calls of an `strace -f -y -s 4096` log, in order, that succeeded and
/// name something inside `dir`.
fn traced_calls(log: &str, dir: &str) -> Vec<Call> {
    let quoted = |args: &str| -> Vec<String> { args.split('"').skip(1).step_by(2).map(str::to_string).collect() };
    let mut calls = Vec::new();
    for line in log.lines() {
        let Some((head, result)) = line.rsplit_once(" = ") else { continue };
        if !result.starts_with('0') {
            continue;
        }
        let call = head.split_whitespace().skip(1).collect::<Vec<_>>().join(" ");
        let Some((name, args)) = call.split_once('(') else { continue };
        let call = match name {
            "fsync" | "fdatasync" => {
                args.split_once('<').map(|(_, p)| Call::Sync(p.trim_end_matches([')', '>']).into()))
            }
            "rename" | "renameat" | "renameat2" => match &quoted(args)[..] {
                [from, to, ..] => Some(Call::Rename(from.clone(), to.clone())),
                _ => None,
            },
            "unlink" | "unlinkat" => quoted(args).first().map(|p| Call::Unlink(p.clone())),
            _ => None,
        };
        let ours = |p: &String| p.starts_with(dir);
        match call {
            Some(Call::Sync(p)) if ours(&p) => calls.push(Call::Sync(p)),
            Some(Call::Rename(a, b)) if ours(&b) => calls.push(Call::Rename(a, b)),
            Some(Call::Unlink(p)) if ours(&p) => calls.push(Call::Unlink(p)),
            _ => {}
        }
    }
    calls
}

/// The durable order as the kernel saw it, not as the writer says it took
/// it: the saves run under `strace` and the real `fsync`, `rename` and
/// `unlink` calls are checked — every temporary file synced before its
/// rename, every rename and removal followed by a sync of the folder before
/// the next change, the preset's rename (the commit) after every other file
/// is durable, and removals only after the commit is.
#[test]
fn the_kernel_sees_each_file_synced_before_its_rename_and_the_folder_after() {
    let dir = crate::support::temp_dir("durable-strace");
    let dir_text = dir.to_str().expect("an ASCII target folder").to_string();
    let path = dir.join("doc.ron");
    let docs = documents();
    preset::save(&path, &docs[0].0, layers(&docs[0])).unwrap();
    let log_path = dir.with_extension("strace");
    let test = crate::support::test_path(module_path!(), "durable_saver");
    let status = Command::new("strace")
        .args([
            "-f",
            "-qq",
            "-y",
            "-s",
            "4096",
            "-e",
            "trace=fsync,fdatasync,rename,renameat,renameat2,unlink,unlinkat",
        ])
        .arg("-o")
        .arg(&log_path)
        .arg(std::env::current_exe().expect("the test binary"))
        .args([test.as_str(), "--exact", "--test-threads=1"])
        .env(TRACED_DIR, &dir)
        .stdout(std::process::Stdio::null())
        .status()
        .expect("strace (scripts/test installs it)");
    assert!(status.success(), "the traced saves failed");
    assert_eq!(which(&path, &docs), (0, 0, 0));
    let log = std::fs::read_to_string(&log_path).expect("the strace log");
    let calls = traced_calls(&log, &dir_text);
    let text = format!("{calls:#?}");
    let is_dir_sync = |c: &Call| matches!(c, Call::Sync(p) if *p == dir_text);
    let renames: Vec<usize> = (0..calls.len()).filter(|&k| matches!(calls[k], Call::Rename(..))).collect();
    assert_eq!(renames.len(), 4 + 2, "two saves: mask, paint layer, model and preset, then mask and preset: {text}");
    for (k, call) in calls.iter().enumerate() {
        let next_change =
            calls[k + 1..].iter().position(|c| !matches!(c, Call::Sync(_))).map_or(calls.len(), |n| k + 1 + n);
        match call {
            Call::Rename(from, _) => {
                let synced = calls[..k].iter().any(|c| matches!(c, Call::Sync(p) if p == from));
                assert!(synced, "{from} synced before its rename: {text}");
                let folder = calls[k + 1..next_change].iter().any(is_dir_sync);
                assert!(folder, "the folder synced after renaming {from}: {text}");
            }
            Call::Unlink(p) => {
                assert!(
                    calls[k + 1..next_change].iter().any(is_dir_sync),
                    "the folder synced after removing {p}: {text}"
                );
            }
            Call::Sync(_) => {}
        }
    }
    let preset_text = path.to_str().expect("ASCII").to_string();
    let is_commit = |k: usize| matches!(&calls[k], Call::Rename(_, to) if *to == preset_text);
    assert_eq!(renames.iter().filter(|&&k| is_commit(k)).count(), 2, "one commit per save: {text}");
    for (n, &k) in renames.iter().enumerate() {
        // Every image's rename is followed by its save's commit before anything is removed.
        let next_commit = renames[n..].iter().copied().find(|&r| is_commit(r)).unwrap_or(calls.len());
        let removed_first = (k..next_commit).any(|u| matches!(calls[u], Call::Unlink(_)));
        assert!(!removed_first, "nothing removed between an image's rename and its commit: {text}");
    }
    for k in (0..calls.len()).filter(|&k| matches!(calls[k], Call::Unlink(_))) {
        let last_rename = renames.iter().copied().rfind(|&r| r < k);
        assert!(last_rename.is_some_and(is_commit), "an old file is removed only after the commit: {text}");
    }
    assert!(
        calls.iter().any(|c| matches!(c, Call::Unlink(_))),
        "the second save removes the paint layer and model: {text}"
    );
}
