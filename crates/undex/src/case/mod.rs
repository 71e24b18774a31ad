//! Case files: reading (with `--set` overrides), checking, and turning a case into the
//! core's particles, materials and scheme.

pub mod build;
pub mod error;
pub mod load;
pub mod schema;

pub use build::Case;
pub use load::load_case;
