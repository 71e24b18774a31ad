//! The built-in material library (`data/materials/*.toml`, compiled into the binary so
//! `undex` works from any directory) and the conversion of a material description into
//! the core's `Material`.
//!
//! Adding a material: put its data file in `data/materials/` (with its source) and add
//! one line to `LIBRARY`.

use crate::case::schema::{EosKind, MaterialSpec};
use std::collections::BTreeMap;
use undex_core::eos::{Eos, EosError, IdealGas, Jwl, MieGruneisen, Tait, WaterPolynomial};
use undex_core::material::{Explosive, Material};

/// (name, file text) of every built-in material: the seed paper's TNT and water, the
/// explosives of the LLNL Explosives Handbook's JWL table (`*_dobratz1985`; sources and
/// the CJ self-check in `data/materials/README.md`), and two ideal gases.
const LIBRARY: &[(&str, &str)] = &[
    ("tnt_liu2003", include_str!("../../../data/materials/tnt_liu2003.toml")),
    ("water_liu2003", include_str!("../../../data/materials/water_liu2003.toml")),
    ("water_tait_cole1948", include_str!("../../../data/materials/water_tait_cole1948.toml")),
    ("water_mie_gruneisen_beyer1960", include_str!("../../../data/materials/water_mie_gruneisen_beyer1960.toml")),
    ("tnt_dobratz1985", include_str!("../../../data/materials/tnt_dobratz1985.toml")),
    ("comp_b_dobratz1985", include_str!("../../../data/materials/comp_b_dobratz1985.toml")),
    ("c4_dobratz1985", include_str!("../../../data/materials/c4_dobratz1985.toml")),
    ("cyclotol_77_23_dobratz1985", include_str!("../../../data/materials/cyclotol_77_23_dobratz1985.toml")),
    ("h6_dobratz1985", include_str!("../../../data/materials/h6_dobratz1985.toml")),
    ("hmx_dobratz1985", include_str!("../../../data/materials/hmx_dobratz1985.toml")),
    ("lx04_dobratz1985", include_str!("../../../data/materials/lx04_dobratz1985.toml")),
    ("lx07_dobratz1985", include_str!("../../../data/materials/lx07_dobratz1985.toml")),
    ("lx10_dobratz1985", include_str!("../../../data/materials/lx10_dobratz1985.toml")),
    ("lx14_dobratz1985", include_str!("../../../data/materials/lx14_dobratz1985.toml")),
    ("nitromethane_dobratz1985", include_str!("../../../data/materials/nitromethane_dobratz1985.toml")),
    ("octol_78_22_dobratz1985", include_str!("../../../data/materials/octol_78_22_dobratz1985.toml")),
    ("pbx9404_dobratz1985", include_str!("../../../data/materials/pbx9404_dobratz1985.toml")),
    ("pentolite_dobratz1985", include_str!("../../../data/materials/pentolite_dobratz1985.toml")),
    ("petn_dobratz1985", include_str!("../../../data/materials/petn_dobratz1985.toml")),
    ("ideal_gas_gamma_1.4", include_str!("../../../data/materials/ideal_gas_gamma_1.4.toml")),
    ("ideal_gas_gamma_5_3", include_str!("../../../data/materials/ideal_gas_gamma_5_3.toml")),
];

/// Names of the built-in materials.
pub fn library_names() -> Vec<&'static str> {
    LIBRARY.iter().map(|(n, _)| *n).collect()
}

/// The built-in material `name`, parsed.
pub fn library_material(name: &str) -> Option<Result<MaterialSpec, String>> {
    LIBRARY.iter().find(|(n, _)| *n == name).map(|(n, text)| {
        let spec = toml::from_str::<MaterialSpec>(text).map_err(|e| format!("built-in material {n}: {e}"))?;
        // A data file copied under a new name must be renamed inside too.
        match spec.name.as_deref() {
            Some(inner) if inner != *n => Err(format!("built-in material {n}: its file says name = \"{inner}\"")),
            _ => Ok(spec),
        }
    })
}

