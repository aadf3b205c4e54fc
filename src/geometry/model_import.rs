//! Importing a model, all the slow work in one place (for a worker
//! thread): reading, checking its texture coordinates, the model itself,
//! and its drawn mesh at the default crease angle.

use std::path::Path;
use std::sync::Arc;

use super::{DEFAULT_CREASE_DEG, inward_share, prepared_model_mesh, rasterize_uvs};

/// Above this share of inward-facing normals an import warns.
const INWARD_WARNING_SHARE: f64 = 0.6;
use crate::geometry::StoredModel;
use crate::model::{ModelData, ModelError};

/// Side of the layer the import checks texture coordinates at.
const CHECK_SIDE: u32 = 512;

/// Reads the model at `path` and adopts it ([`adopt_model`]). Inside
/// [`crate::cancel::scope`] (the editor's import worker) every stage polls
/// the request and a cancelled import ends with [`ModelError::Cancelled`]
/// within one step's time (a parser's buffer, a primitive, a MikkTSpace range).
pub fn import_model(path: &Path) -> Result<Arc<StoredModel>, ModelError> {
    let data = crate::model::load(path)?;
    ModelError::stop_if_cancelled(path)?;
    let model = adopt_model(data);
    ModelError::stop_if_cancelled(path)?;
    // Already prepared by `adopt_model` unless the budget refused it: then
    // this asks again and the refusal is the import's error.
    prepared_model_mesh(&model, DEFAULT_CREASE_DEG)
        .map_err(|cause| ModelError::Budget { path: path.to_owned(), cause })?;
    Ok(model)
}

/// Checks a model already read (overlapping texture coordinates and ones
/// outside 0–1 become warnings in its report), centres it (as every import
/// is), makes it a [`StoredModel`] (its key and bounds) and prepares its
/// drawn mesh at the default crease angle when the memory budget allows
/// (when it does not, the next use of the mesh asks again and says so).
pub fn adopt_model(mut data: ModelData) -> Arc<StoredModel> {
    data.centre();
    match &data.uvs {
        Some(uvs) => {
            let (_, coverage) = rasterize_uvs(&data.positions, uvs, &data.indices, (CHECK_SIDE, CHECK_SIDE));
            data.report.warnings.extend(coverage.warning());
        }
        None => data.report.warnings.push(
            "the file has no texture coordinates: phongmix maps it with a box projection (one atlas cell per axis direction)"
                .to_owned(),
        ),
    }
    if inward_share(&data) > INWARD_WARNING_SHARE {
        data.report.warnings.push(
            "most of the model's normals face inward (it shades black from outside): \
             Geometry → Flip normals shades the other side"
                .to_owned(),
        );
    }
    let stored = Arc::new(StoredModel::new(data));
    // A cancelled import is dropped whole: nothing to prepare for it.
    if !crate::cancel::requested() {
        let _refused_now_asked_again_on_use = prepared_model_mesh(&stored, DEFAULT_CREASE_DEG);
    }
    stored
}
