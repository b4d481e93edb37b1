//! What the GPU stages and their f64 twins must agree on, one place for
//! both backends: the reference backend reads these modules, and the shaders
//! get the same values, written into their sources by `gpu::shaders` or set
//! as override constants by the stage that builds them. Neither backend
//! owns them.

pub mod canny_codes;
pub mod lists;
pub mod refinement;
pub mod strongest;
pub mod submask;
pub mod tie;
