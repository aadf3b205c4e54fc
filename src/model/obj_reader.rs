//! OBJ text read on every core, in work bounded by the file's size. The
//! text is cut into chunks at line ends; a first pass counts each chunk's
//! positions, texture coordinates, normals and triangle corners, so the
//! memory budget is asked for every array before it exists and every
//! chunk knows how many of each are defined before it (relative indices
//! and "defined before it" are resolved in the chunk). A second pass
//! parses the chunks; faces become fans of triangles; corners are welded
//! into vertices by sorting, in order of first appearance. Any malformed
//! element stops it: the caller then reads the file line by line for the
//! message (`obj_file`), which applies the same rules.

use rayon::prelude::*;

use super::obj_number::parse_f32;
use crate::budget::{self, BudgetError};

/// A corner's 0-based indices: position, texture coordinate, normal ([`NONE`]: absent).
pub(super) type Corner = [u32; 3];
/// An index the corner does not give.
pub(super) const NONE: u32 = u32::MAX;

/// Lines between two looks at the import's cancel request.
const POLL_LINES: usize = 1 << 15;

/// One object (`o` or `g`) as read: its name and its triangles.
pub(super) struct ObjObject {
    /// Its name (`unnamed_object` before any `o` or `g`, as other readers call it).
    pub name: String,
    /// Its vertices: the distinct corners, in order of first appearance.
    pub vertices: Vec<Corner>,
    /// Its triangles, into `vertices`.
    pub indices: Vec<u32>,
}

/// What the file holds.
pub(super) struct ObjText {
    /// `v` (divided by w where given).
    pub positions: Vec<[f32; 3]>,
    /// `vt` (v = 0 where only u is given).
    pub uvs: Vec<[f32; 2]>,
    /// `vn`.
    pub normals: Vec<[f32; 3]>,
    /// The objects with triangles, in file order.
    pub objects: Vec<ObjObject>,
    /// Points, polylines and faces of one or two corners: left out.
    pub left_out: u32,
}

/// Why reading stopped.
#[derive(Debug)]
pub(super) enum Stop {
    /// An element that is not one: the file needs a line-by-line look.
    Malformed,
    /// The import was cancelled.
    Cancelled,
    /// An array over the memory budget (or refused by the system).
    Budget(BudgetError),
}

impl From<BudgetError> for Stop {
    fn from(cause: BudgetError) -> Self {
        Self::Budget(cause)
    }
}

/// How many of each a chunk defines: v, vt, vn, triangle corners.
type Counts = [usize; 4];

/// What one chunk read.
#[derive(Default)]
struct Chunk {
    positions: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    normals: Vec<[f32; 3]>,
    corners: Vec<Corner>,
    /// Where an `o` or `g` starts an object: (corners before it in the chunk, its name).
    objects: Vec<(usize, String)>,
    left_out: u32,
}

/// Reads OBJ `text` (see the module docs).
pub(super) fn read(text: &[u8]) -> Result<ObjText, Stop> {
    let cancel = crate::cancel::current();
    let chunks = split(text);
    let counts: Vec<Counts> = chunks.par_iter().map(|c| count(c)).collect();
    ask_budget(&counts)?;
    let mut bases = Vec::with_capacity(chunks.len());
    let mut total = [0usize; 4];
    for c in &counts {
        bases.push(total);
        (0..4).for_each(|k| total[k] += c[k]);
    }
    let read: Vec<Result<Chunk, Stop>> = chunks
        .par_iter()
        .zip(&counts)
        .zip(&bases)
        .map(|((text, counts), base)| parse_chunk(text, counts, base, &cancel))
        .collect();
    let mut parsed = Vec::with_capacity(read.len());
    for chunk in read {
        parsed.push(chunk?);
    }
    gather(parsed, total, &cancel)
}

/// The text cut at line ends into chunks of about a megabyte or more, a few per core.
fn split(text: &[u8]) -> Vec<&[u8]> {
    let size = (text.len() / (rayon::current_num_threads() * 4)).max(1 << 20);
    let mut chunks = Vec::new();
    let mut rest = text;
    while rest.len() > size {
        let cut = rest[size..].iter().position(|&b| b == b'\n').map_or(rest.len(), |k| size + k + 1);
        let (chunk, after) = rest.split_at(cut);
        chunks.push(chunk);
        rest = after;
    }
    if !rest.is_empty() {
        chunks.push(rest);
    }
    chunks
}