/// Error converting a material: which parameter, what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialError {
    /// Path below the material ("parameters.a_pa", "explosive.specific_energy_j_kg", …).
    pub field: String,
    pub message: String,
}

impl From<EosError> for MaterialError {
    /// An EOS names either one parameter or, for a check of the whole set, itself.
    fn from(e: EosError) -> Self {
        let whole_set =
            ["ideal_gas", "jwl", "water_polynomial", "tait", "mie_gruneisen"].contains(&e.parameter.as_str());
        let field = if whole_set { "parameters".to_string() } else { format!("parameters.{}", e.parameter) };
        MaterialError { field, message: e.message }
    }
}

fn take(params: &BTreeMap<String, f64>, key: &str) -> Result<f64, MaterialError> {
    params
        .get(key)
        .copied()
        .ok_or_else(|| MaterialError { field: format!("parameters.{key}"), message: "is required".to_string() })
}

/// A liquid EOS's keys: `required`, and the optional cavitation floor `pressure_floor_pa`.
fn check_liquid_keys(params: &BTreeMap<String, f64>, required: &[&str]) -> Result<(), MaterialError> {
    let mut allowed = required.to_vec();
    allowed.push("pressure_floor_pa");
    check_keys(params, &allowed, required)
}

fn check_keys(params: &BTreeMap<String, f64>, allowed: &[&str], required: &[&str]) -> Result<(), MaterialError> {
    for k in params.keys() {
        if !allowed.contains(&k.as_str()) {
            return Err(MaterialError {
                field: format!("parameters.{k}"),
                message: format!("unknown parameter; allowed: {}", allowed.join(", ")),
            });
        }
    }
    for k in required {
        take(params, k)?;
    }
    for (k, v) in params {
        if !v.is_finite() {
            return Err(MaterialError {
                field: format!("parameters.{k}"),
                message: format!("must be finite, got {v}"),
            });
        }
    }
    Ok(())
}

/// Chemical energies per mass E0 [J/kg] undex accepts for an explosive. Every row of the
/// JWL table of the LLNL Explosives Handbook (Dobratz & Crawford 1985, Table 8-7) lies
/// between 3.6 MJ/kg (LX-17) and 6.2 MJ/kg (BTF) per mass, and between 4.1e9 J/m³ (HNS at
/// 1000 kg/m³) and 1.15e10 J/m³ per volume, the unit the handbook prints. 20 MJ/kg is
/// three times the largest per-mass value and 200 times below the smallest per-volume one;
/// 0.5 MJ/kg is seven times below the smallest per-mass value and 80 times above the
/// largest one entered in kJ/kg. A value outside 0.5–20 MJ/kg is therefore a unit mistake.
pub const EXPLOSIVE_ENERGY_RANGE_J_KG: (f64, f64) = (5.0e5, 2.0e7);

