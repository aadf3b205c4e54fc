//! Imported models: Wavefront OBJ and glTF 2.0 (`.gltf`, `.glb`) read into
//! one triangle list that both phongmix materials shade. Pure data: no GPU,
//! no UI.
//!
//! Every file is read through [`crate::fsio`] (regular files only, capped);
//! a glTF's external buffers follow the same path policy as a preset's mask
//! (a relative path inside the model's folder). Every primitive of every
//! mesh the file's scene places is merged, with its node transform applied.
//! Non-finite vertices and degenerate triangles are skipped and counted in
//! the [`ImportReport`]; what the file lacks (normals, tangents, texture
//! coordinates) is left `None` for [`crate::geometry::model_mesh`] to derive.

mod builder;
mod error;
pub mod export;
mod gltf_check;
mod gltf_file;
mod obj_file;
mod obj_number;
mod obj_reader;
mod obj_weld;
mod stored;

use std::path::Path;
pub use stored::{StoredModel, key_of};

use glam::{Vec2, Vec3, Vec4};

pub use builder::{MeshBuilder, Primitive};
pub use error::ModelError;

use crate::budget;
use crate::fsio;

/// Largest model file read, in bytes: a 1 M-triangle OBJ is about 80 MB of text.
pub const MAX_MODEL_BYTES: u64 = 1 << 30;

/// Largest number of triangles a model may have (after triangulation).
pub const MAX_TRIANGLES: u64 = 32 << 20;

/// Bytes one vertex takes once imported: position, normal, tangent, uv,
/// and the tangent's handedness.
pub const VERTEX_BYTES: u64 = 3 * 12 + 8 + 4;

/// The file formats phongmix imports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelFormat {
    /// Wavefront OBJ (text; polygons are triangulated, materials ignored).
    Obj,
    /// glTF 2.0 as JSON with its buffers embedded or beside it.
    Gltf,
    /// glTF 2.0 binary (one file).
    Glb,
}

impl ModelFormat {
    /// The format a file name's extension says, if phongmix reads it.
    pub fn of(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "obj" => Some(Self::Obj),
            "gltf" => Some(Self::Gltf),
            "glb" => Some(Self::Glb),
            _ => None,
        }
    }

    /// Its name, for messages and the UI.
    pub fn label(self) -> &'static str {
        match self {
            Self::Obj => "Wavefront OBJ",
            Self::Gltf => "glTF",
            Self::Glb => "binary glTF",
        }
    }
}

/// What an import found and did: shown to the user beside the model.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportReport {
    /// Primitives (glTF) or objects (OBJ) merged into the one surface.
    pub primitives: u32,
    /// Vertices dropped because a coordinate was NaN or infinite.
    pub skipped_vertices: u64,
    /// Triangles dropped: zero area, a repeated corner, or a dropped vertex.
    pub skipped_triangles: u64,
    /// Triangles dropped because an earlier one has the same three corners
    /// in the same winding (a face listed twice shades nothing more).
    pub skipped_duplicates: u64,
    /// Primitives that are points or lines (not surfaces), ignored.
    pub skipped_primitives: u32,
    /// Things the user should know (attributes only some primitives had, …).
    pub notes: Vec<String>,
    /// Things that will look wrong (overlapping texture coordinates, …): shown in a banner.
    pub warnings: Vec<String>,
}

impl ImportReport {
    /// What the editor's banner says after an import, if anything needs saying.
    pub fn banner(&self) -> Option<String> {
        let lines: Vec<String> = self.warnings.iter().cloned().chain(self.skipped()).collect();
        (!lines.is_empty()).then(|| lines.join("\n"))
    }

    /// What was skipped, if anything: "skipped N non-finite vertices and M
    /// degenerate triangles" (and K duplicate triangles, when there are any).
    pub fn skipped(&self) -> Option<String> {
        (self.skipped_vertices + self.skipped_triangles + self.skipped_duplicates > 0).then(|| {
            let (v, t, d) = (self.skipped_vertices, self.skipped_triangles, self.skipped_duplicates);
            match d {
                0 => format!("skipped {v} non-finite vertices and {t} degenerate triangles"),
                _ => format!("skipped {v} non-finite vertices, {t} degenerate triangles and {d} duplicate triangles"),
            }
        })
    }
}

