//! Never losing work: recovery copies written while the document has
//! unsaved changes, offered back after the editor stopped (restore, save
//! as, discard, broken copies), an unwritable recovery folder, two editors
//! at once, and the document following its file on disk.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use phongmix::preset;
use phongmix::preset::recovery::{RecoveryFolder, Snapshot};
use phongmix::ui::{EditorApp, RecoveryChoice};

use crate::support::editor::settle;

fn temp_dir(name: &str) -> PathBuf {
    crate::support::temp_dir(&format!("editor-recovery-{name}"))
}

/// An editor keeping its copies under `root`, with a short idle time.
fn editor_on(root: &Path) -> Harness<'static, EditorApp> {
    let root = root.to_owned();
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1100.0, 720.0))
        .with_step_dt(0.05)
        .with_max_steps(24)
        .build_eframe(move |cc| crate::support::editor::app(cc, root));
    harness.state_mut().set_autosave_timing(0.1, 5.0);
    settle(&mut harness);
    harness
}

/// A preset of the user's to open: the shipped glossy sphere, saved in `dir`.
fn user_preset(dir: &Path) -> PathBuf {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/glossy-sphere.ron");
    let loaded = preset::load(&shipped).unwrap();
    let path = dir.join("look.ron");
    preset::save(&path, &loaded.scene, loaded.layers()).unwrap();
    path
}

/// The preset of the editor's own newest copy, once it is written (steps meanwhile).
fn wait_for_copy(harness: &mut Harness<'static, EditorApp>) -> PathBuf {
    let start = Instant::now();
    loop {
        std::thread::sleep(Duration::from_millis(20));
        harness.step();
        if let Some(dir) = harness.state().recovery_folder()
            && let Ok(generation) = std::fs::read_to_string(dir.join("current"))
        {
            return dir.join(generation).join("document.ron");
        }
        assert!(start.elapsed() < Duration::from_secs(30), "no recovery copy was written");
    }
}

/// The banner's message ("" without one).
fn banner_text(harness: &Harness<'static, EditorApp>) -> String {
    harness.state().banner().map(|b| b.message.clone()).unwrap_or_default()
}

/// Steps until no copy is being written.
fn wait_idle(harness: &mut Harness<'static, EditorApp>) {
    let start = Instant::now();
    while harness.state().recovery_writing() {
        assert!(start.elapsed() < Duration::from_secs(30), "the copy never finished");
        std::thread::sleep(Duration::from_millis(10));
        harness.step();
    }
    harness.step();
}

#[test]
fn an_unsaved_edit_is_copied_after_a_pause_and_saving_removes_the_copy() {
    let (dir, root) = (temp_dir("copy"), temp_dir("copy-root"));
    let path = user_preset(&dir);
    let mut harness = editor_on(&root);
    assert!(harness.state_mut().open_path(&path));
    settle(&mut harness);
    assert!(harness.state().recovery_folder().is_some_and(|f| !f.join("current").exists()), "nothing unsaved yet");
    harness.state_mut().scene_mut().materials[0].shininess = 33.0;
    let copy = wait_for_copy(&mut harness);
    let copied = preset::load(&copy).unwrap();
    assert_eq!(copied.scene.materials[0].shininess, 33.0);
    let meta = std::fs::read_to_string(copy.with_file_name("meta.ron")).unwrap();
    assert!(meta.contains("look.ron"), "the copy names its document: {meta}");
    assert!(!copy.starts_with(&dir), "copies are never beside the user's files");

    assert!(harness.state_mut().save_to(&path));
    wait_idle(&mut harness);
    let folder = harness.state().recovery_folder().unwrap().to_owned();
    assert!(!folder.join("current").exists(), "Save removes the copy");
    assert_eq!(std::fs::read_dir(&folder).unwrap().count(), 1, "only the lock is left: {folder:?}");
}

/// Leaves a copy of an edited `look.ron` under `root`, as an editor that was killed would.
fn killed_editor_copy(root: &Path, dir: &Path) -> (PathBuf, phongmix::scene::Scene) {
    let path = user_preset(dir);
    let mut harness = editor_on(root);
    assert!(harness.state_mut().open_path(&path));
    settle(&mut harness);
    harness.state_mut().scene_mut().materials[1].shininess = 44.0;
    harness.state_mut().fill_layer(0.7);
    wait_for_copy(&mut harness);
    wait_idle(&mut harness);
    let scene = harness.state().scene().clone();
    // Dropped without a clean quit: its lock goes as a killed process's does.
    drop(harness);
    (path, scene)
}

