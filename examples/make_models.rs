//! Writes the sample models phongmix ships to `presets/models/`: a rounded
//! box and a (2, 3) torus knot, each as OBJ and as binary glTF.
//!
//! `cargo run --release --example make_models [-- FOLDER]`

use std::path::PathBuf;

use phongmix::geometry::model_samples as samples;
use phongmix::model::export;

fn main() -> std::io::Result<()> {
    let folder = std::env::args().nth(1).map_or_else(|| PathBuf::from("presets/models"), PathBuf::from);
    std::fs::create_dir_all(&folder)?;
    for model in [samples::rounded_box(1.6, 0.25, 24), samples::torus_knot(480, 24)] {
        let obj = folder.join(format!("{}.obj", model.name));
        let glb = folder.join(format!("{}.glb", model.name));
        std::fs::write(&obj, export::to_obj(&model))?;
        std::fs::write(&glb, export::to_glb(&model))?;
        println!("{}: {} vertices, {} triangles", model.name, model.positions.len(), model.triangle_count());
    }
    Ok(())
}
