//! OBJ texts drawn from a grammar of valid and broken elements (positions
//! with 2 to 5 numbers, texture coordinates, normals, faces of 1 to 5
//! corners in every corner form with indices before, past and at zero,
//! relative ones, objects, comments, polylines, junk): the import never
//! panics, and a file its reader refuses is always explained by a line —
//! the fast reader and the line-by-line diagnosis apply the same rules.

use std::path::Path;

use phongmix::model::{self, ModelFormat};
use proptest::prelude::*;

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => (-3i32..4).prop_map(|v| format!("{v}")),
        4 => (-100i32..100).prop_map(|v| format!("{}.{}", v / 10, v.abs() % 10)),
        1 => Just("x".to_owned()),
        1 => Just("1e".to_owned()),
        1 => Just("0".to_owned()),
    ]
}

fn numbers(count: std::ops::Range<usize>) -> impl Strategy<Value = String> {
    prop::collection::vec(number(), count).prop_map(|v| v.join(" "))
}

fn index() -> impl Strategy<Value = String> {
    prop_oneof![6 => (1i32..7).prop_map(|i| i.to_string()), 2 => (-4i32..0).prop_map(|i| i.to_string()), 1 => Just("0".to_owned()), 1 => Just("99".to_owned())]
}

fn corner() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => index(),
        2 => (index(), index()).prop_map(|(v, t)| format!("{v}/{t}")),
        2 => (index(), index()).prop_map(|(v, n)| format!("{v}//{n}")),
        2 => (index(), index(), index()).prop_map(|(v, t, n)| format!("{v}/{t}/{n}")),
        1 => index().prop_map(|v| format!("{v}/")),
        1 => Just("a".to_owned()),
    ]
}

fn line() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => numbers(2..6).prop_map(|n| format!("v {n}")),
        3 => numbers(0..4).prop_map(|n| format!("vt {n}")),
        3 => numbers(2..5).prop_map(|n| format!("vn {n}")),
        8 => prop::collection::vec(corner(), 1..6).prop_map(|c| format!("f {}", c.join(" "))),
        1 => Just("o part".to_owned()),
        1 => Just("g".to_owned()),
        1 => Just("# a comment".to_owned()),
        1 => Just("v 0 0 0 # trailing".to_owned()),
        1 => Just("l 1 2 3".to_owned()),
        1 => Just("usemtl red".to_owned()),
        1 => Just(String::new()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn a_refused_obj_is_explained_by_its_line(lines in prop::collection::vec(line(), 0..24)) {
        let text = lines.join("\n");
        if let Err(e) = model::parse(text.as_bytes(), ModelFormat::Obj, Path::new("drawn.obj")) {
            let message = e.to_string();
            prop_assert!(message.contains("drawn.obj"), "{message}");
            prop_assert!(!message.contains("is not an OBJ file phongmix can read"), "no line explains it:\n{text}\n{message}");
        }
    }
}