#[test]
fn a_stopped_editors_copy_is_offered_restored_unsaved_and_gone_once_saved() {
    let (dir, root) = (temp_dir("restore"), temp_dir("restore-root"));
    let (path, edited) = killed_editor_copy(&root, &dir);
    let saved_before = std::fs::read(&path).unwrap();
    let mut harness = editor_on(&root);
    let offered = harness.state().offered_recovery_copies();
    assert_eq!(offered.len(), 1);
    assert_eq!(offered[0].as_ref().unwrap().document.as_deref(), Some(path.as_path()));
    harness.get_by_label("Recover unsaved work");
    harness.get_by_label("Restore").click();
    settle(&mut harness);
    assert!(harness.state().offered_recovery_copies().is_empty());
    assert_eq!(harness.state().scene().materials[1].shininess, edited.materials[1].shininess);
    assert!(harness.state().paint_layer().coverage().values().iter().all(|c| *c > 0.99), "the painted layer is back");
    assert!(harness.state().is_dirty(), "a restored copy is unsaved");
    assert_eq!(harness.state().title(), "look.ron* — phongmix", "titled after its file");
    assert_eq!(std::fs::read(&path).unwrap(), saved_before, "restoring never writes the user's file");

    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    settle(&mut harness);
    wait_idle(&mut harness);
    assert_eq!(preset::load(&path).unwrap().scene.materials[1].shininess, 44.0, "Save writes the restored work");
    let folders: Vec<_> = std::fs::read_dir(&root).unwrap().flatten().map(|e| e.path()).collect();
    assert_eq!(folders, [harness.state().recovery_folder().unwrap().to_owned()], "the old copy is gone after the save");
}

#[test]
fn discard_removes_an_offered_copy_and_save_as_asks_where() {
    let (dir, root) = (temp_dir("discard"), temp_dir("discard-root"));
    killed_editor_copy(&root, &dir);
    killed_editor_copy(&root, &temp_dir("discard-2"));
    let mut harness = editor_on(&root);
    assert_eq!(harness.state().offered_recovery_copies().len(), 2);
    harness.get_all_by_label("Discard").next().unwrap().click();
    settle(&mut harness);
    assert_eq!(harness.state().offered_recovery_copies().len(), 1);
    let ctx = harness.ctx.clone();
    harness.state_mut().use_built_in_dialogs("test");
    harness.state_mut().answer_recovery_copy(&ctx, RecoveryChoice::SaveAs(0));
    settle(&mut harness);
    assert_eq!(harness.state().built_in_dialog(), Some(phongmix::ui::DialogKind::SaveAs));
    assert!(harness.state().is_dirty());
    let own_copy = harness.state().recovery_folder().is_some_and(|f| f.join("current").exists());
    let folders = std::fs::read_dir(&root).unwrap().count();
    assert!(own_copy || folders == 2, "the restored work is held: by its old copy until this editor's own is written");
}

#[test]
fn a_corrupt_copy_is_offered_as_broken_and_the_editor_starts() {
    let root = temp_dir("corrupt-root");
    let mut folder = RecoveryFolder::claim(&root).unwrap();
    let textures = phongmix::mask::SceneTextures::new(Default::default(), phongmix::mask::PaintLayer::empty(4, 4));
    let snapshot = Snapshot::new(Default::default(), textures, None, "untitled".into());
    folder.write(&snapshot).unwrap();
    let generation = std::fs::read_to_string(folder.dir().join("current")).unwrap();
    std::fs::write(folder.dir().join(&generation).join("document.ron"), b"PresetFile(version: 8, garbage").unwrap();
    drop(folder);
    let mut harness = editor_on(&root);
    assert_eq!(harness.state().offered_recovery_copies().len(), 1, "a copy whose meta reads is offered");
    harness.get_by_label("Restore").click();
    settle(&mut harness);
    let banner = banner_text(&harness);
    assert!(banner.contains("document.ron") && banner.contains("Discard"), "{banner}");
    assert!(!harness.state().is_dirty(), "the document is untouched");
    harness.get_by_label("Discard").click();
    settle(&mut harness);
    assert!(harness.state().offered_recovery_copies().is_empty());
}

