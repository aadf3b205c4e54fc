//! Property tests of the preset parser: arbitrary bytes and mutated valid
//! presets never panic, and whatever parses is a valid scene that survives a
//! save/parse round trip. 12 000 cases of whole files, plus 6 000 of the field locator.

use std::path::Path;

use proptest::prelude::*;
use proptest::sample::Index;

use phongmix::preset;

const SEED: &str = include_str!("../../presets/seed-tube.ron");

include!("../support/fuzz_tokens.rs");

/// Applies one edit: 0 replace a char, 1 delete a run, 2 insert a token, 3 duplicate a run.
fn mutate(text: &mut String, at: Index, op: u8, pick: u8) {
    let chars: Vec<char> = text.chars().collect();
    let i = at.index(chars.len().max(1)).min(chars.len());
    let token = TOKENS[pick as usize % TOKENS.len()];
    let run = 1 + pick as usize % 12;
    let end = (i + run).min(chars.len());
    let head: String = chars[..i].iter().collect();
    let tail: String = chars[end..].iter().collect();
    let middle: String = chars[i..end].iter().collect();
    *text = match op {
        0 => format!("{head}{token}{tail}"),
        1 => format!("{head}{tail}"),
        2 => format!("{head}{token}{middle}{tail}"),
        _ => format!("{head}{middle}{middle}{tail}"),
    };
}

fn check(text: &str) {
    let path = Path::new("fuzz.ron");
    match preset::parse(path, text) {
        Ok(file) => {
            assert_eq!(file.scene.validate(), Ok(()), "whatever parses is valid");
            let again = preset::parse(path, &preset::to_text(&file).expect("serializes")).expect("re-parses");
            assert_eq!(again, file);
        }
        Err(e) => {
            let message = e.to_string();
            assert!(message.contains("fuzz.ron"), "names the file: {message}");
            assert!(!message.contains("field ``") && !message.contains(".?") && !message.contains("`?`"), "{message}");
            for internal in ["VersionProbe", "PresetFileV1", "SceneV1", "LightV1", "PresetFile", "serde_stacker"] {
                assert!(!message.contains(internal), "no internal names: {message}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..1500)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn mutated_presets_never_panic(edits in proptest::collection::vec((any::<Index>(), 0u8..4, any::<u8>()), 1..6)) {
        let mut text = SEED.to_owned();
        for (at, op, pick) in edits {
            mutate(&mut text, at, op, pick);
        }
        check(&text);
    }

    #[test]
    fn locating_any_path_in_any_text_never_panics(text in "[(){}\\[\\],:a-z0-9 \n\"/*]{0,300}", path in "[a-z0-9.\\[\\]]{0,24}") {
        if let Some(p) = preset::locate(&text, &path) {
            prop_assert!(p.line >= 1 && p.col >= 1 && p.line <= text.lines().count().max(1));
        }
    }
}
