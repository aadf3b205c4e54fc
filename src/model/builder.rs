//! Merges primitives into one triangle list, checking every index and
//! skipping (and counting) non-finite vertices and degenerate triangles.

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3, Vec4};

use super::{ImportReport, MAX_TRIANGLES, ModelData, ModelError, VERTEX_BYTES};
use rayon::prelude::*;

use crate::budget;

/// One primitive as a file gives it, before checking.
#[derive(Clone, Debug, Default)]
pub struct Primitive {
    /// Where it is in the file, for messages (`meshes[0].primitives[1]`, ``object `knot` ``).
    pub element: String,
    /// Vertex positions (already in model space).
    pub positions: Vec<Vec3>,
    /// Vertex normals, one per position, if the file has them.
    pub normals: Option<Vec<Vec3>>,
    /// Vertex tangents with their handedness in `w`, one per position, if the file has them.
    pub tangents: Option<Vec<Vec4>>,
    /// Texture coordinates, one per position, if the file has them.
    pub uvs: Option<Vec<Vec2>>,
    /// Triangle list into `positions`.
    pub indices: Vec<u32>,
}

/// Accumulates checked primitives into one [`ModelData`].
#[derive(Debug)]
pub struct MeshBuilder {
    path: PathBuf,
    data: ModelData,
    /// How many primitives had each attribute: (normals, tangents, uvs).
    had: [u32; 3],
    /// Most triangles the merged surface may have ([`MAX_TRIANGLES`]).
    max_triangles: u64,
}

impl MeshBuilder {
    /// An empty surface for the model at `path`.
    pub fn new(path: &Path) -> Self {
        let data = ModelData {
            name: super::file_name(path),
            positions: Vec::new(),
            normals: Some(Vec::new()),
            tangents: Some(Vec::new()),
            uvs: Some(Vec::new()),
            indices: Vec::new(),
            report: ImportReport::default(),
        };
        Self { path: path.to_owned(), data, had: [0; 3], max_triangles: MAX_TRIANGLES }
    }

    /// Counts a primitive that is not a surface (points, lines).
    pub fn skip_primitive(&mut self) {
        self.data.report.skipped_primitives += 1;
    }

    /// Checks `primitive` (attribute counts, indices in range, the triangle
    /// limit and the memory budget) and appends what of it is drawable.
    pub fn add(&mut self, primitive: Primitive) -> Result<(), ModelError> {
        ModelError::stop_if_cancelled(&self.path)?;
        let count = primitive.positions.len();
        self.check_counts(&primitive, count)?;
        let triangles = (self.data.indices.len() + primitive.indices.len()) as u64 / 3;
        if triangles > self.max_triangles {
            let limit = self.max_triangles;
            let problem = format!("the model has more than {limit} triangles, the most phongmix imports");
            return Err(ModelError::malformed(&self.path, &primitive.element, problem));
        }
        let vertices = (self.data.positions.len() + count) as u64;
        budget::check(
            || format!("a model of {vertices} vertices and {triangles} triangles"),
            merged_bytes(vertices, triangles),
        )
        .map_err(|cause| ModelError::Budget { path: self.path.clone(), cause })?;
        if let Some(bad) = primitive.indices.iter().position(|&i| i as usize >= count) {
            let problem =
                format!("index {} (entry {bad}) is past the last of its {count} vertices", primitive.indices[bad]);
            return Err(ModelError::malformed(&self.path, format!("{}.indices", primitive.element), problem));
        }
        self.data.report.primitives += 1;
        self.merge_attributes(&primitive);
        self.reserve(count, primitive.indices.len())
            .map_err(|cause| ModelError::Budget { path: self.path.clone(), cause })?;
        self.append(&primitive);
        ModelError::stop_if_cancelled(&self.path)
    }