#[test]
fn an_unwritable_recovery_folder_says_so_and_the_session_goes_on() {
    let file = temp_dir("unwritable").join("not-a-folder");
    std::fs::write(&file, b"").unwrap();
    let mut harness = editor_on(&file.join("recovery"));
    let banner = banner_text(&harness);
    assert!(banner.contains("recovery folder") && banner.contains("not copied"), "{banner}");
    harness.state_mut().scene_mut().materials[0].shininess = 12.0;
    settle(&mut harness);
    harness.state_mut().undo();
    settle(&mut harness);
    assert_ne!(harness.state().scene().materials[0].shininess, 12.0, "editing and undo go on");
}

#[test]
fn two_editors_at_once_never_offer_each_others_copy() {
    let root = temp_dir("two-root");
    let mut a = editor_on(&root);
    a.state_mut().scene_mut().materials[0].shininess = 5.0;
    wait_for_copy(&mut a);
    let b = editor_on(&root);
    assert!(b.state().offered_recovery_copies().is_empty(), "a's copy is a's while it runs");
    assert_ne!(a.state().recovery_folder(), b.state().recovery_folder());
    drop(a);
    let c = editor_on(&root);
    assert_eq!(c.state().offered_recovery_copies().len(), 1, "once a stopped, its copy is offered");
    assert!(b.state().offered_recovery_copies().is_empty());
}

#[test]
fn the_document_follows_its_file_renamed_deleted_or_changed_on_disk() {
    let (dir, root) = (temp_dir("follow"), temp_dir("follow-root"));
    let path = user_preset(&dir);
    let mut harness = editor_on(&root);
    assert!(harness.state_mut().open_path(&path));
    settle(&mut harness);
    let renamed = dir.join("renamed.ron");
    std::fs::rename(&path, &renamed).unwrap();
    harness.state_mut().check_document_file();
    settle(&mut harness);
    assert_eq!(harness.state().document().path(), Some(renamed.as_path()));
    assert_eq!(harness.state().title(), "renamed.ron — phongmix", "the title follows a rename");

    let mut other = preset::load(&renamed).unwrap();
    other.scene.materials[0].shininess = 77.0;
    std::thread::sleep(Duration::from_millis(20));
    preset::save(&renamed, &other.scene, other.layers()).unwrap();
    harness.event(egui::Event::WindowFocused(true));
    settle(&mut harness);
    harness.get_by_label("Changed on disk");
    harness.get_by_label("Reload it").click();
    settle(&mut harness);
    assert_eq!(harness.state().scene().materials[0].shininess, 77.0, "reloaded");

    // Changed again elsewhere, and this time the user keeps theirs: unsaved, and asked no more for that change.
    harness.state_mut().scene_mut().materials[0].shininess = 5.0;
    other.scene.materials[0].shininess = 66.0;
    std::thread::sleep(Duration::from_millis(20));
    preset::save(&renamed, &other.scene, other.layers()).unwrap();
    harness.event(egui::Event::WindowFocused(true));
    settle(&mut harness);
    harness.get_by_label("Keep mine").click();
    settle(&mut harness);
    assert_eq!(harness.state().scene().materials[0].shininess, 5.0, "kept");
    assert!(harness.state().is_dirty(), "the file differs from the document: unsaved");
    harness.event(egui::Event::WindowFocused(true));
    settle(&mut harness);
    assert!(harness.query_by_label("Changed on disk").is_none(), "the same change is not asked about twice");

    std::fs::remove_file(&renamed).unwrap();
    harness.state_mut().check_document_file();
    settle(&mut harness);
    assert_eq!(harness.state().document().path(), None, "Save will ask where, not write the old name");
    assert!(harness.state().is_dirty(), "a document whose file is gone is unsaved");
    let banner = banner_text(&harness);
    assert!(banner.contains("renamed.ron") && banner.contains("unsaved"), "{banner}");

    let gone = dir.join("gone.ron");
    harness.state_mut().session_mut().recent.insert(0, gone.clone());
    harness.get_by_label("File").click();
    harness.run();
    harness.get_by_label("Open Recent").hover();
    harness.run();
    assert!(!harness.state().session().recent.contains(&gone), "Open Recent drops files that are gone");
}

