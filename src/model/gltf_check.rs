//! Every glTF accessor phongmix reads is checked here, on the file's JSON,
//! against the glTF 2.0 rules before any of the `gltf` crate's readers
//! runs (they panic or allocate without bound on what breaks them): the
//! component type and element type allowed for its use, the normalized
//! flag, the buffer view's stride (at least the element, a multiple of 4,
//! absent for indices), the offsets' alignment, overflow-checked extents
//! inside the view and the view inside its buffer, a sparse accessor's
//! index and value views and its count, and the memory budget for the
//! array the reader will make.

use std::path::Path;

use gltf::json;
use json::accessor::{ComponentType, GenericComponentType, Type};
use json::validation::Checked;

use super::ModelError;
use crate::budget;

/// Checks a binary glTF's framing before the `gltf` crate splits it (it
/// subtracts the header from the declared length unchecked): the 12-byte
/// header, version 2, a declared length within the file and able to hold
/// the JSON chunk, and every chunk inside that length.
pub(super) fn check_glb_framing(bytes: &[u8], path: &Path) -> Result<(), ModelError> {
    let word = |at: usize| bytes.get(at..at + 4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]) as usize);
    let bad = |element: &str, problem: String| Err(ModelError::malformed(path, element, problem));
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return bad("header", format!("is {} bytes; a binary glTF's header is 12", bytes.len()));
    };
    if version != 2 {
        return bad("header", format!("says version {version}; phongmix reads binary glTF 2"));
    }
    if !(20..=bytes.len()).contains(&length) {
        return bad(
            "header",
            format!("declares {length} bytes, but the file has {} (a GLB holds at least 20)", bytes.len()),
        );
    }
    let mut at = 12;
    let mut chunk = 0;
    while at < length {
        let Some(size) = word(at).filter(|_| at + 8 <= length) else {
            return bad(&format!("chunk {chunk}"), "is cut off in its header".to_owned());
        };
        if size > length - at - 8 {
            let room = length - at - 8;
            return bad(&format!("chunk {chunk}"), format!("declares {size} bytes, but only {room} remain"));
        }
        at += 8 + size;
        chunk += 1;
    }
    Ok(())
}

/// Checks that every accessor a mesh primitive names exists, before the
/// `gltf` crate validates the document: its validation indexes the
/// accessor a primitive's POSITION names without a bounds check (a panic
/// on a file naming accessor 7 of 2).
pub(super) fn check_primitive_accessors(root: &json::Root, path: &Path) -> Result<(), ModelError> {
    let count = root.accessors.len();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let element = |what: String| format!("meshes[{m}].primitives[{p}].{what}");
            let named = primitive.attributes.iter().map(|(semantic, index)| {
                let name = match semantic {
                    Checked::Valid(semantic) => semantic.to_string(),
                    Checked::Invalid => "(an unknown attribute)".to_owned(),
                };
                (element(format!("attributes[{name}]")), index.value())
            });
            let indices = primitive.indices.iter().map(|index| (element("indices".to_owned()), index.value()));
            if let Some((at, index)) = named.chain(indices).find(|&(_, index)| index >= count) {
                let problem = format!("names accessor {index}, but the file has {count}");
                return Err(ModelError::malformed(path, at, problem));
            }
        }
    }
    Ok(())
}

/// What phongmix reads an accessor as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Use {
    /// `POSITION`: VEC3 float.
    Position,
    /// `NORMAL`: VEC3 float.
    Normal,
    /// `TANGENT`: VEC4 float.
    Tangent,
    /// `TEXCOORD_0`: VEC2 float, or normalized unsigned byte or short.
    TexCoord,
    /// A primitive's indices: SCALAR unsigned byte, short or int.
    Indices,
}

impl Use {
    /// Whether (element type, component type, normalized) is what the spec allows.
    fn allows(self, ty: Type, ct: ComponentType, normalized: bool) -> bool {
        use ComponentType::{F32, U8, U16, U32};
        match self {
            Use::Position | Use::Normal => ty == Type::Vec3 && ct == F32 && !normalized,
            Use::Tangent => ty == Type::Vec4 && ct == F32 && !normalized,
            Use::TexCoord => ty == Type::Vec2 && ((ct == F32 && !normalized) || (matches!(ct, U8 | U16) && normalized)),
            Use::Indices => ty == Type::Scalar && matches!(ct, U8 | U16 | U32) && !normalized,
        }
    }

    fn wants(self) -> &'static str {
        match self {
            Use::Position | Use::Normal => "VEC3 of FLOAT",
            Use::Tangent => "VEC4 of FLOAT",
            Use::TexCoord => "VEC2 of FLOAT, or of normalized UNSIGNED_BYTE or UNSIGNED_SHORT",
            Use::Indices => "SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, not normalized",
        }
    }
}

