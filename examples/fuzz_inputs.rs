//! Fuzzes the real loaders outside CI: mutated presets through
//! `preset::load` and mutated mask files through `BlendMask::load`, every
//! input written to disk first so the guarded read path is exercised too.
//! Prints how many inputs reached each stage and the number of panics.
//!
//! `cargo run --release --example fuzz_inputs -- PRESETS MASKS` (defaults
//! 100000 and 10000); `scripts/fuzz` runs it.

use std::panic::{AssertUnwindSafe, catch_unwind};

use phongmix::mask::BlendMask;
use phongmix::preset;

const SEED: &str = include_str!("../presets/seed-tube.ron");
include!("../tests/support/fuzz_tokens.rs");

/// xorshift64*: reproducible streams without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn mutate_text(rng: &mut Rng, text: &str) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for _ in 0..1 + rng.below(5) {
        let i = rng.below(chars.len() + 1).min(chars.len());
        let end = (i + 1 + rng.below(12)).min(chars.len());
        let token: Vec<char> = TOKENS[rng.below(TOKENS.len())].chars().collect();
        match rng.below(4) {
            0 => drop(chars.splice(i..end, token)),
            1 => drop(chars.drain(i..end)),
            2 => drop(chars.splice(i..i, token)),
            _ => {
                let run: Vec<char> = chars[i..end].to_vec();
                chars.splice(i..i, run);
            }
        }
    }
    chars.into_iter().collect()
}

fn mutate_bytes(rng: &mut Rng, bytes: &[u8]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    for _ in 0..1 + rng.below(8) {
        let i = rng.below(out.len());
        match rng.below(4) {
            0 => out[i] = rng.next() as u8,
            1 => out.truncate(i.max(8)),
            2 => out[i] ^= 1 << rng.below(8),
            _ => {
                let patch = (rng.next() as u32).to_be_bytes();
                let end = (i + 4).min(out.len());
                out[i..end].copy_from_slice(&patch[..end - i]);
            }
        }
    }
    out
}

/// CRC-32 (the PNG polynomial), bit by bit.
fn crc32(bytes: &[u8]) -> u32 {
    !bytes.iter().fold(!0u32, |crc, &b| {
        (0..8).fold(crc ^ u32::from(b), |c, _| if c & 1 == 1 { (c >> 1) ^ 0xedb8_8320 } else { c >> 1 })
    })
}

/// Recomputes every chunk's CRC so a mutated PNG gets past the checksum to
/// the header, size and zlib checks behind it.
fn fix_png_crcs(bytes: &mut [u8]) {
    let mut at = 8;
    while at + 12 <= bytes.len() {
        let len = u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]) as usize;
        let Some(end) = (at + 8).checked_add(len).filter(|e| e + 4 <= bytes.len()) else { return };
        let crc = crc32(&bytes[at + 4..end]);
        bytes[end..end + 4].copy_from_slice(&crc.to_be_bytes());
        at = end + 4;
    }
}

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<usize>().unwrap_or(0));
    let (presets, masks) = (args.next().unwrap_or(100_000), args.next().unwrap_or(10_000));
    let dir = tempfile::tempdir().expect("a temporary folder");
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut loaded, mut differ, mut panics) = (0, 0, 0);
    let path = dir.path().join("fuzz.ron");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/presets/seed-tube.mask.png"),
        dir.path().join("seed-tube.mask.png"),
    )
    .expect("the seed mask");
    let base = preset::parse(&path, SEED).expect("the seed parses");
    for _ in 0..presets {
        let text = mutate_text(&mut rng, SEED);
        std::fs::write(&path, &text).expect("write the input");
        match catch_unwind(AssertUnwindSafe(|| preset::load(&path).map(|l| l.scene))) {
            Ok(Ok(scene)) => {
                loaded += 1;
                differ += usize::from(scene != base.scene);
                assert_eq!(scene.validate(), Ok(()), "whatever loads is valid");
            }
            Ok(Err(e)) => assert!(e.to_string().contains("fuzz.ron"), "names the file: {e}"),
            Err(_) => panics += 1,
        }
    }
    println!("presets: {presets} inputs, {loaded} loaded ({differ} differ from the seed), {panics} panics");
    let seeds = [
        BlendMask::filled(16, 16, 0.5).to_png(),
        BlendMask::from_values(33, 7, (0..231).map(|i| (i as f32 * 0.37).sin().abs()).collect()).to_png(),
        std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/presets/seed-tube.mask.png")).expect("the seed mask"),
    ];
    let (mut decoded, mut mask_panics) = (0, 0);
    let mask_path = dir.path().join("fuzz.png");
    for k in 0..masks {
        let mut bytes = mutate_bytes(&mut rng, &seeds[k % seeds.len()]);
        if k % 2 == 0 {
            fix_png_crcs(&mut bytes);
        }
        std::fs::write(&mask_path, bytes).expect("write the input");
        match catch_unwind(|| BlendMask::load(&mask_path)) {
            Ok(Ok(_)) => decoded += 1,
            Ok(Err(e)) => assert!(e.to_string().contains("fuzz.png"), "names the file: {e}"),
            Err(_) => mask_panics += 1,
        }
    }
    println!("masks: {masks} inputs, {decoded} decoded, {mask_panics} panics");
    if panics + mask_panics > 0 {
        std::process::exit(1);
    }
}
