//! Crash recovery under SIGKILL: a child editor (egui_kittest, no GPU)
//! opens a preset of the user's and keeps editing it — shininess, strokes
//! on the paint layer, a colour — with recovery copies written as often as
//! they can be; the parent kills it at random moments. After each kill the
//! copy the next start would offer is a document the child actually had
//! (scene, mask and paint layer of one and the same state, never a mix), at
//! least as new as the last copy the child saw committed (its folder's
//! `current` naming it), and the user's own files are byte for byte what
//! they were.

use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use eframe::egui;
use egui_kittest::Harness;
use phongmix::editor::Document;
use phongmix::mask::{BlendMask, PaintLayer};
use phongmix::preset;
use phongmix::scene::Scene;
use phongmix::ui::{EditorApp, StrokeEvent};

const CHILD_DIR: &str = "PHONGMIX_RECOVERY_CRASH_CHILD";
const KILLS: usize = 32;
const PROGRESS: &str = "recovery-child:";

/// FNV-1a over everything a state is made of, a 64-bit word at a time.
fn fnv(hash: &mut u64, words: impl IntoIterator<Item = u64>) {
    for w in words {
        *hash = (*hash ^ w).wrapping_mul(0x100_0000_01b3);
    }
}

/// Unit values as their files hold them: clamped, scaled to 16 bits and
/// rounded, four to a word. An 8-bit mask PNG (values k / 255) reads back
/// as the same 16-bit numbers (k · 257), so a state and its copy read from
/// disk hash alike without an encode and decode per state.
fn stored(values: &[f32]) -> impl Iterator<Item = u64> + '_ {
    let quantize = |v: &f32| u64::from((v.clamp(0.0, 1.0) * 65535.0).round() as u16);
    values.chunks(4).map(move |c| c.iter().enumerate().fold(0, |w, (i, v)| w | quantize(v) << (16 * i)))
}

/// One document state, as its files hold it: the content's text and the
/// mask and paint layer as 16-bit numbers.
fn digest(content: &Scene, mask: &BlendMask, paint: &PaintLayer) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325;
    let text = ron::to_string(content).expect("a scene writes as RON");
    fnv(&mut hash, text.bytes().map(u64::from));
    fnv(&mut hash, stored(mask.values()));
    if paint.is_empty() {
        fnv(&mut hash, b"nothing painted".iter().copied().map(u64::from));
    } else {
        fnv(&mut hash, stored(paint.values().values()));
        fnv(&mut hash, stored(paint.coverage().values()));
    }
    hash
}

/// The state the document is in once the next frame has taken the panels'
/// edits: the working copy's content (its camera is view state), the mask
/// and the paint layer (strokes reach the document as they are painted).
/// Said before that frame, so no copy can be of a state not yet said.
fn state_of(app: &EditorApp) -> u64 {
    let content = Scene { camera: Default::default(), ..app.scene().clone() };
    digest(&content, app.mask(), app.paint_layer())
}

/// Edit number `i`: a shininess, a stroke across the paint layer, or a colour.
fn edit(harness: &mut Harness<'static, EditorApp>, i: usize) {
    let app = harness.state_mut();
    match i % 3 {
        0 => app.scene_mut().materials[0].shininess = 2.0 + i as f32,
        1 => {
            let (w, h) = (app.paint_layer().width() as f32, app.paint_layer().height() as f32);
            let y = h * (0.2 + 0.6 * ((i * 7) % 10) as f32 / 10.0);
            app.stroke(StrokeEvent::Begin((0.2 * w, y)));
            app.stroke(StrokeEvent::Move((0.35 * w, y + 0.05 * h)));
            app.stroke(StrokeEvent::End);
        }
        _ => app.scene_mut().materials[1].diffuse.y = (i % 17) as f32 / 17.0,
    }
}

/// What a state is, in words (for a failure's message).
fn summary(materials: &[phongmix::scene::Material; 2], paint: &PaintLayer) -> String {
    let covered: f32 = paint.coverage().values().iter().sum();
    format!("shininess={} diffuse.y={} covered={covered:.1}", materials[0].shininess, materials[1].diffuse.y)
}

/// The digest of the copy at `preset`, read from its files; None when a
/// file of it is gone (a newer copy was committed and this one removed
/// while it was being read).
fn copy_digest(preset: &Path) -> Option<u64> {
    let copy = preset::load(preset).ok()?;
    if copy.problems().count() > 0 {
        return None;
    }
    let document = Document::with_paint(&copy.scene, copy.mask, copy.paint, None);
    Some(digest(document.scene(), document.mask(), document.paint()))
}

/// Runs only inside the child: edits until killed, saying after each edit
/// which state the document is in, and whenever its recovery folder names a
/// new copy, which state that copy holds (read back from its files).
#[test]
fn child_editor() {
    let Some(dir) = std::env::var_os(CHILD_DIR).map(PathBuf::from) else { return };
    let root = dir.join("recovery");
    let mut harness = Harness::builder()
        .with_size(egui::vec2(900.0, 600.0))
        .with_step_dt(0.05)
        .build_eframe(move |cc| EditorApp::with_recovery_root(cc, None, root));
    harness.state_mut().set_autosave_timing(0.0, 0.0);
    assert!(harness.state_mut().open_path(&dir.join("mine").join("look.ron")));
    harness.step();
    let folder = harness.state().recovery_folder().expect("a recovery folder").to_owned();
    let mut out = std::io::stdout().lock();
    let mut named = String::new();
    for i in 0.. {
        edit(&mut harness, i);
        let app = harness.state();
        let summary = summary(&app.scene().materials, app.paint_layer());
        writeln!(out, "{PROGRESS} state {} {summary}", state_of(app)).expect("report");
        out.flush().expect("report");
        harness.step();
        for _ in 0..4 {
            let current = std::fs::read_to_string(folder.join("current")).unwrap_or_default();
            if !current.is_empty()
                && current != named
                && let Some(held) = copy_digest(&folder.join(&current).join("document.ron"))
            {
                writeln!(out, "{PROGRESS} copied {held}").expect("report");
                named = current;
            }
            out.flush().expect("report");
            std::thread::sleep(Duration::from_millis(4));
            harness.step();
        }
    }
}

