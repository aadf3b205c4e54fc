//! The `phongmix` command line: wiring only.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};

use phongmix::gpu::OffscreenRenderer;
use phongmix::mask::{BlendMask, figure_mask};
use phongmix::scene::{Scene, ShadingMode, ShapeKind};
use phongmix::shading::{ReferenceOptions, render_reference};

/// Largest image side `render` accepts.
const MAX_SIDE: u32 = 16384;

#[derive(Parser)]
#[command(
    name = "phongmix",
    version,
    about = "Two-material Phong shading on a toroidal-spiral tube, a sphere or a plane"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render the default scene headless to a PNG (without a subcommand, the editor opens).
    Render(RenderArgs),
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
    /// Which surface to render.
    #[arg(long, value_enum, default_value = "tube")]
    shape: ShapeArg,
    /// Image size as WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = parse_size)]
    size: (u32, u32),
    /// Output PNG.
    #[arg(long, default_value = "phongmix.png")]
    out: PathBuf,
    /// Shading mode.
    #[arg(long, value_enum, default_value = "phong")]
    mode: ModeArg,
    /// Blend mask image (red channel = β); default: the built-in figure.
    #[arg(long)]
    mask: Option<PathBuf>,
    /// Render with the CPU f64 reference instead of the GPU.
    #[arg(long)]
    reference: bool,
    /// Reference samples per pixel along each axis.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=8))]
    supersample: u32,
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(|| format!("`{text}` is not WIDTHxHEIGHT (e.g. 800x600)"))?;
    let side = |s: &str| -> Result<u32, String> {
        let v: u32 = s.trim().parse().map_err(|_| format!("`{s}` in `{text}` is not a whole number"))?;
        if (1..=MAX_SIDE).contains(&v) { Ok(v) } else { Err(format!("{v} in `{text}` is outside 1..={MAX_SIDE}")) }
    };
    Ok((side(w)?, side(h)?))
}

fn scene_of(args: &RenderArgs) -> Scene {
    let kind = match args.shape {
        ShapeArg::Tube => ShapeKind::Tube,
        ShapeArg::Sphere => ShapeKind::Sphere,
        ShapeArg::Plane => ShapeKind::Plane,
    };
    let mut scene = Scene::with_shape(kind);
    scene.shading = match args.mode {
        ModeArg::Phong => ShadingMode::TwoMaterialPhong,
        ModeArg::Modulated => ShadingMode::Modulated,
        ModeArg::Mask => ShadingMode::BlendMask,
    };
    scene
}

fn render(args: &RenderArgs) -> Result<()> {
    let scene = scene_of(args);
    let mask = match &args.mask {
        Some(path) => BlendMask::load(path)?,
        None => BlendMask::default(),
    };
    let (w, h) = args.size;
    let (image, renderer) = if args.reference {
        let options = ReferenceOptions { supersample: args.supersample, raster_grid: None };
        let spp = args.supersample * args.supersample;
        (render_reference(&scene, &mask, w, h, options).to_rgba8(), format!("f64 reference, {spp} samples/pixel"))
    } else {
        let mut offscreen = OffscreenRenderer::new()?;
        (offscreen.render_rgba8(&scene, &mask, (w, h))?, offscreen.context.adapter_summary())
    };
    save_png(&image, &args.out)?;
    println!("wrote {} ({w}×{h}, {renderer})", args.out.display());
    Ok(())
}

fn save_png(image: &image::RgbaImage, path: &Path) -> Result<()> {
    let mut bytes = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)?;
    phongmix::atomic_file::write(path, &bytes).with_context(|| format!("cannot write `{}`", path.display()))
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Render(args)) => render(&args),
        Some(Command::Mask { out, size }) => {
            figure_mask(size).save(&out)?;
            println!("wrote {}", out.display());
            Ok(())
        }
        None => phongmix::ui::run().map_err(|e| anyhow::anyhow!("the editor could not start: {e}")),
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("phongmix: {e:#}");
            ExitCode::FAILURE
        }
    }
}
