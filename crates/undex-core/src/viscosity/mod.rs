//! Artificial viscosity Π_ij.

mod monaghan;

pub use monaghan::MonaghanViscosity;