/// What the child said before it was killed: its states in order, and the
/// state of the last copy it saw committed.
#[derive(Default)]
struct Heard {
    states: Vec<u64>,
    said: Vec<String>,
    last_copied: Option<u64>,
}

impl Heard {
    fn hear(&mut self, line: &str) {
        let mut words = line.split_whitespace();
        match (words.next(), words.next().and_then(|w| w.parse().ok())) {
            (Some("state"), Some(state)) => {
                self.states.push(state);
                self.said.push(line.to_owned());
            }
            (Some("copied"), Some(state)) => self.last_copied = Some(state),
            _ => {}
        }
    }
}

fn next(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

/// Runs a child in `dir` and kills it after `edits` edits and `pause` more.
/// (A line is heard from where its marker starts: the test harness writes
/// its own `test … ` before the child's first line, on the same line.)
fn kill_child(dir: &Path, edits: usize, pause: Duration) -> Heard {
    let test = crate::support::test_path(module_path!(), "child_editor");
    let mut child = Command::new(std::env::current_exe().expect("the test binary"))
        .args([test.as_str(), "--exact", "--nocapture", "--test-threads=1"])
        .env(CHILD_DIR, dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn the editing child");
    let mut lines = std::io::BufReader::new(child.stdout.take().expect("piped")).lines();
    let mut heard = Heard::default();
    while heard.states.len() < edits {
        let Some(Ok(line)) = lines.next() else { panic!("the child stopped: {:?}", child.wait()) };
        if let Some((_, rest)) = line.split_once(PROGRESS) {
            heard.hear(rest);
        }
    }
    std::thread::sleep(pause);
    child.kill().expect("SIGKILL");
    child.wait().expect("reap the child");
    // What it said before the kill that is still in the pipe.
    for line in lines.map_while(Result::ok) {
        if let Some((_, rest)) = line.split_once(PROGRESS) {
            heard.hear(rest);
        }
    }
    heard
}

fn files_of(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.path()).collect();
    files.sort();
    files.into_iter().map(|p| (p.clone(), std::fs::read(&p).unwrap())).collect()
}

#[test]
fn a_killed_editor_leaves_a_copy_of_a_state_it_had_never_older_than_its_last_copy() {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/glossy-sphere.ron");
    let loaded = preset::load(&shipped).unwrap();
    let mut rng = SystemTime::now().duration_since(UNIX_EPOCH).map_or(99, |d| d.as_nanos() as u64) | 1;
    let mut recovered_after_a_copy = 0;
    for run in 0..KILLS {
        let dir = crate::support::temp_dir(&format!("recovery-crash-{run}"));
        let mine = dir.join("mine");
        std::fs::create_dir_all(&mine).unwrap();
        preset::save(&mine.join("look.ron"), &loaded.scene, loaded.layers()).unwrap();
        let before = files_of(&mine);
        let edits = 2 + (next(&mut rng) % 14) as usize;
        let pause = Duration::from_millis(next(&mut rng) % 60);
        let heard = kill_child(&dir, edits, pause);
        assert_eq!(files_of(&mine), before, "run {run}: the user's own files are untouched");
        let offered = phongmix::preset::recovery::orphans(&dir.join("recovery"));
        assert!(offered.len() <= 1, "run {run}: one editor, one copy");
        let Some(orphan) = offered.first() else {
            assert!(heard.last_copied.is_none(), "run {run}: a finished copy was lost");
            continue;
        };
        let copy = orphan.load().unwrap_or_else(|e| panic!("run {run}: the copy reads whole: {e}"));
        assert_eq!(copy.problems().count(), 0, "run {run}: every file of the copy is whole");
        let state = copy_digest(orphan.document_path().expect("a committed copy")).expect("the copy reads whole");
        let at = heard.states.iter().rposition(|s| *s == state);
        let copied = summary(&copy.scene.materials, copy.paint.as_ref().unwrap_or(&PaintLayer::empty(1, 1)));
        let at = at.unwrap_or_else(|| {
            panic!("run {run}: the copy ({state} {copied}) is a state the editor had (never a mix): {:#?}", heard.said)
        });
        if let Some(copied) = heard.last_copied {
            let copied_at = heard.states.iter().rposition(|s| *s == copied);
            let copied_at = copied_at.unwrap_or_else(|| panic!("run {run}: the copy it saw was of a state it had"));
            assert!(
                at >= copied_at,
                "run {run}: the copy is state {at}, older than the last finished copy {copied_at}"
            );
            recovered_after_a_copy += 1;
        }
    }
    assert!(recovered_after_a_copy >= KILLS / 2, "most kills came after a finished copy: {recovered_after_a_copy}");
}
