//! Boundary conditions.
//!
//! A free end needs nothing: SPH particles at a free surface simply have no neighbours
//! beyond it. A symmetry plane (the seed's "symmetric condition", equivalent to a rigid
//! frictionless wall) is modelled with mirror (ghost) particles: every particle within
//! one kernel support of the plane is reflected through it, with the normal velocity
//! reversed and all scalars copied. Ghosts are rebuilt at every evaluation and take part
//! in the sums of real particles only. The outer end of a 1D run can instead be held at
//! an external pressure, optionally absorbing (`OuterPressure`).

mod outer_pressure;
mod symmetry_plane;

pub use outer_pressure::{free_surface_response, OuterPressure, LAYER};
pub use symmetry_plane::SymmetryPlane;

/// A boundary of the fluid that acts on the particles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Boundary<const D: usize> {
    Symmetry(SymmetryPlane<D>),
}
