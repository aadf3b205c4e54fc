//! Hostile and oversized input, one test per class: files that are not
//! regular files, files too large, links planted where a writer writes,
//! device nodes as destinations, modes, long names, full disks, memory
//! refusals, and the messages all of these give.

use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::support::{run_phongmix as phongmix, stderr_and_stdout};
use phongmix::fsio::{Op, Writer};
use phongmix::mask::BlendMask;
use phongmix::preset;
use phongmix::scene::Scene;

fn temp_dir(name: &str) -> PathBuf {
    crate::support::temp_dir(&format!("hostile-{name}"))
}

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().expect("mkfifo");
    assert!(status.success());
}

fn seed_preset(dir: &Path) -> PathBuf {
    let path = dir.join("seed.ron");
    preset::save(&path, &Scene::default(), &BlendMask::filled(4, 4, 0.5)).unwrap();
    path
}

#[test]
fn fifos_and_devices_are_refused_without_blocking() {
    let dir = temp_dir("fifo");
    let fifo = dir.join("pipe.ron");
    mkfifo(&fifo);
    let fifo_png = dir.join("pipe.png");
    mkfifo(&fifo_png);
    let fifo = fifo.to_str().unwrap();
    let png = fifo_png.to_str().unwrap();
    let out = dir.join("o.png");
    let out = out.to_str().unwrap();
    for (args, what) in [
        (vec!["check", fifo], "FIFO"),
        (vec!["render", "--preset", fifo, "--out", out], "FIFO"),
        (vec!["render", "--mask", png, "--size", "8x8", "--out", out], "FIFO"),
        (vec!["bench", "--preset", fifo, "--out", dir.to_str().unwrap()], "FIFO"),
        (vec!["check", "/dev/zero"], "character device"),
        (vec!["render", "--mask", "/dev/urandom", "--out", out], "character device"),
    ] {
        let result = phongmix(&args, &[]);
        let text = stderr_and_stdout(&result);
        assert!(
            !result.status.success() && text.contains(what) && text.contains("not a regular file"),
            "{args:?}: {text}"
        );
    }
    // A preset whose mask is a FIFO loads with the built-in mask and says why.
    let preset_path = seed_preset(&dir);
    let text = std::fs::read_to_string(&preset_path).unwrap();
    let mask_name = preset::load(&preset_path).unwrap().mask_path.file_name().unwrap().to_string_lossy().into_owned();
    std::fs::write(&preset_path, text.replace(&mask_name, "pipe.png")).unwrap();
    let loaded = preset::load(&preset_path).unwrap();
    assert!(loaded.mask_problem.unwrap().problem.contains("FIFO"));
}

#[test]
fn oversized_files_are_refused_before_reading() {
    let dir = temp_dir("sparse");
    let sparse = dir.join("sparse.ron");
    std::fs::File::create(&sparse).unwrap().set_len(3 << 30).unwrap();
    let start = Instant::now();
    let err = preset::load(&sparse).unwrap_err().to_string();
    assert!(err.contains("3.0 GiB") && err.contains("at most 4.0 MiB"), "{err}");
    assert!(start.elapsed() < Duration::from_secs(2), "not read: {:?}", start.elapsed());
    // A mask file far larger than its declared 4×4 texels can explain.
    let mut png = BlendMask::filled(4, 4, 0.5).to_png();
    png.resize(8 << 20, 0);
    let mask = dir.join("padded.png");
    std::fs::write(&mask, png).unwrap();
    let err = BlendMask::load(&mask).unwrap_err().to_string();
    assert!(err.contains("mask image of 4×4 may be at most"), "{err}");
}

#[test]
fn a_link_planted_at_the_next_mask_name_is_not_followed() {
    let dir = temp_dir("planted");
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    // Learn the name the next save will give its mask, then plant a link there.
    let probe = temp_dir("planted-probe");
    let mask = BlendMask::filled(4, 4, 1.0);
    preset::save(&probe.join("doc.ron"), &Scene::default(), &mask).unwrap();
    let name = preset::load(&probe.join("doc.ron")).unwrap().mask_path.file_name().unwrap().to_owned();
    std::os::unix::fs::symlink(&victim, dir.join(&name)).unwrap();
    preset::save(&dir.join("doc.ron"), &Scene::default(), &mask).unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    let loaded = preset::load(&dir.join("doc.ron")).unwrap();
    assert_eq!(loaded.mask, mask);
    assert_ne!(loaded.mask_path.file_name().unwrap(), name.as_os_str(), "another name was chosen");
}