/// The lines of `text` (split at `\n`; a `\r` before it is white space).
fn lines(text: &[u8]) -> impl Iterator<Item = &[u8]> {
    let mut rest = Some(text);
    std::iter::from_fn(move || {
        let text = rest?;
        match memchr::memchr(b'\n', text) {
            Some(end) => {
                rest = Some(&text[end + 1..]);
                Some(&text[..end])
            }
            None => {
                rest = None;
                (!text.is_empty()).then_some(text)
            }
        }
    })
}

/// A line's first word and what follows it.
fn keyword(line: &[u8]) -> (&[u8], &[u8]) {
    let start = line.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(line.len());
    let line = &line[start..];
    let end = line.iter().position(u8::is_ascii_whitespace).unwrap_or(line.len());
    let (word, rest) = line.split_at(end);
    // A comment right after the keyword (`v# …`) ends it.
    match word.iter().position(|&b| b == b'#') {
        Some(hash) => (&word[..hash], &[]),
        None => (word, rest),
    }
}

/// The words after the keyword, up to a `#` comment (split at ASCII white
/// space, as `str::split_ascii_whitespace` splits; a word that is not
/// UTF-8 is no number and no corner). `comments`: whether the chunk has a
/// `#` anywhere (most files have none, and then no line is searched for one).
fn words(rest: &[u8], comments: bool) -> impl Iterator<Item = &[u8]> {
    let rest = if comments { memchr::memchr(b'#', rest).map_or(rest, |hash| &rest[..hash]) } else { rest };
    rest.split(u8::is_ascii_whitespace).filter(|w| !w.is_empty())
}

/// The first pass: how many positions, texture coordinates, normals and
/// triangle corners a chunk defines.
fn count(text: &[u8]) -> Counts {
    let comments = memchr::memchr(b'#', text).is_some();
    let mut counts = [0; 4];
    for line in lines(text) {
        match keyword(line) {
            (b"v", _) => counts[0] += 1,
            (b"vt", _) => counts[1] += 1,
            (b"vn", _) => counts[2] += 1,
            (b"f", rest) => {
                let corners = words(rest, comments).count();
                counts[3] += 3 * corners.saturating_sub(2);
            }
            _ => {}
        }
    }
    counts
}

/// Asks the budget for every array the read makes: the chunks' and the
/// whole file's attribute lists, and per corner its chunk's copy, the
/// whole list, the weld's sort keys and the triangle indices.
fn ask_budget(counts: &[Counts]) -> Result<(), BudgetError> {
    let sum = |k: usize| counts.iter().map(|c| c[k] as u64).sum::<u64>();
    let (v, vt, vn, corners) = (sum(0), sum(1), sum(2), sum(3));
    let bytes = 2 * (v * 12 + vt * 8 + vn * 12) + corners * (12 + 12 + 16 + 4);
    budget::check(|| format!("reading an OBJ of {} triangles", corners / 3), bytes)
}

/// The second pass over one chunk, whose first line follows `base` of
/// each element.
fn parse_chunk(text: &[u8], counts: &Counts, base: &Counts, cancel: &crate::cancel::Cancel) -> Result<Chunk, Stop> {
    let what = || "an OBJ chunk's lists".to_owned();
    let mut chunk = Chunk {
        positions: budget::try_vec(what, counts[0])?,
        uvs: budget::try_vec(what, counts[1])?,
        normals: budget::try_vec(what, counts[2])?,
        corners: budget::try_vec(what, counts[3])?,
        ..Chunk::default()
    };
    let mut face = Vec::new();
    let comments = memchr::memchr(b'#', text).is_some();
    for (k, line) in lines(text).enumerate() {
        if k % POLL_LINES == 0 && cancel.is_cancelled() {
            return Err(Stop::Cancelled);
        }
        let (keyword, rest) = keyword(line);
        match keyword {
            b"v" => chunk.positions.push(position(words(rest, comments))?),
            b"vt" => chunk.uvs.push(texcoord(words(rest, comments))?),
            b"vn" => chunk.normals.push(normal(words(rest, comments))?),
            b"f" => {
                let defined =
                    [base[0] + chunk.positions.len(), base[1] + chunk.uvs.len(), base[2] + chunk.normals.len()];
                face.clear();
                for word in words(rest, comments) {
                    face.push(corner(word, defined).ok_or(Stop::Malformed)?);
                }
                if face.len() < 3 {
                    chunk.left_out += 1;
                }
                for k in 1..face.len().saturating_sub(1) {
                    chunk.corners.extend([face[0], face[k], face[k + 1]]);
                }
            }
            b"l" | b"p" => chunk.left_out += 1,
            b"o" | b"g" => chunk.objects.push((chunk.corners.len(), object_name(line))),
            _ => {}
        }
    }
    Ok(chunk)
}

