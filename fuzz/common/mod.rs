#![allow(dead_code)] // each target uses part of it
//! What every fuzz target shares: a small memory budget (so a file that
//! asks for gigabytes is refused the way it would be on a small machine,
//! not allowed by a large one), a private folder for inputs that only a
//! file path reaches, and the model pipeline an import runs.

use std::path::{Path, PathBuf};
use std::sync::Once;

use phongmix::model::{self, ModelFormat};

/// The budget every target runs under: 64 MiB.
pub const FUZZ_BUDGET: u64 = 64 << 20;

/// The slowest a reader may be: 1 s per MB of input, plus a floor for
/// the fixed cost of one input under the sanitizer and coverage
/// instrumentation (about 10× release: an import's fixed 512² texture
/// coordinate check alone takes ~180 ms here for a cube whose faces each
/// span the whole texture, ~15 ms in release).
pub const SLOW_FLOOR_MS: f64 = 500.0;

/// Runs one input through `read`; an input slower than [`SLOW_FLOOR_MS`]
/// plus 1 s per MB is a failure (libFuzzer keeps it as a crasher), so a
/// run's clean end means no input was slow.
pub fn timed(bytes: &[u8], read: impl FnOnce()) {
    let started = std::time::Instant::now();
    read();
    let took_ms = started.elapsed().as_secs_f64() * 1e3;
    let allowed_ms = SLOW_FLOOR_MS + bytes.len() as f64 / 1e3;
    assert!(
        took_ms <= allowed_ms,
        "slow input: {took_ms:.0} ms for {} bytes (allowed {allowed_ms:.0} ms)",
        bytes.len()
    );
}

/// Sets the small budget once per process.
pub fn init() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| phongmix::budget::set_limit(FUZZ_BUDGET));
}

/// This process's scratch folder (under /dev/shm when it exists, so
/// writing an input costs no disk), made once.
pub fn scratch() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let base = if Path::new("/dev/shm").is_dir() { PathBuf::from("/dev/shm") } else { std::env::temp_dir() };
        let dir = base.join(format!("phongmix-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("scratch folder");
        dir
    })
}

/// Writes `bytes` to `name` in the scratch folder and returns its path.
pub fn write_input(name: &str, bytes: &[u8]) -> PathBuf {
    let path = scratch().join(name);
    std::fs::write(&path, bytes).expect("scratch write");
    path
}

/// What importing a model file does, from its bytes: parse (every check
/// before the third-party parser included), centre, check its texture
/// coordinates, derive normals and tangents, and build the picking index.
/// Every error must format (messages are part of what is fuzzed).
pub fn import_model(bytes: &[u8], format: ModelFormat, name: &str) {
    init();
    let path = scratch().join(name);
    match model::parse(bytes, format, &path) {
        Ok(data) => {
            let stored = phongmix::geometry::adopt_model(data);
            match phongmix::geometry::prepared_model_mesh(&stored, phongmix::geometry::DEFAULT_CREASE_DEG) {
                Ok(mesh) => drop(phongmix::geometry::PickIndex::new(&mesh)),
                Err(e) => drop(e.to_string()),
            }
            let _ = stored.data.report.banner();
        }
        Err(e) => drop(e.to_string()),
    }
}

/// What decoding a mask or paint-layer image does, from its bytes: the
/// header checks, the budget, the decode; the error must format.
pub fn decode_image<T>(bytes: &[u8], name: &str, decode: fn(&Path, &[u8]) -> Result<T, phongmix::mask::MaskError>) {
    init();
    if let Err(e) = decode(Path::new(name), bytes) {
        drop(e.to_string());
    }
}
