//! The `phongmix` command line: wiring only.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};

use phongmix::accuracy::search::Goal;
use phongmix::fsio::{self, shown};
use phongmix::gpu::{ImageKind, OffscreenRenderer};
use phongmix::mask::{BlendLayers, BlendMask, PaintLayer, figure_mask};
use phongmix::preset;
use phongmix::scene::{Scene, ShadingMode, Shape, ShapeKind};
use phongmix::shading::{ReferenceOptions, render_reference};

mod cli_bench;
mod cli_export;
mod cli_inspect;
mod cli_scene;

/// Largest image side `render` accepts.
const MAX_SIDE: u32 = 16384;

#[derive(Parser)]
#[command(
    name = "phongmix",
    version,
    about = "Two-material Phong shading on a toroidal-spiral tube, a sphere or a plane"
)]
struct Cli {
    /// A preset (.ron) to open in the editor.
    #[arg(value_parser = parse_preset_arg)]
    preset: Option<PathBuf>,
    /// Memory budget for large allocations (meshes, images, the reference), e.g. 6G or 512M;
    /// default: a quarter of physical memory, or $PHONGMIX_MEMORY_BUDGET.
    #[arg(long, global = true, value_parser = parse_budget)]
    memory_budget: Option<u64>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render the default scene headless to a PNG (without a subcommand, the editor opens).
    Render(RenderArgs),
    /// Validate presets: print each problem as FILE:LINE:COLUMN: field `F`: problem; exit 1 if any.
    Check {
        /// Preset files (.ron).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Run the quality ladder: error against the f64 reference and time of each quality level.
    Bench {
        /// The scene to measure: a .ron file or a built-in preset's name (default: the seed's tube).
        #[arg(long)]
        preset: Option<PathBuf>,
        /// Image size as WIDTHxHEIGHT.
        #[arg(long, default_value = "480x360", value_parser = parse_size)]
        size: (u32, u32),
        /// Folder for results.csv, report.md, accuracy.png and the FLIP maps
        /// (and quality.ron, the chosen configuration, with a goal).
        #[arg(long, default_value = "bench")]
        out: PathBuf,
        /// Search whole configurations for the cheapest with a FLIP mean at most this.
        #[arg(long, conflicts_with = "budget_ms", value_parser = parse_flip)]
        target_flip: Option<f32>,
        /// Search whole configurations for the most accurate within this frame time (ms).
        #[arg(long, value_parser = parse_ms)]
        budget_ms: Option<f64>,
    },
    /// Render every hard case on the GPU (float target) and with the f64 reference; print a table; exit 1 if any fails.
    CheckHardCases {
        /// Image size as WIDTHxHEIGHT.
        #[arg(long, default_value = "128x96", value_parser = parse_size)]
        size: (u32, u32),
        /// Also write the table to this markdown file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write each case's GPU and reference images (NN-gpu.png, NN-reference.png) into this folder.
        #[arg(long)]
        images: Option<PathBuf>,
    },
    /// One pixel of a view, term by term (colour, β, ambient, each light's diffuse and specular, its shadow)
    /// in the f64 reference and on the GPU, with the surface point it shows.
    Inspect {
        /// The scene: a .ron file or a built-in preset's name (default: the seed's tube).
        #[arg(long)]
        preset: Option<PathBuf>,
        /// The view's size as WIDTHxHEIGHT.
        #[arg(long, default_value = "480x360", value_parser = parse_size)]
        size: (u32, u32),
        /// The pixel as X,Y (from the top left).
        #[arg(long, value_parser = cli_inspect::parse_pixel)]
        pixel: (u32, u32),
    },
    /// Export the material: baked maps and material.json into a folder, or a
    /// glTF binary (.glb) with a PBR material fitted to the Phong material.
    Export(cli_export::ExportArgs),
    /// Write the built-in figure blend mask as a PNG.
    Mask {
        /// Output file.
        #[arg(long, default_value = "figure.png")]
        out: PathBuf,
        /// Side length in texels.
        #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..=8192))]
        size: u32,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum ShapeArg {
    Tube,
    Sphere,
    Plane,
}

#[derive(Clone, Copy, ValueEnum)]
enum ModeArg {
    /// Two-material per-fragment Phong (the seed's sections 3–4).
    Phong,
    /// Per-vertex lighting times the texel (the seed's section 2).
    Modulated,
    /// The blend mask β as grey.
    Mask,
}

#[derive(clap::Args)]
struct RenderArgs {
    /// Render this preset (a .ron file, or a built-in preset's name such as
    /// seed-tube) instead of a default scene.
    #[arg(long, conflicts_with_all = ["shape", "mask"])]
    preset: Option<PathBuf>,
    /// Which surface to render (default scene of that shape).
    #[arg(long, value_enum, default_value = "tube")]
    shape: ShapeArg,
    /// Image size as WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = parse_size)]
    size: (u32, u32),
    /// Output image: PNG (.png) or JPEG (.jpg, .jpeg), chosen by the extension.
    #[arg(long, default_value = "phongmix.png")]
    out: PathBuf,
    /// Shading mode (default: the preset's, else phong).
    #[arg(long, value_enum)]
    mode: Option<ModeArg>,
    /// Blend mask image (red channel = β); default: the built-in figure.
    #[arg(long)]
    mask: Option<PathBuf>,
    /// Render this model (.obj, .gltf, .glb) with the preset's or the default
    /// materials, framed to fit.
    #[arg(long, conflicts_with = "shape")]
    mesh: Option<PathBuf>,
    /// Render with the CPU f64 reference instead of the GPU.
    #[arg(long)]
    reference: bool,
    /// Samples per pixel along each axis: the GPU renders at this many times
    /// the size and averages down (default 1); the reference takes this many
    /// samples per pixel along each axis (default 2).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=8))]
    supersample: Option<u32>,
    /// Apply a quality configuration (a quality.ron written by `bench
    /// --target-flip` or `--budget-ms`) to the scene.
    #[arg(long)]
    quality: Option<PathBuf>,
}

fn parse_flip(text: &str) -> Result<f32, String> {
    let v: f32 = text.parse().map_err(|_| format!("`{text}` is not a number"))?;
    if v > 0.0 && v <= 1.0 { Ok(v) } else { Err(format!("{v} is outside (0, 1]: FLIP errors lie in [0, 1]")) }
}

fn parse_ms(text: &str) -> Result<f64, String> {
    let v: f64 = text.parse().map_err(|_| format!("`{text}` is not a number"))?;
    if v > 0.0 && v <= 1e5 { Ok(v) } else { Err(format!("{v} ms is outside (0, 100000]")) }
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(|| format!("`{text}` is not WIDTHxHEIGHT (e.g. 800x600)"))?;
    let side = |s: &str| -> Result<u32, String> {
        let v: u32 = s.trim().parse().map_err(|_| format!("`{s}` in `{text}` is not a whole number"))?;
        if (1..=MAX_SIDE).contains(&v) { Ok(v) } else { Err(format!("{v} in `{text}` is outside 1..={MAX_SIDE}")) }
    };
    Ok((side(w)?, side(h)?))
}

/// The commands, for the message that a mistyped one gets.
const COMMANDS: &str = "render, check, bench, check-hard-cases, inspect, export, mask";

/// The editor's preset argument: a `.ron` file or a built-in preset's name;
/// anything else is most likely a mistyped command, and is refused as a
/// usage error that lists them.
fn parse_preset_arg(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case(preset::EXTENSION))
        || preset::LIBRARY.iter().any(|p| p.name == text)
    {
        Ok(path)
    } else {
        Err(format!(
            "`{text}` is neither a command ({COMMANDS}) nor a preset file (.ron) nor a built-in preset ({})",
            preset::LIBRARY.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
        ))
    }
}

fn parse_budget(text: &str) -> Result<u64, String> {
    phongmix::budget::parse_bytes(text).ok_or_else(|| format!("`{text}` is not a size such as 6G, 512M or 1000000"))
}

/// What `render` draws: the preset's scene, mask and paint layer, or a
/// default scene of the chosen shape.
fn scene_of(args: &RenderArgs) -> Result<(Scene, BlendMask, Option<PaintLayer>)> {
    let (mut scene, mask, paint) = match &args.preset {
        Some(path) => cli_scene::load(Some(path))?,
        None => {
            let kind = match args.shape {
                _ if args.mesh.is_some() => ShapeKind::Model,
                ShapeArg::Tube => ShapeKind::Tube,
                ShapeArg::Sphere => ShapeKind::Sphere,
                ShapeArg::Plane => ShapeKind::Plane,
            };
            let mask = match &args.mask {
                Some(path) => BlendMask::load(path)?,
                None => BlendMask::default(),
            };
            (Scene::with_shape(kind), mask, None)
        }
    };
    if let Some(path) = &args.mesh {
        let model = phongmix::geometry::import_model(path)?;
        let report = &model.data.report;
        if let Some(skipped) = report.skipped() {
            eprintln!("phongmix: {}: {skipped}", shown(path));
        }
        for note in report.warnings.iter().chain(&report.notes) {
            eprintln!("phongmix: {}: {note}", shown(path));
        }
        scene.shape = Shape::Model(phongmix::scene::ModelShape::of(&model));
        let (w, h) = args.size;
        scene.camera = scene.framed_camera(w as f32 / h as f32);
    }
    if let Some(mode) = args.mode {
        scene.shading = match mode {
            ModeArg::Phong => ShadingMode::TwoMaterialPhong,
            ModeArg::Modulated => ShadingMode::Modulated,
            ModeArg::Mask => ShadingMode::BlendMask,
        };
    }
    Ok((scene, mask, paint))
}

/// `phongmix check`: true when every file is a valid preset.
fn check(files: &[PathBuf]) -> bool {
    let mut all_ok = true;
    for path in files {
        match preset::check(path) {
            Ok(report) => {
                for warning in &report.warnings {
                    println!("{}:{warning} (warning)", shown(path));
                }
                for problem in &report.problems {
                    println!("{}:{problem}", shown(path));
                }
                if report.problems.is_empty() {
                    println!("{}: ok", shown(path));
                }
                all_ok &= report.problems.is_empty();
            }
            Err(e) => {
                all_ok = false;
                println!("{e}");
            }
        }
    }
    all_ok
}

/// `phongmix check-hard-cases`: true when every case passes.
fn check_hard_cases(size: (u32, u32), out: Option<&Path>, images: Option<&Path>) -> Result<bool> {
    use phongmix::accuracy::{hard_case_check, hard_cases};
    if let Some(path) = out {
        fsio::resolve_destination(path)?;
    }
    if let Some(dir) = images {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create `{}`", shown(dir)))?;
    }
    let mut offscreen = OffscreenRenderer::new()?;
    let cases = hard_cases::catalogue();
    let mut results = Vec::new();
    let mut files = Vec::new();
    for (k, case) in cases.iter().enumerate() {
        eprintln!("[{}/{}] {}", k + 1, cases.len(), case.name);
        let result = hard_case_check::check(case, &mut offscreen, size);
        if let (Some(dir), Some((gpu, reference))) = (images, &result.images) {
            files.push((dir.join(format!("{:02}-gpu.png", k + 1)), ImageKind::Png.encode(gpu)?));
            files.push((dir.join(format!("{:02}-reference.png", k + 1)), ImageKind::Png.encode(reference)?));
        }
        results.push(result);
    }
    let table = hard_case_check::table(&results);
    println!("{} at {}×{}\n\n{table}", offscreen.context.adapter_summary(), size.0, size.1);
    if let Some(path) = out {
        files.push((path.to_owned(), table.into_bytes()));
    }
    write_set(&files)?;
    Ok(results.iter().all(|r| r.passed))
}

fn render(args: &RenderArgs) -> Result<()> {
    fsio::resolve_destination(&args.out)?;
    let kind = ImageKind::of(&args.out)
        .ok_or_else(|| anyhow::anyhow!("`{}`: the output must end in .png, .jpg or .jpeg", shown(&args.out)))?;
    let (mut scene, mask, paint) = scene_of(args)?;
    if let Some(path) = &args.quality {
        let quality = preset::load_quality(path)?;
        scene = quality.apply(&scene);
        println!("quality from {}: {}", shown(path), quality.chosen_for);
    }
    let layers = BlendLayers { pattern: &mask, paint: paint.as_ref() };
    let (w, h) = args.size;
    if phongmix::geometry::auto::has_auto(&scene) {
        let textures = phongmix::geometry::auto::Textures::of(layers);
        println!("auto: {}", phongmix::geometry::auto::plan_once(&scene, (w, h), textures));
    }
    let (image, renderer) = if args.reference {
        let supersample = args.supersample.unwrap_or(2);
        let options = ReferenceOptions { supersample, raster_grid: None };
        let spp = supersample * supersample;
        (render_reference(&scene, layers, w, h, options)?.to_rgba8(), format!("f64 reference, {spp} samples/pixel"))
    } else {
        let supersample = args.supersample.unwrap_or(1);
        let mut offscreen = OffscreenRenderer::new()?;
        let image = phongmix::gpu::render_image(&mut offscreen, &scene, layers, (w, h), supersample)?;
        let spp = supersample * supersample;
        (image, format!("{}, {spp} samples/pixel", offscreen.context.adapter_summary()))
    };
    write_set(&[(args.out.clone(), kind.encode(&image)?)])?;
    println!("wrote {} ({w}×{h}, {renderer})", shown(&args.out));
    Ok(())
}

/// Writes every file, replacing old ones only once all new ones are complete.
fn write_set(files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    let set: Vec<(&Path, &[u8])> = files.iter().map(|(p, b)| (p.as_path(), b.as_slice())).collect();
    fsio::Writer::default().write_set(&set)?;
    Ok(())
}

/// The error and its causes, each said once (a cause whose text the message
/// already holds is not repeated).
fn error_text(error: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in error.chain() {
        let part = cause.to_string();
        if !text.contains(&part) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&part);
        }
    }
    text
}

