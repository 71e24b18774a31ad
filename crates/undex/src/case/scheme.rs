//! The `[scheme]` section: the SPH scheme's settings, checked, and the warnings on
//! where a chosen model is unverified.

use super::build::Checker;
use super::error::InputError;
use super::schema::*;
use undex_core::conduction::PriceConductivity;
use undex_core::material::Material;
use undex_core::viscosity::{Limiter, MonaghanViscosity, RiemannSolver};
use undex_core::{DensityMethod, Formulation, SchemeConfig, SmoothingLengthLaw};

/// The scheme of section `s`; `riemann_materials` is left empty (it needs the materials).
pub(super) fn scheme_config(ck: &Checker, s: &SchemeSection) -> Result<SchemeConfig, InputError> {
    let scheme = SchemeConfig {
        h_factor: ck.positive("scheme.h_factor", s.h_factor)?,
        smoothing_length: match s.smoothing_length {
            SmoothingLengthKind::Variable => SmoothingLengthLaw::Density,
            SmoothingLengthKind::Constant => SmoothingLengthLaw::Constant,
            SmoothingLengthKind::VariableNotBelowInitial => SmoothingLengthLaw::DensityNotBelowInitial,
        },
        max_h_factor: match s.max_h_factor {
            None => None,
            Some(f) => {
                ck.positive("scheme.max_h_factor", f)?;
                if f < 1.0 {
                    return Err(
                        ck.err("scheme.max_h_factor", format!("must be >= 1 (a multiple of the initial h), got {f}"))
                    );
                }
                Some(f)
            }
        },
        initial_smoothing_length: match s.initial_smoothing_length_m {
            Some(h) => Some(ck.positive("scheme.initial_smoothing_length_m", h)?),
            None => None,
        },
        formulation: match s.formulation {
            FormulationKind::Standard => Formulation::Standard,
            FormulationKind::DensityWeighted => Formulation::DensityWeighted,
        },
        density: match s.density {
            DensityKind::Continuity => DensityMethod::Continuity,
            DensityKind::Summation => DensityMethod::Summation,
        },
        cfl: ck.positive("scheme.cfl", s.cfl)?,
        // Both models keep the Monaghan coefficients: the viscosity's Π_ij, or (with
        // the Riemann solver) only the time-step rule.
        viscosity: MonaghanViscosity {
            alpha: ck.non_negative("scheme.viscosity.alpha", s.viscosity.alpha)?,
            beta: ck.non_negative("scheme.viscosity.beta", s.viscosity.beta)?,
            eta_factor: ck.positive("scheme.viscosity.eta_factor", s.viscosity.eta_factor)?,
        },
        riemann: match s.viscosity.model {
            ViscosityModel::Monaghan => {
                for (key, given) in [
                    ("limiter", s.viscosity.limiter.is_some()),
                    ("shock_slope", s.viscosity.shock_slope.is_some()),
                    ("shock_switch", s.viscosity.shock_switch.is_some()),
                    ("riemann_materials", s.viscosity.riemann_materials.is_some()),
                ] {
                    if given {
                        return Err(ck.err(
                            &format!("scheme.viscosity.{key}"),
                            "is a parameter of model = \"riemann\"; the \"monaghan\" viscosity has none such",
                        ));
                    }
                }
                None
            }
            ViscosityModel::Riemann => {
                let defaults = RiemannSolver::default();
                Some(RiemannSolver {
                    limiter: match s.viscosity.limiter {
                        None => defaults.limiter,
                        Some(LimiterKind::FirstOrder) => Limiter::FirstOrder,
                        Some(LimiterKind::Minmod) => Limiter::Minmod,
                        Some(LimiterKind::VanLeer) => Limiter::VanLeer,
                    },
                    shock_slope: ck.non_negative(
                        "scheme.viscosity.shock_slope",
                        s.viscosity.shock_slope.unwrap_or(defaults.shock_slope),
                    )?,
                    shock_switch: ck.non_negative(
                        "scheme.viscosity.shock_switch",
                        s.viscosity.shock_switch.unwrap_or(defaults.shock_switch),
                    )?,
                })
            }
        },
        conduction: match s.conduction.model {
            ConductionModel::None => None,
            ConductionModel::Price2008 => {
                Some(PriceConductivity { alpha_u: ck.non_negative("scheme.conduction.alpha_u", s.conduction.alpha_u)? })
            }
        },
        min_time_step: ck.positive("scheme.min_time_step_s", s.min_time_step_s)?,
        // Set once the materials are known (below).
        riemann_materials: Vec::new(),
    };
    if scheme.cfl > 1.0 {
        return Err(ck.err(
            "scheme.cfl",
            format!("{} is above 1; the leapfrog is unstable there (the seed uses 0.3)", scheme.cfl),
        ));
    }
    Ok(scheme)
}

/// `scheme.viscosity.riemann_materials`: per material of the case, whether the Riemann
/// solver applies to its pairs. Every name must be a material of a region.
pub(super) fn riemann_materials(
    ck: &Checker,
    names: &[String],
    materials: &[Material],
) -> Result<Vec<bool>, InputError> {
    let field = "scheme.viscosity.riemann_materials";
    if names.is_empty() {
        return Err(ck.err(field, "is empty; leave it out to apply the solver to every material"));
    }
    let mut on = vec![false; materials.len()];
    for (i, name) in names.iter().enumerate() {
        match materials.iter().position(|m| &m.name == name) {
            Some(k) => on[k] = true,
            None => {
                let known: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
                return Err(ck.err(
                    &format!("{field}[{i}]"),
                    format!("\"{name}\" is not a material of any region; the case's materials: {}", known.join(", ")),
                ));
            }
        }
    }
    Ok(on)
}

/// The warnings on the Riemann solver where it is unverified.
pub(super) fn riemann_warnings(spec: &CaseFile, scheme: &SchemeConfig, materials: &[Material]) -> Vec<String> {
    let mut warnings = Vec::new();
    // The Riemann solver is verified on planar 1D shocks only (docs/validation.md §5.1).
    if scheme.riemann.is_some() {
        if spec.case.dimension > 1 {
            warnings.push(format!(
                "scheme.viscosity.model = \"riemann\" is first order in {}D (its reconstruction is 1D only) and \
                 unverified there (docs/validation.md §5.1)",
                spec.case.dimension
            ));
        } else if spec.case.geometry == GeometryKind::Spherical {
            let on = &scheme.riemann_materials;
            let on_products =
                materials.iter().enumerate().any(|(k, m)| m.explosive.is_some() && (on.is_empty() || on[k]));
            if on_products {
                warnings.push(
                    "scheme.viscosity.model = \"riemann\" on the products is experimental in spherical geometry: \
                     the 137 kg sphere fails at 6.8 ms with the default shock_slope (its innermost product shells \
                     collapse); with scheme.viscosity.riemann_materials naming the water alone it finishes \
                     (docs/validation.md §5.1)"
                        .to_string(),
                );
            }
        }
    }
    warnings
}