#[test]
fn writing_through_a_link_replaces_its_target_and_keeps_the_link() {
    let dir = temp_dir("link-out");
    let target = dir.join("real.png");
    std::fs::write(&target, "old").unwrap();
    let link = dir.join("link.png");
    std::os::unix::fs::symlink("real.png", &link).unwrap();
    let result = phongmix(&["render", "--size", "8x8", "--out", link.to_str().unwrap()], &[]);
    assert!(result.status.success(), "{}", stderr_and_stdout(&result));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "still a link");
    assert_eq!(image::open(&target).unwrap().width(), 8, "the target has the new image");
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers.len(), 2, "no temporary file is left: {leftovers:?}");
}

#[test]
fn device_and_folder_destinations_are_refused_before_the_work() {
    let dir = temp_dir("device-out");
    let node = dir.join("null-copy");
    let made = Command::new("mknod").arg(&node).args(["c", "1", "3"]).status().is_ok_and(|s| s.success());
    let folder = dir.join("folder.png");
    std::fs::create_dir(&folder).unwrap();
    let mut destinations = vec![folder.to_str().unwrap().to_owned(), "/dev/full".to_owned()];
    if made {
        destinations.push(node.to_str().unwrap().to_owned());
    } else {
        println!("skipped the mknod copy of /dev/null: mknod needs root here");
    }
    for dest in &destinations {
        for args in [
            vec!["render", "--size", "8x8", "--out", dest],
            vec!["mask", "--size", "8", "--out", dest],
            vec!["check-hard-cases", "--out", dest],
        ] {
            let start = Instant::now();
            let result = phongmix(&args, &[]);
            let text = stderr_and_stdout(&result);
            assert!(!result.status.success() && text.contains("not a regular file"), "{args:?}: {text}");
            assert!(start.elapsed() < Duration::from_secs(5), "{args:?} refused before running");
        }
    }
    if made {
        assert!(std::fs::symlink_metadata(&node).unwrap().file_type().is_char_device(), "the node is untouched");
    }
    assert!(std::fs::metadata("/dev/full").unwrap().file_type().is_char_device());
}

#[test]
fn a_replaced_file_keeps_its_mode_and_long_names_work() {
    let dir = temp_dir("mode");
    let private = dir.join("private.png");
    std::fs::write(&private, "old").unwrap();
    std::fs::set_permissions(&private, std::fs::Permissions::from_mode(0o600)).unwrap();
    let result = phongmix(&["render", "--size", "8x8", "--out", private.to_str().unwrap()], &[]);
    assert!(result.status.success(), "{}", stderr_and_stdout(&result));
    assert_eq!(std::fs::metadata(&private).unwrap().permissions().mode() & 0o777, 0o600);
    let long = dir.join(format!("{}.png", "n".repeat(246)));
    assert_eq!(long.file_name().unwrap().len(), 250);
    let result = phongmix(&["render", "--size", "8x8", "--out", long.to_str().unwrap()], &[]);
    assert!(result.status.success(), "{}", stderr_and_stdout(&result));
    assert_eq!(image::open(&long).unwrap().width(), 8);
    let long_preset = dir.join(format!("{}.ron", "p".repeat(250)));
    preset::save(&long_preset, &Scene::default(), &BlendMask::filled(4, 4, 1.0)).unwrap();
    assert_eq!(preset::load(&long_preset).unwrap().mask, BlendMask::filled(4, 4, 1.0));
}

#[test]
fn a_full_disk_in_a_set_of_files_leaves_the_whole_old_set() {
    let dir = temp_dir("full-disk");
    let names = ["results.csv", "report.md", "accuracy.png"].map(|n| dir.join(n));
    for name in &names {
        std::fs::write(name, "old").unwrap();
    }
    let third = names[2].clone();
    let mut writer = Writer::with_hook(|op| match op {
        Op::Write { dest } if *dest == third => Err(std::io::Error::from_raw_os_error(28)),
        _ => Ok(()),
    });
    let set: Vec<(&Path, &[u8])> = names.iter().map(|n| (n.as_path(), b"new".as_slice())).collect();
    let err = writer.write_set(&set).unwrap_err().to_string();
    assert!(err.contains("accuracy.png") && err.contains("No space left"), "{err}");
    for name in &names {
        assert_eq!(std::fs::read_to_string(name).unwrap(), "old", "{name:?}");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 3, "no temporary file is left");
}