#[test]
fn deleting_the_open_preset_in_my_presets_makes_the_document_unsaved() {
    let root = temp_dir("browser-delete-root");
    let mut harness = editor_on(&root);
    let mine = harness.state().presets_dir().to_owned();
    let path = user_preset(&mine);
    harness.state_mut().set_presets_dir(mine.clone());
    assert!(harness.state_mut().open_path(&path));
    settle(&mut harness);
    harness.get_by_label("More: look").scroll_to_me();
    harness.run();
    harness.get_by_label("More: look").click();
    harness.run();
    harness.get_by_label("Delete…").click();
    harness.run();
    harness.get_by_label("Delete").click();
    settle(&mut harness);
    assert!(!path.exists());
    assert_eq!(harness.state().document().path(), None, "Save asks where instead of writing the old name");
    assert!(harness.state().is_dirty());
    assert!(harness.state().banner().is_some_and(|b| b.message.contains("look.ron")));
}

#[test]
fn a_copy_that_fails_mid_session_says_so_and_the_session_goes_on() {
    let root = temp_dir("fail-root");
    let mut harness = editor_on(&root);
    let folder = harness.state().recovery_folder().unwrap().to_owned();
    std::fs::remove_dir_all(&folder).unwrap();
    std::fs::write(&folder, b"a file where the editor's folder was").unwrap();
    harness.state_mut().scene_mut().materials[0].shininess = 3.0;
    let start = Instant::now();
    while harness.state().banner().is_none() {
        assert!(start.elapsed() < Duration::from_secs(30), "the failure is reported");
        std::thread::sleep(Duration::from_millis(20));
        harness.step();
    }
    let banner = banner_text(&harness);
    assert!(banner.contains("recovery") && banner.contains("session goes on"), "{banner}");
    harness.state_mut().scene_mut().materials[0].shininess = 4.0;
    settle(&mut harness);
    assert_eq!(harness.state().scene().materials[0].shininess, 4.0, "editing goes on");
}

#[test]
fn a_clean_quit_removes_the_copy() {
    let root = temp_dir("quit-root");
    let mut harness = editor_on(&root);
    harness.state_mut().scene_mut().materials[0].shininess = 8.0;
    wait_for_copy(&mut harness);
    let folder = harness.state().recovery_folder().map(Path::to_owned);
    eframe::App::on_exit(harness.state_mut());
    assert!(folder.is_some_and(|f| !f.exists()), "nothing is left to recover after a clean quit");
    drop(harness);
    assert!(editor_on(&root).state().offered_recovery_copies().is_empty());
}

#[test]
fn a_copy_waits_for_a_pause_but_never_longer_than_the_bound() {
    let root = temp_dir("policy-root");
    let mut harness = editor_on(&root);
    harness.state_mut().set_autosave_timing(phongmix::ui::IDLE_SECONDS, phongmix::ui::BOUND_SECONDS);
    let folder = harness.state().recovery_folder().unwrap().to_owned();
    let copied = |h: &Harness<'static, EditorApp>| h.state().recovery_writing() || folder.join("current").exists();
    // A user who never stops: the pointer moves and a value changes every frame (50 ms of the editor's time).
    let frames_to_bound = (phongmix::ui::BOUND_SECONDS / 0.05) as usize;
    let mut first_copy = None;
    for frame in 0..frames_to_bound + 40 {
        harness.hover_at(egui::pos2(600.0 + (frame % 50) as f32, 400.0));
        harness.state_mut().scene_mut().materials[0].shininess = 10.0 + frame as f32 * 0.01;
        harness.step();
        if copied(&harness) {
            first_copy = Some(frame);
            break;
        }
    }
    let first = first_copy.expect("a copy within the bound however busy the user is");
    let at = first as f64 * 0.05;
    assert!(at > phongmix::ui::BOUND_SECONDS - 1.0, "no copy while the user keeps going, before the bound ({at} s)");
    wait_idle(&mut harness);
    // One more change (made as a user makes it, with the pointer moving: the
    // pause counts from the last input, and waiting for the copy above took
    // a machine-dependent number of frames), then the user stops: the copy
    // comes once the pause is long enough.
    harness.hover_at(egui::pos2(620.0, 410.0));
    harness.state_mut().scene_mut().materials[0].shininess = 99.0;
    harness.step();
    let mut frames = 0;
    while !harness.state().recovery_writing() {
        harness.step();
        frames += 1;
        assert!(frames < 200, "the pause's copy came");
    }
    let waited = frames as f64 * 0.05;
    assert!((phongmix::ui::IDLE_SECONDS - 0.2..phongmix::ui::IDLE_SECONDS + 0.3).contains(&waited), "{waited} s");
}