/// One imported surface: every primitive merged, in the file's units.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelData {
    /// The file's name (no folder), for the UI.
    pub name: String,
    /// Vertex positions, model space.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, if every primitive had them.
    pub normals: Option<Vec<Vec3>>,
    /// Unit vertex tangents with their handedness in `w` (±1, glTF's
    /// `TANGENT`: the bitangent is `w · normal × tangent`), if every primitive had them.
    pub tangents: Option<Vec<Vec4>>,
    /// Texture coordinates (set 0), if every primitive had them.
    pub uvs: Option<Vec<Vec2>>,
    /// Triangle list.
    pub indices: Vec<u32>,
    /// What the import skipped and why.
    pub report: ImportReport,
}

impl ModelData {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Moves the model so its bounding box is centred on the origin (where
    /// the camera orbits and the model scale pivots), with a note saying by
    /// how much. Already centred (within rounding), it is left exactly as it
    /// is, so a model phongmix saved reads back bit for bit.
    pub fn centre(&mut self) {
        // In f64: near f32's largest numbers, lo + hi and hi − lo overflow.
        let (lo, hi) = self.bounds_f64();
        let center = (lo + hi) * 0.5;
        if center.length() <= 1e-6 * (hi - lo).max_element().max(f64::from(f32::MIN_POSITIVE)) {
            return;
        }
        for p in &mut self.positions {
            *p = (p.as_dvec3() - center).as_vec3();
        }
        self.report
            .notes
            .push(format!("centred on the origin (moved by {:.4}, {:.4}, {:.4})", -center.x, -center.y, -center.z));
    }

    /// [`ModelData::bounds`] in f64 (finite for any finite positions).
    pub fn bounds_f64(&self) -> (glam::DVec3, glam::DVec3) {
        let (lo, hi) = self
            .positions
            .iter()
            .fold((glam::DVec3::splat(f64::INFINITY), glam::DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), p| {
                (lo.min(p.as_dvec3()), hi.max(p.as_dvec3()))
            });
        if self.positions.is_empty() { (glam::DVec3::ZERO, glam::DVec3::ZERO) } else { (lo, hi) }
    }

    /// The axis-aligned bounds `(min, max)` of the positions; zero for no vertices.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for &p in &self.positions {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        if self.positions.is_empty() { (Vec3::ZERO, Vec3::ZERO) } else { (lo, hi) }
    }
}

/// Reads the model at `path` (its format from the extension), after asking
/// the memory budget for what the file's size implies.
pub fn load(path: &Path) -> Result<ModelData, ModelError> {
    let format = ModelFormat::of(path).ok_or_else(|| ModelError::UnknownFormat { path: path.to_owned() })?;
    let (file, size) = fsio::open_regular(path)?;
    if size > MAX_MODEL_BYTES {
        return Err(fsio::FileError::TooLarge {
            path: path.to_owned(),
            size,
            limit: MAX_MODEL_BYTES,
            what: "model file".to_owned(),
        }
        .into());
    }
    // The file itself, and at most about as much again once decoded
    // (a binary glTF decodes to roughly its size; OBJ text to less).
    budget::check(|| "importing it".to_owned(), size.saturating_mul(3))
        .map_err(|e| ModelError::Budget { path: path.to_owned(), cause: e })?;
    let bytes = read_model_file(file, path, size)?;
    parse(&bytes, format, path)
}

/// The model file's bytes (`size` of them when it was opened), read into an
/// array reserved fallibly at once, in chunks that poll the import's cancel.
fn read_model_file(file: std::fs::File, path: &Path, size: u64) -> Result<Vec<u8>, ModelError> {
    let budget = |cause| ModelError::Budget { path: path.to_owned(), cause };
    let mut bytes = budget::try_vec(|| "reading the model file".to_owned(), size as usize + 1).map_err(budget)?;
    let cap = (path, "model file", MAX_MODEL_BYTES);
    if !fsio::read_capped_into(&mut bytes, file, cap, &mut || !crate::cancel::requested())? {
        return Err(ModelError::Cancelled { path: path.to_owned() });
    }
    Ok(bytes)
}