#[test]
fn allocations_past_the_memory_budget_are_refused_with_numbers() {
    let dir = temp_dir("budget");
    let out = dir.join("o.png");
    let out = out.to_str().unwrap();
    let small = [("PHONGMIX_MEMORY_BUDGET", "64M")];
    let cases: [(&[&str], &str); 3] = [
        (&["render", "--reference", "--size", "4096x4096", "--supersample", "4", "--out", out], "the f64 reference"),
        (&["render", "--size", "8192x8192", "--out", out], "render target"),
        (&["render", "--reference", "--size", "16384x16384", "--supersample", "8", "--out", out], "TiB of memory"),
    ];
    for (args, what) in cases {
        let result = phongmix(args, &small);
        let text = stderr_and_stdout(&result);
        assert!(
            !result.status.success() && text.contains(what) && text.contains("budget of 64.0 MiB"),
            "{args:?}: {text}"
        );
    }
    let result = phongmix(&["render", "--memory-budget", "1M", "--size", "64x64", "--out", out], &[]);
    assert!(stderr_and_stdout(&result).contains("budget of 1.0 MiB"), "{}", stderr_and_stdout(&result));
    // A valid preset whose mesh is over the budget: `check` warns, drawing refuses.
    let mut scene = Scene::default();
    if let phongmix::scene::Shape::Tube(tube) = &mut scene.shape {
        (tube.segments_along, tube.segments_around) = (8192, 4096);
    }
    let big = dir.join("big.ron");
    preset::save(&big, &scene, &BlendMask::filled(4, 4, 0.5)).unwrap();
    let result = phongmix(&["check", big.to_str().unwrap()], &small);
    let text = stderr_and_stdout(&result);
    assert!(result.status.success() && text.contains("(warning)") && text.contains("8192×4096 mesh"), "{text}");
    let result = phongmix(&["render", "--preset", big.to_str().unwrap(), "--out", out], &small);
    assert!(!result.status.success() && stderr_and_stdout(&result).contains("mesh needs"));
    // A 16-bit RGBA mask decodes to 8 bytes a texel: over a 1 MiB budget at 512².
    let rgba = image::RgbaImage::new(512, 512);
    let mask = dir.join("rgba16.png");
    image::DynamicImage::ImageRgba8(rgba).into_rgba16().save(&mask).unwrap();
    let result =
        phongmix(&["render", "--mask", mask.to_str().unwrap(), "--size", "8x8", "--out", out], &[(small[0].0, "1M")]);
    let text = stderr_and_stdout(&result);
    assert!(text.contains("decoding this 512×512 image needs"), "{text}");
    // An 8-bit grey mask decodes to 1 byte a texel, and β takes 4 more:
    // 1.25 MiB at 512², over 1 MiB only because β is counted.
    let grey = dir.join("grey8.png");
    image::GrayImage::new(512, 512).save(&grey).unwrap();
    let result =
        phongmix(&["render", "--mask", grey.to_str().unwrap(), "--size", "8x8", "--out", out], &[(small[0].0, "1M")]);
    let text = stderr_and_stdout(&result);
    assert!(text.contains("grey8.png") && text.contains("decoding this 512×512 image needs 1.2"), "{text}");
}

#[test]
fn a_budget_beyond_the_address_space_limit_is_refused_by_the_allocator_not_an_abort() {
    // `ulimit -v` of 2 GB and a budget set far above it by hand: the budget
    // allows a 3 GB mesh, the allocator cannot give it; `check` says so
    // with the numbers (and exits 0: the preset itself is valid) instead
    // of the process aborting when the mesh is made.
    let dir = temp_dir("address-space");
    let mut scene = Scene::default();
    if let phongmix::scene::Shape::Tube(tube) = &mut scene.shape {
        (tube.segments_along, tube.segments_around) = (8192, 4096);
    }
    let big = dir.join("big.ron");
    preset::save(&big, &scene, &BlendMask::filled(4, 4, 0.5)).unwrap();
    let result = Command::new("sh")
        .args(["-c", "ulimit -v 2000000 && exec \"$0\" \"$@\""])
        .arg(env!("CARGO_BIN_EXE_phongmix"))
        .args(["check", big.to_str().unwrap()])
        .env("PHONGMIX_MEMORY_BUDGET", "1T")
        .output()
        .expect("run phongmix under ulimit -v");
    let text = stderr_and_stdout(&result);
    assert!(result.status.success(), "{text}");
    assert!(
        text.contains("8192×4096 mesh")
            && text.contains("within phongmix's budget of 1.0 TiB but more than the system would give"),
        "{text}"
    );
}