    /// Room for `vertices` more vertices (every attribute kept) and
    /// `indices` more indices, reserved fallibly before anything is
    /// appended: the allocator's refusal is an error, never an abort.
    fn reserve(&mut self, vertices: usize, indices: usize) -> Result<(), budget::BudgetError> {
        let refused = |bytes: usize| budget::BudgetError {
            what: format!("the model's arrays ({vertices} more vertices, {} more triangles)", indices / 3),
            needed: bytes as u64,
            limit: budget::limit(),
            refused_by_system: true,
        };
        let d = &mut self.data;
        d.positions.try_reserve_exact(vertices).map_err(|_| refused(vertices * 12))?;
        d.indices.try_reserve_exact(indices).map_err(|_| refused(indices * 4))?;
        if let Some(normals) = &mut d.normals {
            normals.try_reserve_exact(vertices).map_err(|_| refused(vertices * 12))?;
        }
        if let Some(tangents) = &mut d.tangents {
            tangents.try_reserve_exact(vertices).map_err(|_| refused(vertices * 16))?;
        }
        if let Some(uvs) = &mut d.uvs {
            uvs.try_reserve_exact(vertices).map_err(|_| refused(vertices * 8))?;
        }
        Ok(())
    }

    fn check_counts(&self, primitive: &Primitive, count: usize) -> Result<(), ModelError> {
        let lengths = [
            ("NORMAL", primitive.normals.as_ref().map(Vec::len)),
            ("TANGENT", primitive.tangents.as_ref().map(Vec::len)),
            ("TEXCOORD_0", primitive.uvs.as_ref().map(Vec::len)),
        ];
        for (name, len) in lengths {
            if let Some(len) = len.filter(|&len| len != count) {
                let problem = format!("has {len} values for {count} positions");
                return Err(ModelError::malformed(&self.path, format!("{}.{name}", primitive.element), problem));
            }
        }
        if !primitive.indices.len().is_multiple_of(3) {
            let problem = format!("{} indices is not a whole number of triangles", primitive.indices.len());
            return Err(ModelError::malformed(&self.path, format!("{}.indices", primitive.element), problem));
        }
        Ok(())
    }

    /// An attribute survives only if every primitive has it.
    fn merge_attributes(&mut self, primitive: &Primitive) {
        let present = [primitive.normals.is_some(), primitive.tangents.is_some(), primitive.uvs.is_some()];
        for (had, present) in self.had.iter_mut().zip(present) {
            *had += u32::from(present);
        }
        if !present[0] {
            self.data.normals = None;
        }
        if !present[1] {
            self.data.tangents = None;
        }
        if !present[2] {
            self.data.uvs = None;
        }
    }

    fn finite(primitive: &Primitive, i: usize) -> bool {
        primitive.positions[i].is_finite()
            && primitive.normals.as_ref().is_none_or(|n| n[i].is_finite())
            && primitive.tangents.as_ref().is_none_or(|t| t[i].is_finite())
            && primitive.uvs.as_ref().is_none_or(|t| t[i].is_finite())
    }

    /// Appends the vertices kept triangles use, in the file's order (so a
    /// model with nothing to skip reads back exactly as written), and those triangles.
    fn append(&mut self, primitive: &Primitive) {
        let finite: Vec<bool> = (0..primitive.positions.len()).map(|i| Self::finite(primitive, i)).collect();
        self.data.report.skipped_vertices += finite.iter().filter(|f| !**f).count() as u64;
        let kept: Vec<[usize; 3]> = primitive
            .indices
            .chunks_exact(3)
            .map(|c| [0, 1, 2].map(|k| c[k] as usize))
            .filter(|&[a, b, c]| finite[a] && finite[b] && finite[c] && !degenerate(primitive, [a, b, c]))
            .collect();
        self.data.report.skipped_triangles += (primitive.indices.len() / 3 - kept.len()) as u64;
        if crate::cancel::requested() {
            return; // `add` says so
        }
        let mut used = vec![false; primitive.positions.len()];
        kept.iter().flatten().for_each(|&i| used[i] = true);
        let mut new_index = vec![u32::MAX; primitive.positions.len()];
        for i in (0..primitive.positions.len()).filter(|&i| used[i]) {
            new_index[i] = self.data.positions.len() as u32;
            self.push_vertex(primitive, i);
        }
        self.data.indices.extend(kept.iter().flatten().map(|&i| new_index[i]));
    }

