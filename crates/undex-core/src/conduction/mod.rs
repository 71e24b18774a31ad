//! Artificial heat conduction (optional; off in the seed's scheme).

mod price2008;

pub use price2008::PriceConductivity;
