//! The `phongmix` command line.

use crate::support::phongmix;

fn temp_png(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("phongmix-cli-{}-{name}.png", std::process::id()))
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    for shape in ["tube", "sphere", "plane"] {
        let out = temp_png(shape);
        let status = phongmix()
            .args(["render", "--shape", shape, "--size", "96x64", "--out"])
            .arg(&out)
            .output()
            .expect("run phongmix");
        assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
        let image = image::open(&out).expect("a PNG");
        assert_eq!((image.width(), image.height()), (96, 64));
        std::fs::remove_file(&out).ok();
    }
}

#[test]
fn reference_render_writes_a_png_too() {
    let out = temp_png("reference");
    let result = phongmix()
        .args(["render", "--reference", "--supersample", "1", "--size", "40x30", "--out"])
        .arg(&out)
        .output()
        .expect("run phongmix");
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    assert_eq!(image::open(&out).expect("a PNG").width(), 40);
    std::fs::remove_file(&out).ok();
}

#[test]
fn bad_size_exits_2_with_a_message() {
    for bad in ["800", "0x10", "axb", "99999x10"] {
        let result = phongmix().args(["render", "--size", bad]).output().expect("run phongmix");
        assert_eq!(result.status.code(), Some(2), "--size {bad}");
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert!(stderr.contains("--size"), "--size {bad}: {stderr}");
    }
}

#[test]
fn unknown_shape_exits_2() {
    let result = phongmix().args(["render", "--shape", "torus"]).output().expect("run phongmix");
    assert_eq!(result.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&result.stderr).contains("torus"));
}

#[test]
fn missing_mask_file_is_named_and_exits_1() {
    let result = phongmix().args(["render", "--mask", "/nonexistent/m.png"]).output().expect("run phongmix");
    assert_eq!(result.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&result.stderr).contains("/nonexistent/m.png"));
}

fn library(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets").join(name)
}

#[test]
fn render_draws_a_preset_like_the_library_renderer() {
    let out = temp_png("preset");
    let result = phongmix()
        .args(["render", "--preset"])
        .arg(library("glossy-sphere.ron"))
        .args(["--size", "200x150", "--out"])
        .arg(&out)
        .output()
        .expect("run phongmix");
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let error = error_against_golden(&out, "glossy-sphere.png");
    assert!(error.flip_mean < 0.01, "the CLI renders the preset as the golden image: {error:?}");
    std::fs::remove_file(&out).ok();
}

/// The FLIP error of the image at `out` against `tests/golden/NAME`.
fn error_against_golden(out: &std::path::Path, name: &str) -> phongmix::accuracy::ImageError {
    let golden = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden").join(name);
    phongmix::accuracy::image_error(&image::open(out).unwrap().to_rgba8(), &image::open(golden).unwrap().to_rgba8())
}

#[test]
fn a_built_in_preset_renders_by_name_from_any_folder() {
    let out = temp_png("by-name");
    let elsewhere = std::env::temp_dir();
    let result = phongmix()
        .current_dir(&elsewhere)
        .args(["render", "--preset", "glossy-sphere", "--size", "200x150", "--out"])
        .arg(&out)
        .output()
        .expect("run phongmix");
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let error = error_against_golden(&out, "glossy-sphere.png");
    assert!(error.flip_mean < 0.01, "the built-in copy renders as the file does: {error:?}");
    std::fs::remove_file(&out).ok();
    let missing = phongmix().current_dir(&elsewhere).args(["render", "--preset", "no-such-look"]).output().unwrap();
    assert_eq!(missing.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&missing.stderr);
    assert!(stderr.contains("no-such-look") && stderr.contains("seed-tube"), "names the built-in ones: {stderr}");
}