/// Up to 7 numbers into `out`: how many (None: one is no number, or more than 7).
fn numbers<'a>(words: impl Iterator<Item = &'a [u8]>, out: &mut [f32; 7]) -> Option<usize> {
    let mut n = 0;
    for word in words {
        *out.get_mut(n)? = parse_f32(word)?;
        n += 1;
    }
    Some(n)
}

/// `v x y z`, `v x y z w` (divided by w ≠ 0) or `v x y z r g b`.
fn position<'a>(words: impl Iterator<Item = &'a [u8]>) -> Result<[f32; 3], Stop> {
    let mut v = [0.0; 7];
    match numbers(words, &mut v) {
        Some(3 | 6) => Ok([v[0], v[1], v[2]]),
        Some(4) if v[3] != 0.0 => Ok([v[0] / v[3], v[1] / v[3], v[2] / v[3]]),
        _ => Err(Stop::Malformed),
    }
}

/// `vt u`, `vt u v` or `vt u v w`.
fn texcoord<'a>(words: impl Iterator<Item = &'a [u8]>) -> Result<[f32; 2], Stop> {
    let mut v = [0.0; 7];
    match numbers(words, &mut v) {
        Some(1..=3) => Ok([v[0], v[1]]),
        _ => Err(Stop::Malformed),
    }
}

/// `vn x y z`.
fn normal<'a>(words: impl Iterator<Item = &'a [u8]>) -> Result<[f32; 3], Stop> {
    let mut v = [0.0; 7];
    match numbers(words, &mut v) {
        Some(3) => Ok([v[0], v[1], v[2]]),
        _ => Err(Stop::Malformed),
    }
}

/// A whole number written in decimal with an optional sign.
fn whole(digits: &[u8]) -> Option<i64> {
    let (negative, digits) = match digits.first()? {
        b'-' => (true, &digits[1..]),
        b'+' => (false, &digits[1..]),
        _ => (false, digits),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut value = 0i64;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        value = value * 10 + i64::from(d - b'0');
    }
    Some(if negative { -value } else { value })
}

/// A face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, each index 1-based
/// (or relative, negative) and among the `defined` before it.
fn corner(word: &[u8], defined: [usize; 3]) -> Option<Corner> {
    let mut parts = word.split(|&b| b == b'/');
    let mut out = [NONE; 3];
    for (slot, part) in parts.by_ref().take(3).enumerate() {
        if part.is_empty() && slot == 1 {
            continue;
        }
        let index = whole(part)?;
        let resolved = match index {
            0 => return None,
            i if i > 0 => i - 1,
            i => defined[slot] as i64 + i,
        };
        if resolved < 0 || resolved >= defined[slot] as i64 {
            return None;
        }
        out[slot] = resolved as u32;
    }
    // `v/` and `v//` name nothing after the slash; four parts are no corner.
    let shape_ok = match word.iter().filter(|&&b| b == b'/').count() {
        0 => true,
        1 => out[1] != NONE,
        _ => out[2] != NONE,
    };
    (shape_ok && parts.next().is_none()).then_some(out)
}

/// The name an `o` or `g` line gives (the rest of the line).
fn object_name(line: &[u8]) -> String {
    let line = String::from_utf8_lossy(line);
    let name = line.trim_start().get(1..).unwrap_or_default().trim();
    if name.is_empty() { "unnamed_object".to_owned() } else { name.to_owned() }
}