/// Build the core material `name` from its description, checking every parameter.
pub fn build_material(name: &str, spec: &MaterialSpec) -> Result<Material, MaterialError> {
    let p = &spec.parameters;
    let eos = match spec.eos {
        EosKind::IdealGas => {
            check_keys(p, &["gamma"], &["gamma"])?;
            Eos::IdealGas(IdealGas::new(take(p, "gamma")?)?)
        }
        EosKind::Jwl => {
            let keys = ["a_pa", "b_pa", "r1", "r2", "omega", "reference_density_kg_m3"];
            check_keys(p, &keys, &keys)?;
            Eos::Jwl(Jwl::new(
                take(p, "a_pa")?,
                take(p, "b_pa")?,
                take(p, "r1")?,
                take(p, "r2")?,
                take(p, "omega")?,
                take(p, "reference_density_kg_m3")?,
            )?)
        }
        EosKind::WaterPolynomial => {
            check_liquid_keys(p, &["a1_pa", "a2_pa", "a3_pa", "b0", "b1", "reference_density_kg_m3"])?;
            let w = WaterPolynomial {
                a1: take(p, "a1_pa")?,
                a2: take(p, "a2_pa")?,
                a3: take(p, "a3_pa")?,
                b0: take(p, "b0")?,
                b1: take(p, "b1")?,
                rho0: take(p, "reference_density_kg_m3")?,
                pressure_floor: p.get("pressure_floor_pa").copied(),
            };
            w.validate()?;
            Eos::WaterPolynomial(w)
        }
        EosKind::Tait => {
            check_liquid_keys(p, &["exponent_n", "b_pa", "reference_density_kg_m3"])?;
            let t = Tait {
                n: take(p, "exponent_n")?,
                b: take(p, "b_pa")?,
                rho0: take(p, "reference_density_kg_m3")?,
                pressure_floor: p.get("pressure_floor_pa").copied(),
            };
            t.validate()?;
            Eos::Tait(t)
        }
        EosKind::MieGruneisen => {
            check_liquid_keys(p, &["sound_speed_m_s", "hugoniot_slope", "gruneisen_gamma", "reference_density_kg_m3"])?;
            let m = MieGruneisen {
                c0: take(p, "sound_speed_m_s")?,
                s: take(p, "hugoniot_slope")?,
                gamma0: take(p, "gruneisen_gamma")?,
                rho0: take(p, "reference_density_kg_m3")?,
                pressure_floor: p.get("pressure_floor_pa").copied(),
            };
            m.validate()?;
            Eos::MieGruneisen(m)
        }
    };
    let explosive = match &spec.explosive {
        None => None,
        Some(ex) => {
            let Eos::Jwl(jwl) = &eos else {
                return Err(MaterialError {
                    field: "explosive".to_string(),
                    message: "an explosive needs the products' EOS \"jwl\"".to_string(),
                });
            };
            if !(ex.detonation_velocity_m_s.is_finite() && ex.detonation_velocity_m_s > 0.0) {
                return Err(MaterialError {
                    field: "explosive.detonation_velocity_m_s".to_string(),
                    message: format!("must be a positive finite speed, got {}", ex.detonation_velocity_m_s),
                });
            }
            if !(ex.specific_energy_j_kg.is_finite() && ex.specific_energy_j_kg > 0.0) {
                return Err(MaterialError {
                    field: "explosive.specific_energy_j_kg".to_string(),
                    message: format!("must be positive and finite, got {}", ex.specific_energy_j_kg),
                });
            }
            if let Some(p) = ex.published_cj_pressure_pa {
                if !(p.is_finite() && p > 0.0) {
                    return Err(MaterialError {
                        field: "explosive.published_cj_pressure_pa".to_string(),
                        message: format!("must be a positive finite pressure, got {p}"),
                    });
                }
            }
            let (lo, hi) = EXPLOSIVE_ENERGY_RANGE_J_KG;
            let e0 = ex.specific_energy_j_kg;
            if !(lo..=hi).contains(&e0) {
                let hint = if e0 > hi {
                    format!(
                        "; if it is an energy per volume [J/m³], per mass it is {:.4e} J/kg (divided by ρ0 = {} kg/m³)",
                        e0 / jwl.rho0,
                        jwl.rho0
                    )
                } else {
                    "; if it is in kJ/kg, multiply by 1000".to_string()
                };
                return Err(MaterialError {
                    field: "explosive.specific_energy_j_kg".to_string(),
                    message: format!(
                        "{e0:e} J/kg is not a plausible chemical energy per mass of an explosive ({lo:e} to {hi:e} J/kg){hint}"
                    ),
                });
            }
            let cj = undex_core::detonation::chapman_jouguet(jwl, ex.specific_energy_j_kg);
            Some(Explosive {
                detonation_velocity: ex.detonation_velocity_m_s,
                specific_energy: ex.specific_energy_j_kg,
                density: jwl.rho0,
                cj_relative_volume: cj.relative_volume,
            })
        }
    };
    Ok(Material { name: name.to_string(), eos, explosive })
}