#[test]
fn check_accepts_the_library_and_reports_bad_files_with_line_column_and_field() {
    let ok = phongmix().arg("check").args(phongmix::preset::list(&library(""))).output().expect("run phongmix");
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stdout));
    let dir = std::env::temp_dir().join(format!("phongmix-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.ron");
    let seed = std::fs::read_to_string(library("seed-tube.ron")).unwrap();
    let text = seed.replace("shininess: 6.0", "shininess: -1.0").replace("radius: 0.12", "radius: 0.0");
    std::fs::write(&bad, &text).unwrap();
    let line_of = |needle: &str| text.lines().position(|l| l.contains(needle)).unwrap() + 1;
    let (radius, shininess) = (line_of("radius: 0.0"), line_of("shininess: -1.0"));
    let result = phongmix().arg("check").arg(library("seed-tube.ron")).arg(&bad).output().expect("run phongmix");
    assert_eq!(result.status.code(), Some(1), "a bad file fails the check");
    let stdout = String::from_utf8_lossy(&result.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert!(lines[0].ends_with("seed-tube.ron: ok"), "{stdout}");
    let bad = bad.display().to_string();
    let radius_line = format!("{bad}:{radius}:21: field `scene.shape.Tube.radius`");
    let shininess_line = format!("{bad}:{shininess}:24: field `scene.materials[1].shininess`");
    assert!(lines.iter().any(|l| l.starts_with(&radius_line)), "{radius_line} in {stdout}");
    assert!(lines.iter().any(|l| l.starts_with(&shininess_line)), "{shininess_line} in {stdout}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The environment of a running process (NUL-separated on Linux).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn environment_of(pid: u32) -> String {
    String::from_utf8_lossy(&std::fs::read(format!("/proc/{pid}/environ")).unwrap_or_default()).replace('\0', "\n")
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[test]
fn the_program_runs_with_its_allocator_tunables_unless_the_user_set_some() {
    let out = temp_png("tunables");
    let long_render = ["render", "--reference", "--supersample", "4", "--size", "900x900", "--out"];
    let environment_while_running = |own: Option<&str>| {
        let mut command = phongmix();
        command.args(long_render).arg(&out).env_remove(phongmix::allocator::TUNABLES_VAR);
        if let Some(own) = own {
            command.env(phongmix::allocator::TUNABLES_VAR, own);
        }
        let mut child = command.spawn().expect("run phongmix");
        let start = std::time::Instant::now();
        let mut seen = String::new();
        // The re-exec is the first thing main does; wait for the new image's environment.
        while start.elapsed() < std::time::Duration::from_secs(5) && child.try_wait().ok().flatten().is_none() {
            seen = environment_of(child.id());
            if seen.contains(phongmix::allocator::TUNABLES_VAR) {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let _ = child.kill();
        let _ = child.wait();
        seen
    };
    let ours = environment_while_running(None);
    // glibc rewrites the variable while it parses it and may show only the
    // first tunable (`ld.so --list-tunables` shows both in effect).
    let first = phongmix::allocator::TUNABLES.split(':').next().unwrap_or_default();
    assert!(ours.contains(&format!("{}={first}", phongmix::allocator::TUNABLES_VAR)), "{ours}");
    let theirs = environment_while_running(Some("glibc.malloc.arena_max=2"));
    assert!(theirs.contains("GLIBC_TUNABLES=glibc.malloc.arena_max=2"), "the user's own tunables are kept: {theirs}");
    std::fs::remove_file(&out).ok();
}

/// `render --mesh` shades a model file (the shipped OBJ and GLB draw the
/// same image) and names a broken one with its element.
#[test]
fn render_mesh_shades_a_model_file_and_names_a_broken_one() {
    let models = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/models");
    let mut images = Vec::new();
    for file in ["rounded-box.obj", "rounded-box.glb"] {
        let out = temp_png(file);
        let result = phongmix()
            .args(["render", "--size", "120x90", "--mesh"])
            .arg(models.join(file))
            .arg("--out")
            .arg(&out)
            .output()
            .expect("run phongmix");
        assert!(result.status.success(), "{file}: {}", String::from_utf8_lossy(&result.stderr));
        images.push(image::open(&out).expect("a PNG").to_rgba8());
        std::fs::remove_file(&out).ok();
    }
    let error = phongmix::accuracy::image_error(&images[0], &images[1]);
    assert!(error.flip_mean <= 0.01, "OBJ and GLB render the same: {}", error.flip_mean);
    let background = *images[0].get_pixel(0, 0);
    assert!(images[0].pixels().filter(|p| **p != background).count() > 1500, "the box is drawn");
    let broken = std::env::temp_dir().join(format!("phongmix-cli-{}-broken.obj", std::process::id()));
    std::fs::write(&broken, "v 0 0 0\nf 1 2 3\n").unwrap();
    let result =
        phongmix().args(["render", "--mesh"]).arg(&broken).args(["--out"]).arg(temp_png("broken")).output().unwrap();
    let text = String::from_utf8_lossy(&result.stderr);
    assert!(!result.status.success() && text.contains("broken.obj") && text.contains("line 2"), "{text}");
    std::fs::remove_file(&broken).ok();
}

/// Global options (`--memory-budget`) go before or after the subcommand;
/// a preset to open goes only without one.
#[test]
fn the_memory_budget_goes_before_or_after_the_subcommand() {
    let out = std::env::temp_dir().join(format!("phongmix-cli-{}-budget.png", std::process::id()));
    let out = out.to_str().expect("a UTF-8 temp path");
    for args in [
        ["--memory-budget", "1M", "render", "--size", "64x64", "--out", out],
        ["render", "--memory-budget", "1M", "--size", "64x64", "--out", out],
    ] {
        let result = crate::support::run_phongmix(&args, &[]);
        let text = crate::support::stderr_and_stdout(&result);
        assert_eq!(result.status.code(), Some(1), "{args:?}: {text}");
        assert!(text.contains("budget of 1.0 MiB"), "{args:?}: the budget applies: {text}");
    }
    let seed = library("seed-tube.ron");
    let result = crate::support::run_phongmix(&[seed.to_str().unwrap(), "check", seed.to_str().unwrap()], &[]);
    let text = crate::support::stderr_and_stdout(&result);
    assert_eq!(result.status.code(), Some(1), "{text}");
    assert!(text.contains("cannot go with a subcommand"), "{text}");
}

#[test]
fn inspect_prints_a_pixels_terms_both_ways_and_refuses_a_pixel_outside() {
    let out = crate::support::run_phongmix(
        &["inspect", "--preset", "seed-tube", "--size", "240x180", "--pixel", "100,100"],
        &[],
    );
    let text = crate::support::stderr_and_stdout(&out);
    assert!(out.status.success(), "{text}");
    for expected in ["pixel (100, 100) of 240×180", "surface s =", "f64 reference", "GPU", "light 1 diffuse", "β"] {
        assert!(text.contains(expected), "`{expected}` in:\n{text}");
    }
    let out = crate::support::run_phongmix(&["inspect", "--size", "240x180", "--pixel", "240,0"], &[]);
    let text = crate::support::stderr_and_stdout(&out);
    assert!(!out.status.success() && text.contains("outside the 240×180 view"), "{text}");
    let out = crate::support::run_phongmix(&["inspect", "--pixel", "12"], &[]);
    assert!(crate::support::stderr_and_stdout(&out).contains("is not X,Y"));
}