/// The chunks joined: lists concatenated, objects cut where an `o` or `g`
/// follows faces (a name before any face renames the object), each welded.
fn gather(chunks: Vec<Chunk>, total: Counts, cancel: &crate::cancel::Cancel) -> Result<ObjText, Stop> {
    let what = || "an OBJ's lists".to_owned();
    let mut text = ObjText {
        positions: budget::try_vec(what, total[0])?,
        uvs: budget::try_vec(what, total[1])?,
        normals: budget::try_vec(what, total[2])?,
        objects: Vec::new(),
        left_out: 0,
    };
    let mut corners: Vec<Corner> = budget::try_vec(what, total[3])?;
    let mut starts: Vec<(usize, String)> = vec![(0, "unnamed_object".to_owned())];
    for chunk in chunks {
        text.positions.extend(chunk.positions);
        text.uvs.extend(chunk.uvs);
        text.normals.extend(chunk.normals);
        text.left_out += chunk.left_out;
        for (at, name) in chunk.objects {
            let at = corners.len() + at;
            match starts.last_mut() {
                Some(last) if last.0 == at => last.1 = name,
                _ => starts.push((at, name)),
            }
        }
        corners.extend(chunk.corners);
    }
    let ends: Vec<usize> = starts.iter().skip(1).map(|s| s.0).chain([corners.len()]).collect();
    for ((start, name), end) in starts.into_iter().zip(ends) {
        if cancel.is_cancelled() {
            return Err(Stop::Cancelled);
        }
        if end > start {
            let (vertices, indices) = super::obj_weld::weld(&corners[start..end])?;
            text.objects.push(ObjObject { name, vertices, indices });
        }
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A strip of `n` quads written with absolute or with relative indices,
    /// in objects of 1000 quads, long enough to span several chunks.
    fn strip(n: usize, relative: bool) -> String {
        let mut text = String::new();
        for k in 0..n {
            if k % 1000 == 0 {
                text.push_str(&format!("o part{}\n", k / 1000));
            }
            // Padding comments so the file crosses chunk ends often.
            text.push_str(&format!("v {k} 0 0 # a position\nv {k} 1 0\nvt 0.{k} 0\n"));
            if k > 0 {
                let (a, b, c, d) = (2 * k - 1, 2 * k + 1, 2 * k + 2, 2 * k);
                text.push_str(&if relative {
                    "f -4/-2 -2/-1 -1/-1 -3/-2\n".to_owned()
                } else {
                    format!("f {a}/{k} {b}/{} {c}/{} {d}/{k}\n", k + 1, k + 1)
                });
            }
        }
        text
    }

    #[test]
    fn relative_indices_and_objects_resolve_across_chunks() {
        let (absolute, relative) = (strip(60_000, false), strip(60_000, true));
        assert!(split(absolute.as_bytes()).len() > 2, "several chunks");
        let (a, r) = (read(absolute.as_bytes()).expect("reads"), read(relative.as_bytes()).expect("reads"));
        assert_eq!(a.positions.len(), 120_000);
        assert_eq!(a.objects.len(), 60, "an object every 1000 quads");
        assert_eq!(a.objects[1].name, "part1");
        for (x, y) in a.objects.iter().zip(&r.objects) {
            assert_eq!((&x.vertices, &x.indices), (&y.vertices, &y.indices), "{}", x.name);
        }
        let triangles: usize = a.objects.iter().map(|o| o.indices.len() / 3).sum();
        assert_eq!(triangles, 2 * 59_999, "each quad a fan of two triangles");
    }

    #[test]
    fn what_is_no_element_stops_the_read() {
        for text in [
            "v 0 0\n",
            "v 0 0 0 0\n",
            "vn 0 0 1 1\n",
            "vt\n",
            "v 0 0 0\nf 1 1 2\n",
            "v 0 0 0\nf 1/ 1 1\n",
            "v 0 0 0\nf 0 1 1\n",
            "v 0 0 0\nf 1 -2 1\n",
        ] {
            assert!(matches!(read(text.as_bytes()), Err(Stop::Malformed)), "{text:?}");
        }
        let text = "v 0 0 0 # c\nv 1 0 0\nv 0 1 0\nf 1 2 # a line\nl 1 2\nf 1 2 3 # comment\n";
        let read = read(text.as_bytes()).expect("comments are not values");
        assert_eq!((read.left_out, read.objects[0].indices.len()), (2, 3));
    }
}