/// Reference density of a material, if its EOS has one.
pub fn reference_density(m: &Material) -> Option<f64> {
    match &m.eos {
        Eos::Jwl(j) => Some(j.rho0),
        other => other.liquid_reference_density(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use undex_core::eos::EquationOfState;

    /// Reference: the measured properties its data file cites for fresh water at 20 °C,
    /// c0 = 1482.3 m/s (Del Grosso & Mader 1972) at ρ0 = 998.2 kg/m³ (Kell 1975), and
    /// B/A = n − 1 = 6.15 for Cole's n = 7.15. The rounded B of the file gives c0 within 0.01 %.
    #[test]
    fn the_tait_water_has_the_sound_speed_it_cites() {
        let spec = library_material("water_tait_cole1948").unwrap().unwrap();
        let m = build_material("water_tait_cole1948", &spec).unwrap();
        let Eos::Tait(t) = m.eos else { panic!("not a Tait EOS") };
        let c0 = m.eos.sound_speed_squared(t.rho0, 0.0).sqrt();
        assert!((c0 / 1482.3 - 1.0).abs() < 1e-4, "c0 = {c0}");
        assert!((t.b_over_a() - 6.15).abs() < 1e-12);
        assert_eq!(m.eos.pressure(t.rho0, 0.0), 0.0);
    }

    /// Reference: the measured properties its data file cites for fresh water at 20 °C:
    /// c0 = 1482.3 m/s (Del Grosso & Mader 1972), B/A = 5.0 (Beyer 1960), ρ0 = 998.2 kg/m³
    /// (Kell 1975). Measure: c(ρ0, 0) = c0 to 1e-12; B/A = (ρ0/c0²) ∂²p/∂ρ² on the
    /// Hugoniot side of ρ0 (a second-order one-sided difference) within 1e-3 of 5.0.
    #[test]
    fn the_mie_gruneisen_water_has_the_sound_speed_and_nonlinearity_it_cites() {
        let spec = library_material("water_mie_gruneisen_beyer1960").unwrap().unwrap();
        let m = build_material("water_mie_gruneisen_beyer1960", &spec).unwrap();
        let Eos::MieGruneisen(w) = m.eos else { panic!("not a Mie–Grüneisen EOS") };
        let c0 = m.eos.sound_speed_squared(w.rho0, 0.0).sqrt();
        assert!((c0 / 1482.3 - 1.0).abs() < 1e-12, "c0 = {c0}");
        assert_eq!(m.eos.pressure(w.rho0, 0.0), 0.0);
        let d = w.rho0 * 1e-4;
        let p = |k: f64| {
            let rho = w.rho0 + k * d;
            m.eos.pressure(rho, w.hugoniot(rho).1)
        };
        let second = (2.0 * p(0.0) - 5.0 * p(1.0) + 4.0 * p(2.0) - p(3.0)) / (d * d);
        let b_over_a = w.rho0 * second / (c0 * c0);
        assert!((b_over_a - 5.0).abs() < 1e-3, "B/A = {b_over_a}");
        assert!(!m.eos.is_barotropic());
    }

    /// Every library file parses and builds (a bad data file fails here, not in a run).
    #[test]
    fn every_library_material_builds() {
        for name in library_names() {
            let spec = library_material(name).unwrap().unwrap();
            assert_eq!(spec.name.as_deref(), Some(name), "the file's name matches its registry name");
            build_material(name, &spec).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        }
    }

    /// A JWL set counts as consistent with its published CJ state when its own CJ state
    /// (`undex_core::detonation::chapman_jouguet`) is within 0.5 % of the published D
    /// (`undex check` warns beyond it: a weak or overdriven detonation) and within 1 % of
    /// the published p_CJ (p_CJ ∝ D², so twice the D tolerance).
    const CONSISTENT_D: f64 = 0.005;
    const CONSISTENT_P: f64 = 0.01;

    /// What the CJ self-check of a library explosive must find.
    enum Expect {
        /// Within the tolerances above.
        Consistent,
        /// Outside them: the measured relative differences (D_CJ/D − 1, p_CJ/p − 1) lie in
        /// these bands (the measured value ± 0.0002, room for the solver's last digits only).
        Inconsistent { d: (f64, f64), p: (f64, f64) },
    }

    /// The CJ state of the library explosive `name`'s own JWL set and E0 against the D and
    /// p_CJ published with it (its data file's `detonation_velocity_m_s` and
    /// `published_cj_pressure_pa`); the data file says INCONSISTENT exactly when the set is.
    fn cj_self_check(name: &str, expect: Expect) {
        let spec = library_material(name).unwrap().unwrap();
        let text = LIBRARY.iter().find(|(n, _)| *n == name).unwrap().1;
        let m = build_material(name, &spec).unwrap();
        let (Eos::Jwl(jwl), Some(ex)) = (&m.eos, &spec.explosive) else { panic!("{name} is not a JWL explosive") };
        let published_p = ex.published_cj_pressure_pa.unwrap_or_else(|| panic!("{name}: no published p_CJ"));
        let cj = undex_core::detonation::chapman_jouguet(jwl, ex.specific_energy_j_kg);
        let rd = cj.detonation_velocity / ex.detonation_velocity_m_s - 1.0;
        let rp = cj.pressure / published_p - 1.0;
        let consistent = rd.abs() <= CONSISTENT_D && rp.abs() <= CONSISTENT_P;
        let what = format!(
            "{name}: D_CJ = {:.1} m/s ({:+.3} %), p_CJ = {:.4e} Pa ({:+.3} %)",
            cj.detonation_velocity,
            100.0 * rd,
            cj.pressure,
            100.0 * rp
        );
        match expect {
            Expect::Consistent => assert!(consistent, "{what}: not within 0.5 % in D and 1 % in p_CJ"),
            Expect::Inconsistent { d, p } => {
                assert!(!consistent, "{what}: consistent, but expected outside the tolerance");
                assert!((d.0..=d.1).contains(&rd), "{what}: D outside the measured band {d:?}");
                assert!((p.0..=p.1).contains(&rp), "{what}: p_CJ outside the measured band {p:?}");
            }
        }
        assert_eq!(
            text.contains("INCONSISTENT"),
            !consistent,
            "{what}: the data file must say INCONSISTENT exactly when the set is"
        );
    }

    macro_rules! cj_self_checks {
        ($($(#[$doc:meta])* $test:ident: $name:literal => $expect:expr;)*) => {
            $( $(#[$doc])* #[test] fn $test() { cj_self_check($name, $expect) } )*
            /// The explosives the CJ self-check covers.
            const CJ_CHECKED: &[&str] = &[$($name),*];
        };
    }

    // Reference for each: the D and p_CJ published with the set, B.M. Dobratz and P.C.
    // Crawford, LLNL Explosives Handbook, UCRL-52997 Chg. 2 (1985), Table 8-7 (read as
    // data/materials/README.md says). Measure: D_CJ/D − 1 and p_CJ/p − 1 of the set's own
    // CJ state. Tolerance: `CONSISTENT_D`, `CONSISTENT_P`, or the measured band.
    cj_self_checks! {
        /// Measured −0.01 % in D, −0.00 % in p_CJ.
        tnt_dobratz1985_reproduces_its_cj_state: "tnt_dobratz1985" => Expect::Consistent;
        /// Measured −0.00 %, −0.00 %.
        comp_b_dobratz1985_reproduces_its_cj_state: "comp_b_dobratz1985" => Expect::Consistent;
        /// Measured −0.00 %, −0.00 %.
        c4_dobratz1985_reproduces_its_cj_state: "c4_dobratz1985" => Expect::Consistent;
        /// Measured −0.00 %, −0.00 %.
        cyclotol_77_23_dobratz1985_reproduces_its_cj_state: "cyclotol_77_23_dobratz1985" => Expect::Consistent;
        /// Measured +0.01 %, +0.01 %.
        h6_dobratz1985_reproduces_its_cj_state: "h6_dobratz1985" => Expect::Consistent;
        /// The handbook's HMX set is 1.26 % slow and 4.87 % low in p_CJ against its own
        /// published CJ state (p_CJ marked estimated there); issue 16's HMX run.
        hmx_dobratz1985_misses_its_published_cj_state: "hmx_dobratz1985" => Expect::Inconsistent { d: (-0.0128, -0.0124), p: (-0.0489, -0.0485) };
        /// Measured −0.00 %, −0.01 %.
        lx04_dobratz1985_reproduces_its_cj_state: "lx04_dobratz1985" => Expect::Consistent;
        /// Measured −0.00 %, +0.01 %.
        lx07_dobratz1985_reproduces_its_cj_state: "lx07_dobratz1985" => Expect::Consistent;
        /// Measured −0.00 %, −0.00 %.
        lx10_dobratz1985_reproduces_its_cj_state: "lx10_dobratz1985" => Expect::Consistent;
        /// Measured +0.00 %, +0.01 %.
        lx14_dobratz1985_reproduces_its_cj_state: "lx14_dobratz1985" => Expect::Consistent;
        /// Measured −0.30 %, −0.01 % (the largest D difference of the consistent sets).
        nitromethane_dobratz1985_reproduces_its_cj_state: "nitromethane_dobratz1985" => Expect::Consistent;
        /// Measured +0.07 %, +0.09 %.
        octol_78_22_dobratz1985_reproduces_its_cj_state: "octol_78_22_dobratz1985" => Expect::Consistent;
        /// Measured +0.00 %, +0.00 % (with A = 8.524 Mbar; the text layer's 6.524 would give −9 %).
        pbx9404_dobratz1985_reproduces_its_cj_state: "pbx9404_dobratz1985" => Expect::Consistent;
        /// Measured +0.00 %, +0.00 %.
        pentolite_dobratz1985_reproduces_its_cj_state: "pentolite_dobratz1985" => Expect::Consistent;
        /// Measured +0.01 %, +0.03 %.
        petn_dobratz1985_reproduces_its_cj_state: "petn_dobratz1985" => Expect::Consistent;
    }

    /// Every library explosive that publishes a CJ pressure has its CJ self-check above,
    /// and the library holds at least ten of them (issue 16, item 4).
    #[test]
    fn every_published_explosive_has_a_cj_self_check() {
        let published: Vec<&str> = library_names()
            .into_iter()
            .filter(|n| {
                library_material(n).unwrap().unwrap().explosive.is_some_and(|e| e.published_cj_pressure_pa.is_some())
            })
            .collect();
        let mut checked = CJ_CHECKED.to_vec();
        checked.sort_unstable();
        let mut found = published.clone();
        found.sort_unstable();
        assert_eq!(found, checked);
        assert!(published.len() >= 10, "{published:?}");
    }

    /// Reference: the handbook's per-volume E0 converted to per mass (E0/ρ0). Measure: every
    /// library explosive's E0 lies at least a factor of 3 inside `EXPLOSIVE_ENERGY_RANGE_J_KG`,
    /// and its per-volume value (what a user might type by mistake) at least 100 times above
    /// the upper bound, so the check separates the two units with room to spare.
    #[test]
    fn library_energies_lie_well_inside_the_plausible_range() {
        let (lo, hi) = EXPLOSIVE_ENERGY_RANGE_J_KG;
        for name in library_names() {
            let spec = library_material(name).unwrap().unwrap();
            let (Some(ex), Some(rho0)) = (&spec.explosive, spec.parameters.get("reference_density_kg_m3")) else {
                continue;
            };
            let e0 = ex.specific_energy_j_kg;
            assert!(e0 >= 3.0 * lo && 3.0 * e0 <= hi, "{name}: E0 = {e0} J/kg");
            assert!(e0 * rho0 >= 100.0 * hi, "{name}: E0 per volume = {} J/m3", e0 * rho0);
        }
    }

    /// Reference: seed paper, JWL at ρ/ρ0 = 1, E = E0 gives 8.3759e9 Pa.
    #[test]
    fn library_tnt_is_the_seed_set() {
        let m = build_material("tnt_liu2003", &library_material("tnt_liu2003").unwrap().unwrap()).unwrap();
        let ex = m.explosive.unwrap();
        let p = m.eos.pressure(ex.density, ex.specific_energy);
        assert!((p - 8.3759e9).abs() / 8.3759e9 < 1e-4);
        assert_eq!(ex.detonation_velocity, 6930.0);
    }
}
