//! The words the file operations and their dialogs share: which dialog is
//! open, and the banner a file's problem becomes (a leaf module, so the
//! dialogs and the readers need nothing of the file flow itself).

/// A message across the top of the viewport.
#[derive(Clone, Debug, PartialEq)]
pub struct Banner {
    /// What happened, naming the file and field.
    pub message: String,
    /// Errors are red; warnings (e.g. a replaced mask) are yellow.
    pub is_error: bool,
}

/// Which file dialog is open.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DialogKind {
    /// Pick a preset to open.
    Open,
    /// Choose where to save the preset.
    SaveAs,
    /// Pick an image to use as the blend mask.
    ImportMask,
    /// Choose where to write the mask as PNG.
    ExportMask,
    /// Choose where to write the rendered image (PNG or JPEG).
    ExportImage,
    /// Pick a model (OBJ, glTF) to shade.
    ImportModel,
    /// Pick a normal map (PNG) for material 0 or 1.
    ImportNormalMap(usize),
    /// Choose the .glb to export the material to.
    ExportMaterial,
    /// Choose the folder for the baked maps (by naming its material.json).
    ExportMaterialMaps,
}