    fn push_vertex(&mut self, primitive: &Primitive, i: usize) {
        self.data.positions.push(primitive.positions[i]);
        if let (Some(out), Some(normals)) = (&mut self.data.normals, &primitive.normals) {
            out.push(unit(normals[i]));
        }
        if let (Some(out), Some(tangents)) = (&mut self.data.tangents, &primitive.tangents) {
            let t = tangents[i];
            out.push(unit(t.truncate()).extend(if t.w < 0.0 { -1.0 } else { 1.0 }));
        }
        if let (Some(out), Some(uvs)) = (&mut self.data.uvs, &primitive.uvs) {
            out.push(uvs[i]);
        }
    }

    /// Drops (and counts) each triangle whose three corner positions, in the
    /// same winding, an earlier triangle has: O(n log n), sorting a hash
    /// per triangle (on all cores) and comparing the corners only where
    /// hashes are equal (so the hash need only be fast, not strong).
    fn drop_duplicate_triangles(&mut self) {
        let positions = &self.data.positions;
        let key = |t: &[u32]| {
            let corners = [0, 1, 2].map(|k| positions[t[k] as usize].to_array().map(f32::to_bits));
            // The same triangle starting at another corner: the smallest rotation.
            (0..3).map(|r| [corners[r], corners[(r + 1) % 3], corners[(r + 2) % 3]]).min().unwrap_or(corners)
        };
        let triangles: Vec<&[u32]> = self.data.indices.chunks_exact(3).collect();
        let mut hashed: Vec<(u64, usize)> = triangles
            .par_iter()
            .enumerate()
            .map(|(i, t)| {
                let hash = key(t)
                    .as_flattened()
                    .iter()
                    .fold(0u64, |h, &word| (h.rotate_left(5) ^ u64::from(word)).wrapping_mul(0x517c_c1b7_2722_0a95));
                (hash, i)
            })
            .collect();
        hashed.par_sort_unstable();
        let mut duplicate = vec![false; triangles.len()];
        for run in hashed.chunk_by(|a, b| a.0 == b.0).filter(|run| run.len() > 1) {
            // Equal hashes: sorted by key (then index), the earliest of each
            // distinct key stays — O(k log k) however many share a hash.
            let mut members: Vec<([[u32; 3]; 3], usize)> = run.iter().map(|&(_, i)| (key(triangles[i]), i)).collect();
            members.sort_unstable();
            for pair in members.windows(2) {
                duplicate[pair[1].1] = pair[0].0 == pair[1].0;
            }
        }
        let dropped = duplicate.iter().filter(|d| **d).count();
        if dropped == 0 {
            return;
        }
        let kept: Vec<u32> = self
            .data
            .indices
            .chunks_exact(3)
            .zip(&duplicate)
            .filter(|(_, d)| !**d)
            .flat_map(|(t, _)| t.iter().copied())
            .collect();
        self.data.indices = kept;
        self.data.report.skipped_duplicates += dropped as u64;
    }

    /// The merged surface, with notes on attributes only some primitives had.
    pub fn finish(mut self) -> ModelData {
        let primitives = self.data.report.primitives;
        for (had, name) in self.had.into_iter().zip(["normals", "tangents", "texture coordinates"]) {
            if had > 0 && had < primitives {
                self.data.report.notes.push(format!(
                    "{had} of {primitives} primitives have {name}; phongmix derives them for the whole model"
                ));
            }
        }
        self.drop_duplicate_triangles();
        self.data.centre();
        if self.data.report.skipped_primitives > 0 {
            let skipped = self.data.report.skipped_primitives;
            self.data
                .report
                .notes
                .push(format!("{skipped} point or line primitives are not surfaces and were ignored"));
        }
        self.data
    }
}