#[test]
fn messages_say_each_thing_once_and_name_no_internals() {
    let dir = temp_dir("messages");
    let missing = dir.join("missing.ron");
    let result = phongmix(&["render", "--preset", missing.to_str().unwrap()], &[]);
    let text = stderr_and_stdout(&result);
    assert_eq!(text.matches("No such file or directory").count(), 1, "{text}");
    let result = phongmix(&["frobnicate"], &[]);
    let text = stderr_and_stdout(&result);
    assert_eq!(result.status.code(), Some(2), "{text}");
    assert!(text.contains("render, check, bench"), "lists the commands: {text}");
    let result = phongmix(&["render", "--supersample", "9"], &[]);
    assert_eq!(result.status.code(), Some(2), "--supersample is 1 to 8");
    let jpeg = dir.join("x.jpg");
    let result = phongmix(&["render", "--size", "8x8", "--out", jpeg.to_str().unwrap()], &[]);
    assert!(result.status.success());
    assert_eq!(
        image::ImageReader::open(&jpeg).unwrap().with_guessed_format().unwrap().format(),
        Some(image::ImageFormat::Jpeg)
    );
    let result = phongmix(&["render", "--out", dir.join("x.gif").to_str().unwrap()], &[]);
    assert!(stderr_and_stdout(&result).contains(".png, .jpg or .jpeg"));
    let mut no_display = crate::support::phongmix();
    let result = no_display.env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY").output().unwrap();
    let text = stderr_and_stdout(&result);
    assert!(text.contains("no display") && text.contains("xvfb-run") && !text.contains(".rs:"), "{text}");
    // Internal type names never reach the user; control characters are escaped.
    let preset_path = dir.join("bad\u{1b}[31m.ron");
    std::fs::write(&preset_path, "(version: \"two\")").unwrap();
    let text = preset::load(&preset_path).unwrap_err().to_string();
    assert!(!text.contains("VersionProbe") && !text.contains('\u{1b}'), "{text}");
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let dir = temp_dir("bom");
    let path = seed_preset(&dir);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, format!("\u{feff}{text}")).unwrap();
    assert_eq!(preset::load(&path).unwrap().scene, Scene::default());
}

#[test]
fn a_preset_cannot_point_its_mask_out_of_its_folder() {
    let dir = temp_dir("policy");
    let path = seed_preset(&dir);
    let text = std::fs::read_to_string(&path).unwrap();
    let mask_name = preset::load(&path).unwrap().mask_path.file_name().unwrap().to_string_lossy().into_owned();
    let outside = temp_dir("policy-outside").join("secret.png");
    BlendMask::filled(4, 4, 1.0).save(&outside).unwrap();
    std::os::unix::fs::symlink(&outside, dir.join("inside-link.png")).unwrap();
    for named in [outside.to_str().unwrap(), "../hostile-policy-outside/secret.png", "inside-link.png"] {
        std::fs::write(&path, text.replace(&mask_name, named)).unwrap();
        let loaded = preset::load(&path).unwrap();
        assert_eq!(loaded.mask, BlendMask::default(), "{named}: the file outside is not read");
        let problem = loaded.mask_problem.expect("says why").to_string();
        assert!(problem.contains("its own folder"), "{named}: {problem}");
    }
}

#[test]
fn check_reports_every_problem_of_a_file_at_once() {
    let dir = temp_dir("check-all");
    let path = seed_preset(&dir);
    let text = std::fs::read_to_string(&path).unwrap();
    let mask_name = preset::load(&path).unwrap().mask_path.file_name().unwrap().to_string_lossy().into_owned();
    let text = text.replace(&mask_name, "missing.png").replace("shininess: 90.0", "shininess: -1.0");
    std::fs::write(&path, text).unwrap();
    let report = preset::check(&path).unwrap();
    let fields: Vec<&str> = report.problems.iter().map(|p| p.field.as_str()).collect();
    assert_eq!(fields, ["scene.materials[0].shininess", "mask"], "{report:?}");
}