/// Parses `bytes` of `format` read from `path` (a glTF's external buffers
/// are read beside it). A panic inside a parser is reported as a malformed
/// file, never passed on. Inside [`crate::cancel::scope`] it stops early
/// (with [`ModelError::Cancelled`]) once cancelled.
pub fn parse(bytes: &[u8], format: ModelFormat, path: &Path) -> Result<ModelData, ModelError> {
    let run = || match format {
        ModelFormat::Obj => obj_file::parse(bytes, path),
        ModelFormat::Gltf | ModelFormat::Glb => gltf_file::parse(bytes, path),
    };
    let data = std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)).unwrap_or_else(|_| {
        Err(ModelError::malformed(path, "file", "the parser failed on this file (it is malformed)"))
    });
    ModelError::stop_if_cancelled(path)?;
    let data = data?;
    if data.indices.is_empty() {
        let left_out = data.report.skipped_primitives;
        let why = match (data.report.skipped(), left_out) {
            (Some(skipped), _) => format!("{skipped}; nothing left to shade"),
            (None, 0) => "has no triangles to shade".to_owned(),
            (None, n) => {
                format!("has no triangles to shade ({n} point, line or other non-surface element(s) left out)")
            }
        };
        return Err(ModelError::malformed(path, "file", &why));
    }
    let (lo, hi) = data.bounds_f64();
    let extent = (hi - lo).max_element();
    if extent.is_nan() || extent > MAX_MODEL_EXTENT {
        let problem = format!(
            "the model spans {extent:.3e} units; phongmix shades models up to {MAX_MODEL_EXTENT:.0e} units \
             across (its lighting squares distances in f32): scale it down in the modelling tool"
        );
        return Err(ModelError::malformed(path, "positions", problem));
    }
    Ok(data)
}

/// The widest model phongmix shades, in its units: squared distances stay
/// finite in f32 (whose largest number is 3.4e38) with room for the view.
pub const MAX_MODEL_EXTENT: f64 = 1.0e18;

/// The file name of `path`, for [`ModelData::name`].
fn file_name(path: &Path) -> String {
    path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// One triangle with `offset` as its first corner and no optional attributes.
    pub(in crate::model) fn triangle_at(offset: Vec3) -> ModelData {
        ModelData {
            name: "t.obj".to_owned(),
            positions: vec![offset, offset + Vec3::new(2.0, 0.0, 0.0), offset + Vec3::new(0.0, 4.0, 6.0)],
            normals: None,
            tangents: None,
            uvs: None,
            indices: vec![0, 1, 2],
            report: ImportReport::default(),
        }
    }

    #[test]
    fn centring_puts_the_bounding_box_around_the_origin_and_says_by_how_much() {
        let mut model = triangle_at(Vec3::new(10.0, -3.0, 1.0));
        model.centre();
        let (lo, hi) = model.bounds();
        assert_eq!((lo, hi), (Vec3::new(-1.0, -2.0, -3.0), Vec3::new(1.0, 2.0, 3.0)));
        assert_eq!(model.report.notes, ["centred on the origin (moved by -11.0000, 1.0000, -4.0000)"]);
        let centred = model.clone();
        model.centre();
        assert_eq!(model, centred, "an already centred model is left exactly as it is");

        // Off centre by rounding only (a millionth of its size): left bit for bit.
        let mut large = triangle_at(Vec3::ZERO);
        large.positions =
            vec![Vec3::new(-999.9995, -1.0, 0.0), Vec3::new(1000.0005, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
        let before = large.clone();
        large.centre();
        assert_eq!(large, before, "within a millionth of its extent counts as centred");
    }

    #[test]
    fn only_a_report_with_something_skipped_says_so() {
        let mut report = ImportReport::default();
        assert_eq!(report.skipped(), None);
        assert_eq!(report.banner(), None, "a clean import needs no banner");
        report.skipped_triangles = 2;
        assert_eq!(report.skipped().as_deref(), Some("skipped 0 non-finite vertices and 2 degenerate triangles"));
        report.warnings.push("texture coordinates overlap".to_owned());
        assert_eq!(
            report.banner().as_deref(),
            Some("texture coordinates overlap\nskipped 0 non-finite vertices and 2 degenerate triangles")
        );
    }
}
