//! Case files: reading (with `--set` overrides), checking, and turning a case into the
//! core's particles, materials and scheme.

pub mod build;
pub mod error;
pub mod hydrostatic;
pub mod lattice;
pub mod line;
pub mod load;
mod outputs;
pub mod schema;
mod scheme;
pub mod shape;
pub mod shells;
pub mod space;
pub mod velocity;

pub use build::{Case, Layout, Setup};
pub use load::load_case;