/// Where a check fails: the file and the accessor's element path.
struct At<'a> {
    path: &'a Path,
    element: String,
}

impl At<'_> {
    fn fail(&self, problem: impl Into<String>) -> ModelError {
        ModelError::malformed(self.path, &self.element, problem)
    }
}

fn component_size(ct: ComponentType) -> u64 {
    match ct {
        ComponentType::I8 | ComponentType::U8 => 1,
        ComponentType::I16 | ComponentType::U16 => 2,
        ComponentType::U32 | ComponentType::F32 => 4,
    }
}

fn components(ty: Type) -> u64 {
    match ty {
        Type::Scalar => 1,
        Type::Vec2 => 2,
        Type::Vec3 => 3,
        Type::Vec4 | Type::Mat2 => 4,
        Type::Mat3 => 9,
        Type::Mat4 => 16,
    }
}

/// Checks accessor `index` of `root`, read as `use_` at `element` (e.g.
/// `meshes[0].primitives[1].attributes[POSITION]`), against `buffers`.
pub(super) fn check_accessor(
    root: &json::Root,
    index: usize,
    use_: Use,
    buffers: &[Vec<u8>],
    path: &Path,
    element: &str,
) -> Result<(), ModelError> {
    let at = At { path, element: format!("{element} (accessors[{index}])") };
    let accessor = root.accessors.get(index).ok_or_else(|| at.fail("names an accessor the file lacks"))?;
    let (Checked::Valid(GenericComponentType(ct)), Checked::Valid(ty)) = (accessor.component_type, accessor.type_)
    else {
        return Err(at.fail("has an unknown component or element type"));
    };
    if !use_.allows(ty, ct, accessor.normalized) {
        let problem = format!(
            "is {ty:?} of {ct:?}{}; glTF allows only {} here",
            if accessor.normalized { " (normalized)" } else { "" },
            use_.wants()
        );
        return Err(at.fail(problem));
    }
    let count = accessor.count.0;
    if count == 0 {
        return Err(at.fail("has count 0 (glTF requires at least 1)"));
    }
    let (unit, size) = (component_size(ct), component_size(ct) * components(ty));
    let offset = accessor.byte_offset.map_or(0, |o| o.0);
    if !offset.is_multiple_of(unit) {
        return Err(at.fail(format!("its byteOffset {offset} is not a multiple of its {unit}-byte component")));
    }
    if let Some(view) = accessor.buffer_view {
        let stride = check_view(root, view.value(), use_, buffers, &at)?;
        let stride = stride.unwrap_or(size);
        if stride < size {
            return Err(at.fail(format!("its {size}-byte values do not fit the view's byteStride {stride}")));
        }
        let view_offset = root.buffer_views[view.value()].byte_offset.map_or(0, |o| o.0);
        // A vertex attribute's every element starts on 4 bytes (glTF 2.0
        // §3.6.2.4): its offset and stride, packed or not, multiples of 4.
        let align = if use_ == Use::Indices { unit } else { 4 };
        if !(view_offset + offset).is_multiple_of(align) {
            return Err(at.fail(format!("its data starts at byte {}, not a multiple of {align}", view_offset + offset)));
        }
        if !stride.is_multiple_of(align) {
            return Err(at.fail(format!(
                "its {size}-byte elements are packed {stride} bytes apart; a vertex attribute's elements start \
                 on 4 bytes (give its buffer view a byteStride that is a multiple of 4)"
            )));
        }
        let needed =
            (count - 1).checked_mul(stride).and_then(|s| s.checked_add(offset)).and_then(|s| s.checked_add(size));
        let length = root.buffer_views[view.value()].byte_length.0;
        match needed {
            Some(needed) if needed <= length => {}
            Some(needed) => {
                return Err(at.fail(format!(
                    "{count} values need {needed} bytes of buffer view {}, which has {length}",
                    view.value()
                )));
            }
            None => return Err(at.fail(format!("{count} values of {size} bytes overflow any buffer"))),
        }
    }
    if let Some(sparse) = &accessor.sparse {
        check_sparse(root, sparse, count, (unit, size), buffers, &at)?;
    }
    // The reader makes the whole array (zeros where there is no view): asked first.
    let array = budget::product(&[count, size.max(16)]);
    budget::check(|| format!("reading {count} values of {}", at.element), array)
        .map_err(|cause| ModelError::Budget { path: path.to_owned(), cause })
}