/// Bytes a merged surface of `vertices` and `triangles` needs while it is
/// imported and drawn: the imported arrays, the drawn mesh prepared from
/// them and the renderer's copy — three of each (the mesh budget asks
/// again for the drawn mesh's split vertices when it is built).
fn merged_bytes(vertices: u64, triangles: u64) -> u64 {
    budget::product(&[vertices, VERTEX_BYTES, 3]).saturating_add(budget::product(&[triangles, 12, 3]))
}

/// `v` normalized, or as the file gives it when it already is unit length
/// (so a model read back is bit for bit the one written).
fn unit(v: Vec3) -> Vec3 {
    if (v.length_squared() - 1.0).abs() <= 1e-6 { v } else { v.normalize_or_zero() }
}

/// A triangle with a repeated corner or zero area (in f64) shades nothing.
fn degenerate(primitive: &Primitive, [a, b, c]: [usize; 3]) -> bool {
    if a == b || b == c || a == c {
        return true;
    }
    let [pa, pb, pc] = [a, b, c].map(|i| primitive.positions[i].as_dvec3());
    (pb - pa).cross(pc - pa).length_squared() == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangles(n: u32) -> Primitive {
        let positions = (0..n * 3).map(|k| Vec3::new(k as f32, (k % 3) as f32, (k % 2) as f32)).collect();
        Primitive { element: format!("p{n}"), positions, indices: (0..n * 3).collect(), ..Primitive::default() }
    }

    #[test]
    fn attribute_and_index_counts_are_checked_per_primitive() {
        let mut short = triangles(2);
        short.normals = Some(vec![Vec3::Z; 5]);
        let e = MeshBuilder::new(Path::new("m.gltf")).add(short).unwrap_err().to_string();
        assert!(e.contains("p2.NORMAL") && e.contains("5 values for 6 positions"), "{e}");
        let mut ragged = triangles(2);
        ragged.indices.pop();
        let e = MeshBuilder::new(Path::new("m.gltf")).add(ragged).unwrap_err().to_string();
        assert!(e.contains("p2.indices") && e.contains("5 indices"), "{e}");
    }

    #[test]
    fn an_attribute_only_some_primitives_have_is_derived_for_all_and_noted() {
        let mut builder = MeshBuilder::new(Path::new("m.gltf"));
        let mut with_normals = triangles(1);
        with_normals.normals = Some(vec![Vec3::Z; 3]);
        builder.add(with_normals).unwrap();
        builder.add(triangles(2)).unwrap();
        builder.skip_primitive();
        let data = builder.finish();
        assert!(data.normals.is_none(), "derived for the whole model");
        assert_eq!((data.report.primitives, data.report.skipped_primitives), (2, 1));
        assert!(
            data.report.notes.iter().any(|n| n.contains("1 of 2 primitives have normals")),
            "{:?}",
            data.report.notes
        );
        assert!(!data.report.notes.iter().any(|n| n.contains("tangents")), "no primitive had tangents: nothing to say");
    }

    #[test]
    fn the_memory_asked_for_is_three_copies_of_vertices_and_triangles() {
        assert_eq!(merged_bytes(10, 4), 10 * 48 * 3 + 4 * 36);
        assert_eq!(merged_bytes(u64::MAX, 1), u64::MAX, "saturates instead of wrapping");
    }

    #[test]
    fn the_triangle_limit_counts_every_primitive_merged_so_far() {
        let mut builder = MeshBuilder::new(Path::new("m.obj"));
        builder.max_triangles = 5;
        builder.add(triangles(2)).unwrap();
        builder.add(triangles(3)).expect("5 triangles in all is the limit, not past it");
        let e = builder.add(triangles(1)).unwrap_err().to_string();
        assert!(e.contains("m.obj") && e.contains("p1") && e.contains("more than 5 triangles"), "{e}");
        assert_eq!(builder.data.triangle_count(), 5, "merged before the duplicate pass");
        // The two primitives share their first two triangles: the copies go.
        let data = builder.finish();
        assert_eq!((data.triangle_count(), data.report.skipped_duplicates), (3, 2));
    }
}
