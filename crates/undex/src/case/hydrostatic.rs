//! `[free_surface]` (2D/3D): water at rest under gravity below a free surface.
//!
//! **Pressure reference.** The water's EOS has p = 0 at its reference density ρ0; here
//! that state is the water at the surface, at the atmosphere p_atm, so the pressures of the
//! run are gauge pressures, p_abs = p + p_atm. The free SPH surface, with nothing above it,
//! is then at p_atm exactly as a free surface at p = 0 is: a background pressure p_atm
//! taken off every water pressure in the momentum equation (the standard subtraction of
//! weakly compressible SPH, e.g. Monaghan 1994) does the same to the water, so the
//! subtraction needs no change of the equations. The explosive's JWL pressure is absolute
//! and is used as it stands: an error of p_atm against the products' pressure, under
//! 1e-3 while they are above 0.1 GPa (the shock phase; not the bubble's late expansion).
//! A cavitation floor at p_abs ≥ 0 is the material's `pressure_floor_pa = −p_atm`.
//!
//! **Hydrostatic state.** The water of each region that takes the ambient state starts
//! at p(d) with dp/dd = ρ(p) g at depth d below the surface, p(0) = 0, ρ(p) on the EOS's
//! isentrope through the reference state (`undex_core::eos::isentrope::state_at_pressure`),
//! integrated row by row of the lattice (the midpoint rule between the depths of
//! successive rows, from the surface). The particle's mass is ρ(p) times its cell: the
//! compression is in the mass, the spacing stays the lattice's. Every particle, products
//! included, carries the body force −g along the last axis
//! (`undex_core::Simulation::set_body_acceleration`), which holds the column at rest.

use super::build::{takes_ambient, Checker};
use super::error::InputError;
use super::schema::{CaseFile, FreeSurfaceSpec};
use crate::materials::reference_density;
use undex_core::material::Material;
use undex_core::particles::InitialParticle;
use undex_core::reference::bubble::STANDARD_GRAVITY;

/// The free surface of a case: its height along the last axis \[m\] and g \[m/s²\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeSurface {
    pub height_m: f64,
    pub gravity_m_s2: f64,
}

impl FreeSurfaceSpec {
    /// g \[m/s²\]: as given, standard gravity by default.
    pub fn gravity(&self) -> f64 {
        self.gravity_m_s2.unwrap_or(STANDARD_GRAVITY)
    }

    /// The body acceleration of a D-dimensional run \[m/s²\]: −g along the last axis
    /// (the section as checked by the case's build).
    pub fn body_acceleration<const D: usize>(&self) -> [f64; D] {
        std::array::from_fn(|k| if k + 1 == D { -self.gravity() } else { 0.0 })
    }
}

/// The `[free_surface]` section of a D-dimensional case, checked (`None` without one).
pub(super) fn free_surface(ck: &Checker, spec: &CaseFile, dimension: usize) -> Result<Option<FreeSurface>, InputError> {
    let Some(section) = &spec.free_surface else {
        return Ok(None);
    };
    if dimension < 2 {
        return Err(ck.err(
            "free_surface",
            "is for 2D and 3D cases (the last axis is up); a 1D case at depth takes [ambient] instead",
        ));
    }
    let height_m = ck.finite("free_surface.height_m", section.height_m)?;
    let gravity_m_s2 = ck.non_negative("free_surface.gravity_m_s2", section.gravity())?;
    Ok(Some(FreeSurface { height_m, gravity_m_s2 }))
}

/// Give the particles of the regions that take it the hydrostatic state below
/// `surface` (module documentation); `region_of[k]` is particle k's region and
/// `region_material[i]` the index of region i's material in `materials`. The particles
/// hold their region's reference state when this is called.
pub(super) fn apply<const D: usize>(
    ck: &Checker,
    surface: &FreeSurface,
    spec: &CaseFile,
    materials: &[Material],
    region_material: &[usize],
    particles: &mut [InitialParticle<D>],
    region_of: &[usize],
) -> Result<(), InputError> {
    let takers: Vec<bool> =
        spec.regions.iter().enumerate().map(|(i, r)| takes_ambient(r, &materials[region_material[i]])).collect();
    if !takers.iter().any(|&t| t) {
        return Err(ck.err(
            "free_surface",
            "no region takes the hydrostatic state: it applies to water regions that give no density_kg_m3, \
             pressure_pa or specific_energy_j_kg",
        ));
    }
    let up = D - 1;
    for (i, _) in spec.regions.iter().enumerate().filter(|&(i, _)| takers[i]) {
        let mat = &materials[region_material[i]];
        let rho0 = reference_density(mat).expect("water has a reference density");
        let u0 = mat.eos.specific_energy(rho0, 0.0);
        let state = |p: f64| {
            undex_core::eos::isentrope::state_at_pressure(&mat.eos, rho0, u0, p)
                .map_err(|e| ck.err("free_surface", format!("region[{i}] (material \"{}\"): {}", mat.name, e.message)))
        };
        // the depths of the region's rows, from the surface down
        let mut depths: Vec<f64> = particles
            .iter()
            .zip(region_of)
            .filter(|&(_, &r)| r == i)
            .map(|(p, _)| surface.height_m - p.position[up])
            .collect();
        depths.sort_by(f64::total_cmp);
        depths.dedup();
        if depths[0] < 0.0 {
            return Err(ck.err(
                "free_surface.height_m",
                format!(
                    "region[{i}] (material \"{}\") reaches {} m above the free surface at {} m: the water must lie below it",
                    mat.name, -depths[0], surface.height_m
                ),
            ));
        }
        // p(d) by the midpoint rule from the surface, row by row
        let mut rows = Vec::with_capacity(depths.len());
        let (mut d, mut p, mut rho) = (0.0, 0.0, rho0);
        for &next in &depths {
            let dd = next - d;
            let (r, u) = if dd > 0.0 {
                let (rho_mid, _) = state(p + 0.5 * surface.gravity_m_s2 * rho * dd)?;
                p += surface.gravity_m_s2 * rho_mid * dd;
                d = next;
                let row = state(p)?;
                rho = row.0;
                row
            } else {
                // a row on the surface itself
                state(p)?
            };
            rows.push((next, r, u));
        }
        for (q, _) in particles.iter_mut().zip(region_of).filter(|&(_, &r)| r == i) {
            let depth = surface.height_m - q.position[up];
            let k = rows.partition_point(|row| row.0 < depth);
            let (_, r, u) = rows[k];
            q.mass *= r / q.density;
            q.density = r;
            q.specific_energy = u;
        }
    }
    Ok(())
}