#[test]
fn syntax_messages_point_at_the_value_and_name_the_field_as_the_file_does() {
    let dir = temp_dir("syntax");
    let path = seed_preset(&dir);
    let text = std::fs::read_to_string(&path).unwrap();
    let (line_no, line) = text.lines().enumerate().find(|(_, l)| l.trim_start().starts_with("radius:")).unwrap();
    let col = line.find("radius:").unwrap() + "radius: ".len() + 1;
    std::fs::write(&path, text.replacen(line, &line.replace("0.12", "\"x\""), 1)).unwrap();
    let problem = preset::load(&path).unwrap_err().problems().remove(0);
    assert_eq!(problem.field, "scene.shape.Tube.radius", "the same path validation uses");
    let at = problem.position.unwrap();
    assert_eq!((at.line, at.col), (line_no + 1, col), "points at the value itself");
    // Deep nesting is refused as such, with a short path.
    std::fs::write(&path, text.replacen("p: 2,", &format!("p: {},", "[".repeat(100_000)), 1)).unwrap();
    let message = preset::load(&path).unwrap_err().to_string();
    assert!(message.contains("nested more than 64 levels") && message.len() < 400, "{message}");
}

#[test]
fn a_mask_another_preset_still_names_is_never_removed() {
    let dir = temp_dir("shared-mask");
    let a = dir.join("a.ron");
    preset::save(&a, &Scene::default(), &BlendMask::filled(4, 4, 1.0)).unwrap();
    // The user copies a.ron by hand: b.ron names a's mask file.
    std::fs::copy(&a, dir.join("b.ron")).unwrap();
    let shared = preset::load(&a).unwrap().mask_path;
    preset::save(&a, &Scene::default(), &BlendMask::filled(4, 4, 0.0)).unwrap();
    assert!(shared.exists(), "b.ron's mask stays");
    assert_eq!(preset::load(&dir.join("b.ron")).unwrap().mask, BlendMask::filled(4, 4, 1.0));
    assert_eq!(preset::load(&a).unwrap().mask, BlendMask::filled(4, 4, 0.0));
}

#[test]
fn a_file_under_the_old_mask_name_that_no_text_named_is_kept() {
    let dir = temp_dir("stray-mask");
    let path = dir.join("doc.ron");
    // The user's own file happens to sit at the old naming scheme's name.
    std::fs::write(dir.join("doc.mask.png"), BlendMask::filled(2, 2, 1.0).to_png()).unwrap();
    preset::save(&path, &Scene::default(), &BlendMask::filled(4, 4, 0.0)).unwrap();
    preset::save(&path, &Scene::default(), &BlendMask::filled(4, 4, 1.0)).unwrap();
    assert!(dir.join("doc.mask.png").exists(), "not named by the replaced text: kept");
    // A text that named it, replaced by a save, lets it go.
    let text = std::fs::read_to_string(&path).unwrap();
    let name = preset::load(&path).unwrap().mask_path.file_name().unwrap().to_string_lossy().into_owned();
    std::fs::write(&path, text.replace(&name, "doc.mask.png")).unwrap();
    preset::save(&path, &Scene::default(), &BlendMask::filled(4, 4, 0.0)).unwrap();
    assert!(!dir.join("doc.mask.png").exists(), "the old text's mask is replaced");
}

/// A file the preset names that cannot be used — over the memory budget,
/// or missing — stops the CLI's commands with exit 1 and names the preset,
/// the field and the file: the output would not be the preset's look.
#[test]
fn a_file_the_preset_names_that_cannot_be_used_stops_the_cli() {
    let dir = temp_dir("named-files");
    let presets = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
    for name in ["scratched-tube.ron", "scratched-tube.mask.png", "scratched-tube.paint.png"] {
        std::fs::copy(presets.join(name), dir.join(name)).unwrap();
    }
    let (preset, out) = (dir.join("scratched-tube.ron"), dir.join("out.png"));
    let (preset, out) = (preset.to_str().unwrap(), out.to_str().unwrap());
    let result =
        phongmix(&["render", "--preset", preset, "--size", "8x8", "--out", out], &[("PHONGMIX_MEMORY_BUDGET", "3M")]);
    let text = stderr_and_stdout(&result);
    assert!(!result.status.success(), "{text}");
    assert!(
        text.contains("scratched-tube.ron") && text.contains("field `paint`") && text.contains("budget of 3.0 MiB")
    );
    assert!(!Path::new(out).exists(), "nothing written: {text}");
    std::fs::remove_file(dir.join("scratched-tube.paint.png")).unwrap();
    for command in [
        &["render", "--preset", preset, "--size", "8x8", "--out", out][..],
        &["inspect", "--preset", preset, "--pixel", "1,1"],
    ] {
        let result = phongmix(command, &[]);
        let text = stderr_and_stdout(&result);
        assert!(!result.status.success(), "{command:?}: {text}");
        assert!(text.contains("field `paint`") && text.contains("scratched-tube.paint.png"), "{command:?}: {text}");
        assert!(text.contains("could not be used"), "{command:?}: {text}");
    }
}
