//! What accuracy costs: the quality ladder against the f64 reference, its reports, the quality search, geometric error, the hard cases and the pixel inspector (the image measures themselves are `crate::compare`).

pub mod geometric;
pub mod hard_case_check;
pub mod hard_cases;
pub mod inspect;
pub mod ladder;
pub mod levels;
mod reference_memo;
pub mod regions;
pub mod report;
pub mod search;
mod shadow_cases;
mod timing;

pub use crate::compare::{ImageError, flip_map, image_error};
pub use reference_memo::ReferenceMemo;
pub use timing::process_cpu;
