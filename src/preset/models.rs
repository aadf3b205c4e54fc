//! The model a preset names: read under the path policy into the model
//! store, and attached to the scene's `Model` shape. A missing or broken
//! model is not fatal: the preset opens on the tube and the problem names
//! the `model` field.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::error::LocatedProblem;
use super::locate::locate;
use super::mask_location;
use crate::geometry::StoredModel;
use crate::scene::{ModelShape, Scene, Shape, ShapeKind};

/// What [`attach`] read: the model, where from, and what went wrong.
pub(super) type Attached = (Option<Arc<StoredModel>>, Option<PathBuf>, Option<LocatedProblem>);

/// Reads the model `named` by the preset at `path` (text `text`) and gives
/// `scene`'s model shape (and the one its shape memory holds) its key; on a
/// problem, a scene on a model shows the tube instead.
pub(super) fn attach(path: &Path, text: &str, named: Option<&str>, scene: &mut Scene) -> Attached {
    let real = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
    attach_with(text, named, scene, |named| {
        let at = mask_location(&real, named)?;
        crate::geometry::import_model(&at).map(|model| (model, at)).map_err(|e| e.to_string())
    })
}

/// [`attach`] with the model read by `read` (from a file, or from the
/// bytes a built-in preset carries): the model and where it came from.
pub(super) fn attach_with(
    text: &str,
    named: Option<&str>,
    scene: &mut Scene,
    read: impl FnOnce(&str) -> Result<(Arc<StoredModel>, PathBuf), String>,
) -> Attached {
    let problem = |field: &str, why: String| LocatedProblem {
        field: field.to_owned(),
        position: locate(text, field),
        problem: format!("{why}; showing the tube instead"),
    };
    let Some(named) = named else {
        if let Shape::Model(_) = scene.shape {
            scene.shape = scene.shape_memory.recall(ShapeKind::Tube);
            return (None, None, Some(problem("scene.shape", "a Model shape needs the preset's `model` file".into())));
        }
        return (None, None, None);
    };
    match read(named) {
        Ok((model, at)) => {
            let crease = match &scene.shape {
                Shape::Model(m) => m.crease_angle_deg,
                _ => scene
                    .shape_memory
                    .model
                    .as_ref()
                    .map_or(ModelShape::default().crease_angle_deg, |m| m.crease_angle_deg),
            };
            let shape = ModelShape { crease_angle_deg: crease, ..ModelShape::of(&model) };
            if let Shape::Model(_) = scene.shape {
                scene.shape = Shape::Model(shape.clone());
            }
            scene.shape_memory.model = Some(shape);
            (Some(model), Some(at), None)
        }
        Err(why) => {
            if let Shape::Model(_) = scene.shape {
                scene.shape = scene.shape_memory.recall(ShapeKind::Tube);
            }
            (None, None, Some(problem(super::files::MODEL.field, why)))
        }
    }
}
