//! Importing a model, all the slow work in one place (for a worker
//! thread): reading, checking its texture coordinates, the model itself,
//! and its drawn mesh at the default crease angle.

use std::path::Path;
use std::sync::Arc;

use super::{DEFAULT_CREASE_DEG, prepared_model_mesh, rasterize_uvs};
use crate::geometry::StoredModel;
use crate::model::{ModelData, ModelError};

/// Side of the layer the import checks texture coordinates at.
const CHECK_SIDE: u32 = 512;

/// Reads the model at `path` and adopts it ([`adopt_model`]).
pub fn import_model(path: &Path) -> Result<Arc<StoredModel>, ModelError> {
    Ok(adopt_model(crate::model::load(path)?))
}

/// Checks a model already read (overlapping texture coordinates and ones
/// outside 0–1 become warnings in its report), centres it (as every import
/// is), makes it a [`StoredModel`] (its key and bounds) and prepares its
/// drawn mesh at the default crease angle.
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
    let stored = Arc::new(StoredModel::new(data));
    prepared_model_mesh(&stored, DEFAULT_CREASE_DEG);
    stored
}