/// Checks buffer view `index` (inside its buffer; stride rules for `use_`)
/// and returns its stride.
fn check_view(
    root: &json::Root,
    index: usize,
    use_: Use,
    buffers: &[Vec<u8>],
    at: &At,
) -> Result<Option<u64>, ModelError> {
    let view = root.buffer_views.get(index).ok_or_else(|| at.fail("names a buffer view the file lacks"))?;
    let (offset, length) = (view.byte_offset.map_or(0, |o| o.0), view.byte_length.0);
    let available = buffers.get(view.buffer.value()).map_or(0, |b| b.len() as u64);
    match offset.checked_add(length) {
        Some(end) if end <= available => {}
        end => {
            let end = end.map_or_else(|| "past 2⁶⁴".to_owned(), |e| e.to_string());
            return Err(at.fail(format!(
                "its buffer view {index} ends at byte {end}, past the {available} bytes of buffer {}",
                view.buffer.value()
            )));
        }
    }
    let stride = view.byte_stride.map(|s| s.0 as u64);
    match (use_, stride) {
        (Use::Indices, Some(_)) => {
            Err(at.fail(format!("buffer view {index} of indices has a byteStride (glTF forbids it)")))
        }
        (_, Some(s)) if !(4..=252).contains(&s) || !s.is_multiple_of(4) => {
            Err(at.fail(format!("buffer view {index} has byteStride {s}; glTF requires a multiple of 4 from 4 to 252")))
        }
        _ => Ok(stride),
    }
}

/// A sparse accessor: its count within the accessor's, its indices and
/// values inside their views and aligned to their components, the
/// indices strictly increasing and below the accessor's count.
fn check_sparse(
    root: &json::Root,
    sparse: &json::accessor::sparse::Sparse,
    count: u64,
    (unit, size): (u64, u64),
    buffers: &[Vec<u8>],
    at: &At,
) -> Result<(), ModelError> {
    let n = sparse.count.0;
    if n == 0 || n > count {
        return Err(at.fail(format!("its sparse count {n} is not between 1 and its count {count}")));
    }
    let Checked::Valid(index_type) = sparse.indices.component_type else {
        return Err(at.fail("its sparse indices have an unknown component type"));
    };
    let index_size = match index_type.0 {
        ComponentType::U8 => 1,
        ComponentType::U16 => 2,
        ComponentType::U32 => 4,
        other => {
            return Err(at.fail(format!("its sparse indices are {other:?}; glTF allows unsigned byte, short or int")));
        }
    };
    let parts = [
        ("indices", sparse.indices.buffer_view.value(), sparse.indices.byte_offset.0, (index_size, index_size)),
        ("values", sparse.values.buffer_view.value(), sparse.values.byte_offset.0, (unit, size)),
    ];
    for (part, view, offset, (unit, element)) in parts {
        check_view(root, view, Use::Indices, buffers, at)?;
        let start = root.buffer_views[view].byte_offset.map_or(0, |o| o.0).saturating_add(offset);
        if !start.is_multiple_of(unit) {
            return Err(at.fail(format!("its sparse {part} start at byte {start}, not a multiple of {unit}")));
        }
        let needed = n.checked_mul(element).and_then(|b| b.checked_add(offset));
        let length = root.buffer_views[view].byte_length.0;
        if needed.is_none_or(|needed| needed > length) {
            return Err(at.fail(format!("its {n} sparse {part} do not fit buffer view {view} ({length} bytes)")));
        }
    }
    let view = &root.buffer_views[sparse.indices.buffer_view.value()];
    let start = (view.byte_offset.map_or(0, |o| o.0) + sparse.indices.byte_offset.0) as usize;
    let bytes = &buffers[view.buffer.value()][start..start + (n * index_size) as usize];
    let read = |k: usize| match index_size {
        1 => u64::from(bytes[k]),
        2 => u64::from(u16::from_le_bytes([bytes[2 * k], bytes[2 * k + 1]])),
        _ => u64::from(u32::from_le_bytes([bytes[4 * k], bytes[4 * k + 1], bytes[4 * k + 2], bytes[4 * k + 3]])),
    };
    if let Some(k) = (0..n as usize).find(|&k| read(k) >= count) {
        return Err(at.fail(format!("sparse index {} (entry {k}) is past its {count} values", read(k))));
    }
    if let Some(k) = (1..n as usize).find(|&k| read(k) <= read(k - 1)) {
        let (index, previous) = (read(k), read(k - 1));
        return Err(at.fail(format!(
            "its sparse indices do not strictly increase: entry {k} is {index}, after {previous} (glTF requires it)"
        )));
    }
    Ok(())
}
