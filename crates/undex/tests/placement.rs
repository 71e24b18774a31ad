//! Close-packed lattices (hexagonal in 2D, face-centred cubic in 3D) through the binary:
//! the mass they hold between symmetry planes, and Sod's shock tube run on them. Each
//! test names its reference, its measure and its tolerance.

mod common;
use common::*;

const SOD_2D: &str = "cases/verification/sod_shock_tube_2d/case.toml";
const SOD_3D: &str = "cases/verification/sod_shock_tube_3d/case.toml";

fn run_ok(name: &str, rel: &str, sets: &[String]) -> serde_json::Value {
    let (o, s) = run_case_summary(name, rel, sets);
    assert_ok(&o, name);
    s
}

fn both_regions(lattice: &str) -> Vec<String> {
    (0..2).map(|i| format!("region[{i}].lattice=\"{lattice}\"")).collect()
}

fn initial_mass(s: &serde_json::Value) -> f64 {
    s["conservation"]["initial"]["mass_kg"].as_f64().unwrap()
}

/// Reference: ρ × the volume of the boxes, 1 kg/m³ × 1.0 × 0.04 m² (2D) and × 1.0 × 0.06
/// × 0.06 m³ (3D): the Sod tubes at one density, between symmetry planes on all their
/// faces. The boxes' face layers lie on the planes and keep ½ of their mass per plane
/// (¼ on an edge, ⅛ at a corner), so the masses tile the boxes exactly. Tolerance:
/// round-off (1e-12 relative); a site on a plane kept whole adds ~2 % here.
#[test]
fn close_packed_boxes_between_symmetry_planes_hold_their_mass() {
    for (rel, lattice, volume) in [(SOD_2D, "hexagonal", 0.04), (SOD_3D, "fcc", 0.06 * 0.06)] {
        let mut sets = both_regions(lattice);
        sets.extend([
            "region[1].density_kg_m3=1.0".to_string(),
            "time.end_s=1e-6".into(),
            "time.output_times_s=[]".into(),
        ]);
        let s = run_ok(&format!("mass-{lattice}"), rel, &sets);
        let m = initial_mass(&s);
        eprintln!("{lattice}: mass {m} kg vs ρV = {volume} kg");
        assert!((m / volume - 1.0).abs() < 1e-12, "{lattice}: {m} vs {volume}");
    }
}

/// Reference: the exact Riemann solution of Sod's problem (Toro's solver,
/// `undex_core::reference::riemann_ideal_gas`), through the square (cubic) lattice run at
/// the same spacing. Measure: L1(ρ) at t = 0.15 over every particle, read along the tube
/// (`analysis/sod.rs`), of the 2D (3D) case's thin box between symmetry walls, each state
/// on a hexagonal (fcc) lattice of the same spacing, so the same volume per particle and
/// h. Tolerances: within 20 % of the square (cubic) lattice's L1 (the criterion the 2D
/// and 3D Sod cases meet against the 1D tube), energy conserved to 1e-4. Measured: 2D
/// hexagonal 0.008884 (1,865 particles, 525 steps) vs square 0.008027 (1,600, 387
/// steps), +10.7 %; 3D fcc 0.013542 (5,144, 305 steps) vs cubic 0.013321 (3,600, 211
/// steps), +1.7 %. The close-packed boxes have more particles and steps: their face
/// layers (on the walls) and the thin boxes' stretched steps, and the smaller h of the
/// half-mass wall particles.
#[test]
fn sod_on_close_packed_lattices_matches_the_exact_solution_as_the_square_ones_do() {
    let mut problems = Vec::new();
    for (rel, cartesian, packed) in [(SOD_2D, "square", "hexagonal"), (SOD_3D, "cubic", "fcc")] {
        let l1 = |lattice: &str| {
            let s = run_ok(&format!("sod-{lattice}"), rel, &both_regions(lattice));
            let de = s["conservation"]["relative_energy_change"].as_f64().unwrap();
            assert!(de.abs() < 1e-4, "{lattice}: energy change {de}");
            (s["key_numbers"]["l1_density"].as_f64().unwrap(), s["particles"].clone())
        };
        let ((reference, n_ref), (e, n)) = (l1(cartesian), l1(packed));
        eprintln!(
            "Sod on {packed}: L1 {e:.6} ({n} particles) vs {cartesian} {reference:.6} ({n_ref} particles), {:+.2} %",
            100.0 * (e / reference - 1.0)
        );
        if (e / reference - 1.0).abs() > 0.2 {
            problems.push(format!("{packed}: L1 {e} vs {cartesian} {reference}"));
        }
    }
    assert!(problems.is_empty(), "{problems:?}");
}
