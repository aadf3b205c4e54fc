//! The OBJ reader's numbers: a word of bytes to the f32 Rust's own parser
//! gives, bit for bit, with the usual short decimals (`-0.7071068`,
//! `1.5e-3`) taken on a fast path and everything else (long mantissas,
//! far exponents, `inf`, `NaN`, anything malformed) handed to
//! `str::parse::<f32>`, so what is accepted and what each word means is
//! exactly the standard library's.
//!
//! The fast path is Clinger's: a mantissa below 2⁵³ times a power of ten
//! up to 10²² is one correctly rounded f64 operation. Its rounding to f32
//! is then exact too unless the f64 sits exactly halfway between two f32s
//! (double rounding could go the wrong way): that case, and results outside
//! f32's normal range, take the slow path.

/// The powers of ten f64 holds exactly.
const POWERS: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// `word` as `str::parse::<f32>` reads it (None: not a number, or not UTF-8).
pub(super) fn parse_f32(word: &[u8]) -> Option<f32> {
    fast(word).or_else(|| std::str::from_utf8(word).ok()?.parse().ok())
}

/// The fast path, or None when `word` is not a short plain decimal.
fn fast(word: &[u8]) -> Option<f32> {
    let (negative, rest) = match word.first()? {
        b'-' => (true, &word[1..]),
        b'+' => (false, &word[1..]),
        _ => (false, word),
    };
    let (mantissa, whole, rest) = digits(rest, 0, 0)?;
    let (mantissa, fraction, rest) = match rest.first() {
        Some(b'.') => {
            let (m, n, rest) = digits(&rest[1..], mantissa, whole)?;
            (m, n - whole, rest)
        }
        _ => (mantissa, 0, rest),
    };
    if whole + fraction == 0 {
        return None;
    }
    let exponent = match rest.first() {
        None => 0,
        Some(b'e' | b'E') => exponent(&rest[1..])?,
        Some(_) => return None,
    };
    let power = exponent - fraction as i32;
    if mantissa >= 1 << 53 || power.unsigned_abs() as usize >= POWERS.len() {
        return None;
    }
    let exact = mantissa as f64;
    let value = if power >= 0 { exact * POWERS[power as usize] } else { exact / POWERS[(-power) as usize] };
    // f64 keeps 29 bits more than f32: exactly half of them is a tie.
    let halfway = value.to_bits() & ((1 << 29) - 1) == 1 << 28;
    let normal = value == 0.0 || (f64::from(f32::MIN_POSITIVE)..=f64::from(f32::MAX)).contains(&value);
    if halfway || !normal {
        return None;
    }
    let value = value as f32;
    Some(if negative { -value } else { value })
}

/// Decimal digits at the start of `text` appended to `mantissa` (which
/// holds `count` digits): the new mantissa, the digit count and the rest.
/// None past 19 digits (the slow path takes those).
fn digits(text: &[u8], mut mantissa: u64, mut count: usize) -> Option<(u64, usize, &[u8])> {
    let run = text.iter().take_while(|b| b.is_ascii_digit()).count();
    if count + run > 19 {
        return None;
    }
    for &d in &text[..run] {
        mantissa = mantissa * 10 + u64::from(d - b'0');
    }
    count += run;
    Some((mantissa, count, &text[run..]))
}

/// An exponent's optional sign and 1 to 4 digits, the rest of the word empty.
fn exponent(text: &[u8]) -> Option<i32> {
    let (negative, text) = match text.first()? {
        b'-' => (true, &text[1..]),
        b'+' => (false, &text[1..]),
        _ => (false, text),
    };
    if text.is_empty() || text.len() > 4 || !text.iter().all(u8::is_ascii_digit) {
        return None;
    }
    let value = text.iter().fold(0i32, |v, &d| v * 10 + i32::from(d - b'0'));
    Some(if negative { -value } else { value })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn same_as_std(word: &str) {
        let ours = parse_f32(word.as_bytes()).map(f32::to_bits);
        let std = word.parse::<f32>().ok().map(f32::to_bits);
        assert_eq!(ours, std, "`{word}`");
    }

    #[test]
    fn words_read_as_the_standard_library_reads_them() {
        for word in [
            "0",
            "-0",
            "+0",
            "1",
            "-1",
            ".5",
            "5.",
            "-.5",
            "0.1",
            "0.7071068",
            "-0.70710677",
            "1e5",
            "1E+5",
            "1.5e-3",
            "3.4028235e38",
            "3.4028236e38",
            "1e39",
            "1e-38",
            "1e-45",
            "1e-46",
            "16777217",
            "16777216.5",
            "0.30000001192092896",
            "1234567890123456789",
            "12345678901234567890",
            "inf",
            "-inf",
            "NaN",
            "infinity",
            "",
            ".",
            "-",
            "+",
            "e5",
            "1e",
            "1e+",
            "1.2.3",
            "1,5",
            "0x10",
            "1_0",
            " 1",
            "1 ",
            "--1",
            "1e99999",
            "٣",
            "1e0000001",
        ] {
            same_as_std(word);
        }
    }

    #[test]
    fn halfway_cases_take_the_slow_path_and_round_as_the_standard_library_does() {
        // 1 + 2⁻²⁴ lies halfway between two f32s; its neighbours just past it.
        for word in ["1.000000059604644775390625", "1.00000005960464477539", "16777217.0", "33554434", "33554435"] {
            same_as_std(word);
        }
    }

    proptest! {
        #[test]
        fn any_f32_written_any_usual_way_reads_back_bit_for_bit(bits in any::<u32>(), digits in 1usize..12) {
            let value = f32::from_bits(bits);
            for word in [format!("{value}"), format!("{value:e}"), format!("{value:.digits$}"), format!("{value:.digits$e}")] {
                same_as_std(&word);
            }
        }

        #[test]
        fn any_short_decimal_reads_as_the_standard_library_reads_it(
            mantissa in 0u64..100_000_000_000, point in 0usize..12, exponent in -50i32..50, sign in 0..3usize
        ) {
            let mut text = mantissa.to_string();
            let at = point.min(text.len());
            text.insert(at, '.');
            let sign = ["", "-", "+"][sign];
            same_as_std(&format!("{sign}{text}"));
            same_as_std(&format!("{sign}{text}e{exponent}"));
        }
    }
}