fn run(cli: Cli) -> Result<ExitCode> {
    // Options such as --memory-budget go before or after the subcommand; a
    // preset to open goes only without one.
    if let (Some(preset), Some(_)) = (&cli.preset, &cli.command) {
        anyhow::bail!("`{}`: a preset opens the editor and cannot go with a subcommand", shown(preset));
    }
    if let Some(bytes) = cli.memory_budget {
        phongmix::budget::set_limit(bytes);
    }
    match cli.command {
        Some(Command::Render(args)) => render(&args).map(|()| ExitCode::SUCCESS),
        Some(Command::Check { files }) => Ok(if check(&files) { ExitCode::SUCCESS } else { ExitCode::FAILURE }),
        Some(Command::Bench { preset, size, out, target_flip, budget_ms }) => {
            let goal = match (target_flip, budget_ms) {
                (Some(e), _) => Some(Goal::TargetFlip(e)),
                (None, Some(t)) => Some(Goal::BudgetMs(t)),
                (None, None) => None,
            };
            cli_bench::bench(preset.as_deref(), size, &out, goal).map(|()| ExitCode::SUCCESS)
        }
        Some(Command::CheckHardCases { size, out, images }) => {
            let passed = check_hard_cases(size, out.as_deref(), images.as_deref())?;
            Ok(if passed { ExitCode::SUCCESS } else { ExitCode::FAILURE })
        }
        Some(Command::Inspect { preset, size, pixel }) => {
            cli_inspect::inspect(preset.as_deref(), size, pixel).map(|()| ExitCode::SUCCESS)
        }
        Some(Command::Export(args)) => cli_export::export(&args).map(|()| ExitCode::SUCCESS),
        Some(Command::Mask { out, size }) => {
            fsio::resolve_destination(&out)?;
            figure_mask(size).save(&out)?;
            println!("wrote {}", shown(&out));
            Ok(ExitCode::SUCCESS)
        }
        None => Ok(phongmix::ui::run(cli.preset).map(|()| ExitCode::SUCCESS)?),
    }
}

fn main() -> ExitCode {
    phongmix::allocator::reexec_with_tunables();
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("phongmix: {}", error_text(&e));
            ExitCode::FAILURE
        }
    }
}
