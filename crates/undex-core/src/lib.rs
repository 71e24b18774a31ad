//! undex-core: the numerics of undex, an SPH code for high-explosive detonation and
//! underwater explosion. Plain data in, plain slices out; no file I/O.
//!
//! Units are SI throughout: m, s, kg, Pa, J/kg, m/s.
//!
//! The founding reference is M.B. Liu, G.R. Liu, K.Y. Lam, Z. Zong, "Comparative study
//! of the real and artificial detonation models in underwater explosion simulations",
//! Electronic Modeling 25(2), 2003 ("the seed").

pub mod boundary;
pub mod clock;
pub mod conduction;
pub mod detonation;
pub mod diagnostics;
pub mod engine;
pub mod eos;
pub mod gauge_analysis;
pub mod geometry;
pub mod kernel;
pub mod material;
pub mod neighbours;
pub mod ode;
pub mod particles;
mod quadrature;
pub mod reference;
mod root_finding;
pub mod threads;
pub mod vector;
pub mod viscosity;

pub use engine::{
    Bounds, DensityMethod, Field, Formulation, OuterBoundaryState, SchemeConfig, Simulation, SmoothingLengthLaw,
};
