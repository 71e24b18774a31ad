//! Graded shells (`lattice = "shells"`, `case/shells.rs`) through the binary: the
//! placement itself against exact references, read from the t = 0 profile (positions,
//! mass, density, smoothing length of every particle), in 3D (the 137 kg TNT octant of
//! `cases/verification/tnt_sphere_137kg_3d_graded`) and 2D (a graded disc quadrant).
//! Each test names its reference, its measure and its tolerance.

mod common;
use common::*;
use std::f64::consts::PI;

const GRADED_3D: &str = "cases/verification/tnt_sphere_137kg_3d_graded/case.toml";
/// The charge radius a \[m\] and the water's outer radius 6 a of the case.
const A: f64 = 0.271737;
const OUTER: f64 = 1.630422;

struct Particle {
    x: Vec<f64>,
    mass: f64,
    density: f64,
    h: f64,
    material: String,
}

impl Particle {
    fn volume(&self) -> f64 {
        self.mass / self.density
    }
    /// The local spacing (m/ρ)^(1/D) \[m\].
    fn spacing(&self) -> f64 {
        self.volume().powf(1.0 / self.x.len() as f64)
    }
    fn radius(&self) -> f64 {
        self.x.iter().map(|c| c * c).sum::<f64>().sqrt()
    }
}

/// The t = 0 profile of the case `case_path` with `--set` overrides, as text.
fn initial_profile(name: &str, case_path: &std::path::Path, sets: &[String]) -> String {
    let out = temp_dir(name);
    let mut cmd = undex();
    cmd.arg("run").arg(case_path).arg("--out").arg(&out).args(["--force", "-q", "--no-figures", "--threads", "1"]);
    for s in sets.iter().chain(&["time.end_s=1e-9".to_string(), "time.output_times_s=[]".to_string()]) {
        cmd.arg("--set").arg(s);
    }
    let o = cmd.output().expect("the undex binary runs");
    assert_ok(&o, name);
    let text = std::fs::read_to_string(out.join("profiles/profile_0000.csv")).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    text
}

fn parse(text: &str) -> Vec<Particle> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let axes: Vec<usize> = ["x_m", "y_m", "z_m"].iter().filter_map(|a| header.iter().position(|h| h == a)).collect();
    // kg per particle in 3D, kg per metre of depth in 2D
    let m = header.iter().position(|h| *h == "mass_kg" || *h == "mass_kg_m").expect("a mass column");
    let (rho, h, mat) = (col("density_kg_m3"), col("smoothing_length_m"), col("material"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let num = |k: usize| f[k].parse::<f64>().unwrap();
            Particle {
                x: axes.iter().map(|&k| num(k)).collect(),
                mass: num(m),
                density: num(rho),
                h: num(h),
                material: f[mat].to_string(),
            }
        })
        .collect()
}

/// The shells of a particle set: groups of equal radius (to round-off), inside out, each
/// with its outer radius recovered exactly from the volumes: r_out^D = r_in^D + V D/(π/2)
/// (the octant's shell holds V = (π/6)(r_out³ − r_in³), the quadrant's (π/4)(r_out² −
/// r_in²)).
fn shell_outer_radii(particles: &[Particle], dimension: i32) -> Vec<f64> {
    let mut by_radius: Vec<(f64, f64)> = particles.iter().map(|p| (p.radius(), p.volume())).collect();
    by_radius.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut radii = Vec::new();
    let (mut r_in_d, mut volume, mut last) = (0.0f64, 0.0f64, by_radius[0].0);
    for (r, v) in by_radius {
        if r > last * (1.0 + 1e-9) {
            r_in_d += volume * dimension as f64 / (PI / 2.0);
            radii.push(r_in_d.powf(1.0 / dimension as f64));
            volume = 0.0;
        }
        volume += v;
        last = r;
    }
    r_in_d += volume * dimension as f64 / (PI / 2.0);
    radii.push(r_in_d.powf(1.0 / dimension as f64));
    radii
}

/// The smallest distance between two particles, and between a particle and a mirror
/// image of a particle across a coordinate plane through the centre (the symmetry
/// planes), each over the smaller local spacing of the two (brute force over a grid of
/// cells of edge `cell`).
fn closest_approach(particles: &[Particle], cell: f64) -> (f64, f64) {
    use std::collections::HashMap;
    let key = |x: &[f64]| x.iter().map(|c| (c / cell).floor() as i64).collect::<Vec<_>>();
    let mut grid: HashMap<Vec<i64>, Vec<usize>> = HashMap::new();
    for (i, p) in particles.iter().enumerate() {
        grid.entry(key(&p.x)).or_default().push(i);
    }
    let d = particles[0].x.len();
    let mut worst_pair = f64::INFINITY;
    for (i, p) in particles.iter().enumerate() {
        let k = key(&p.x);
        for offset in 0..3usize.pow(d as u32) {
            let mut n = k.clone();
            let mut o = offset;
            for c in n.iter_mut() {
                *c += (o % 3) as i64 - 1;
                o /= 3;
            }
            for &j in grid.get(&n).into_iter().flatten() {
                if j <= i {
                    continue;
                }
                let q = &particles[j];
                let r = p.x.iter().zip(&q.x).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
                worst_pair = worst_pair.min(r / p.spacing().min(q.spacing()));
            }
        }
    }
    // another particle q's image across a plane is farther from p than q itself
    // (|p_x + q_x| ≥ |p_x − q_x| for p_x, q_x ≥ 0), so the pair bound covers it and only
    // a particle's own image, 2 min(x, y, z) away, is left to check
    let worst_mirror = particles
        .iter()
        .map(|p| 2.0 * p.x.iter().cloned().fold(f64::INFINITY, f64::min) / p.spacing())
        .fold(f64::INFINITY, f64::min);
    (worst_pair, worst_mirror)
}

/// Reference: the 1D spacing rule's shell widths (`[region.grading]`: Δr_k ∝ growth^k,
/// uniform `spacing_m` in the charge) and the exact volumes of the octant, (π/6) R³ for
/// the whole set and ρ0 (π/6) a³ = 137/8 kg for the charge (ρ0 = 1630 kg/m³, a =
/// 0.271737 m), with h = 1.5 (m/ρ)^(1/3) (the engine's rule, h_factor = 1.5). Measures:
/// Σ m/ρ, the charge's Σ m, each shell's width recovered from its volume, h/(m/ρ)^(1/3),
/// and the closest approach of two particles and of a particle and its mirror image over
/// the local spacing. Tolerances: 1e-12 on volume and mass (the cells tile the octant
/// exactly: round-off), 1e-9 on the width ratios (round-off of the cube roots), 1e-12 on
/// h; the closest approach at least 0.85 of the local spacing (measured 0.903 at both
/// resolutions, the pole cell of a shell against its neighbour; a point on a plane would
/// give 0, a Fibonacci spiral cut to the octant comes arbitrarily close). Both the case's
/// resolution (a/8 in the charge, 4 % growth) and a/12 (2.67 %).
#[test]
fn graded_shells_tile_the_octant_and_follow_the_1d_spacing_rule() {
    for (n, growth) in [(8.0, 1.04), (12.0, 1.0 + 0.04 * 8.0 / 12.0)] {
        let s = A / n;
        let sets = [
            format!("region[0].grading.first_spacing_m={s}"),
            format!("region[0].grading.growth={growth}"),
            format!("region[1].spacing_m={s}"),
        ];
        let particles = parse(&initial_profile(&format!("shells3d-{n}"), &case(GRADED_3D), &sets));
        let total: f64 = particles.iter().map(|p| p.volume()).sum();
        let octant = PI / 6.0 * OUTER.powi(3);
        let charge: Vec<&Particle> = particles.iter().filter(|p| p.material == "tnt_liu2003").collect();
        let charge_mass: f64 = charge.iter().map(|p| p.mass).sum();
        let exact_charge = 1630.0 * PI / 6.0 * A.powi(3);
        eprintln!(
            "a/{n}: {} particles ({} in the charge), volume {total} vs {octant} m³, charge {charge_mass} vs {exact_charge} kg",
            particles.len(),
            charge.len()
        );
        assert!((total / octant - 1.0).abs() < 1e-12, "volume {total} vs {octant}");
        assert!((charge_mass / exact_charge - 1.0).abs() < 1e-12, "charge mass {charge_mass} vs {exact_charge}");
        assert!(charge.iter().all(|p| p.radius() < A), "a charge particle outside the charge");
        for p in &particles {
            assert!((p.h / (1.5 * p.spacing()) - 1.0).abs() < 1e-12, "h = {} for spacing {}", p.h, p.spacing());
        }
        // shells: widths of the charge uniform, the water's growing by `growth`
        let radii = shell_outer_radii(&particles, 3);
        let widths: Vec<f64> = radii.iter().scan(0.0, |r_in, &r| Some(r - std::mem::replace(r_in, r))).collect();
        let in_charge = radii.iter().filter(|&&r| r <= A * (1.0 + 1e-9)).count();
        assert_eq!(in_charge, n as usize, "charge shells");
        assert!((radii[in_charge - 1] / A - 1.0).abs() < 1e-9, "the charge's last shell ends at a");
        assert!((radii[radii.len() - 1] / OUTER - 1.0).abs() < 1e-9, "the last shell ends at 6 a");
        for (k, w) in widths[..in_charge].iter().enumerate() {
            assert!((w / s - 1.0).abs() < 1e-9, "charge shell {k}: {w} vs {s}");
        }
        let water = &widths[in_charge..];
        for k in 1..water.len() {
            let ratio = water[k] / water[k - 1];
            assert!((ratio / growth - 1.0).abs() < 1e-9, "water shells {k}: ratio {ratio} vs {growth}");
        }
        // the first water shell: the rule's first width, scaled to tile the shell (by
        // less than one width over the whole extent)
        assert!((water[0] / s - 1.0).abs() < water[water.len() - 1] / (OUTER - A), "first water shell {}", water[0]);
        let (pair, mirror) = closest_approach(&particles, 2.0 * widths.iter().cloned().fold(0.0, f64::max));
        eprintln!(
            "a/{n}: {} shells, widths {:.4} … {:.4} m; closest pair {pair:.3}, closest mirror image {mirror:.3} local spacings",
            radii.len(),
            water[0],
            water[water.len() - 1]
        );
        assert!(pair >= 0.85 && mirror >= 0.85, "closest approach {pair}, {mirror}");
    }
}

/// A graded disc quadrant: a core of uniform rings (0.02 m) inside a ring region graded
/// from 0.02 m by 5 % out to 1 m, symmetry planes x = 0 and y = 0. Reference: π R²/4
/// (R = 1 m) for the total area and the core's π r²/4 (r = 0.2 m), at ρ = 1000 kg/m³
/// (kg per metre of depth); the rule's widths. Tolerances as in 3D; closest approach at
/// least 0.85 local spacings (measured 0.983).
#[test]
fn graded_rings_tile_the_quadrant_and_follow_the_1d_spacing_rule() {
    let dir = temp_dir("shells2d-case");
    let path = dir.join("case.toml");
    std::fs::write(
        &path,
        r#"
[case]
name = "shells_2d"
dimension = 2

[time]
end_s = 1e-3

[[region]]
name = "graded"
material = "water_liu2003"
shape = { kind = "ball", centre_m = [0.0, 0.0], radius_m = 1.0, inner_radius_m = 0.2 }
lattice = "shells"

[region.grading]
first_spacing_m = 0.02
growth = 1.05
max_spacing_m = 1.0

[[region]]
name = "core"
material = "water_liu2003"
shape = { kind = "ball", centre_m = [0.0, 0.0], radius_m = 0.2 }
lattice = "shells"
spacing_m = 0.02

[[boundary]]
kind = "symmetry"
axis = "x"
side = "min"
position_m = 0.0

[[boundary]]
kind = "symmetry"
axis = "y"
side = "min"
position_m = 0.0
"#,
    )
    .unwrap();
    let text = initial_profile("shells2d", &path, &[]);
    // bit-reproducible: a second placement writes the same profile
    assert_eq!(text, initial_profile("shells2d-again", &path, &[]), "the placement is not deterministic");
    let _ = std::fs::remove_dir_all(&dir);
    let particles = parse(&text);
    let total: f64 = particles.iter().map(|p| p.volume()).sum();
    let mass: f64 = particles.iter().map(|p| p.mass).sum();
    let radii = shell_outer_radii(&particles, 2);
    let widths: Vec<f64> = radii.iter().scan(0.0, |r_in, &r| Some(r - std::mem::replace(r_in, r))).collect();
    let core = radii.iter().filter(|&&r| r <= 0.2 * (1.0 + 1e-9)).count();
    let core_area: f64 = particles.iter().filter(|p| p.radius() < 0.2).map(|p| p.volume()).sum();
    assert!((total / (PI / 4.0) - 1.0).abs() < 1e-12, "area {total}");
    assert!((mass / (1000.0 * PI / 4.0) - 1.0).abs() < 1e-12, "mass {mass}");
    assert!((core_area / (PI / 4.0 * 0.04) - 1.0).abs() < 1e-12, "core area {core_area}");
    assert_eq!(core, 10, "core rings");
    assert!(widths[..core].iter().all(|w| (w / 0.02 - 1.0).abs() < 1e-9), "core widths {:?}", &widths[..core]);
    for k in core + 1..widths.len() {
        let ratio = widths[k] / widths[k - 1];
        assert!((ratio / 1.05 - 1.0).abs() < 1e-9, "ring {k}: ratio {ratio}");
    }
    for p in &particles {
        assert!((p.h / (1.5 * p.spacing()) - 1.0).abs() < 1e-12, "h = {} for spacing {}", p.h, p.spacing());
    }
    let (pair, mirror) = closest_approach(&particles, 2.0 * widths.iter().cloned().fold(0.0, f64::max));
    eprintln!(
        "2D: {} particles, {} rings; closest pair {pair:.3}, closest mirror image {mirror:.3} local spacings",
        particles.len(),
        radii.len()
    );
    assert!(pair >= 0.85 && mirror >= 0.85, "closest approach {pair}, {mirror}");
}

/// The 137 kg TNT octant on graded shells at the case's resolution (a/8 in the charge,
/// 4 % growth: 8,173 particles, 229 steps, 17 s on one thread). Reference: the 1D
/// spherical run of `cases/liu2003/tnt_sphere_137kg` (its README: 956 MPa at R/a = 2.5,
/// 277 MPa at R/a = 5, real model). Measure: the largest pressure at each fixed gauge
/// (every step). Measured: 527 / 543 MPa (axis / diagonal) at R/a = 2.5, 156 / 159 MPa at
/// R/a = 5, −44 % and −43 % against 1D; the deficit is resolution: it falls to −33 % and
/// −28 % at a/12, −26 % and −20 % at a/16 (orders 0.7–0.8 and 1.1, the case's README and
/// docs/validation.md §12.3), so at this resolution only coarse bounds hold. Tolerances:
/// each R/a = 5 peak within [0.5, 1.05] × 277 MPa and each R/a = 2.5 peak within
/// [0.5, 1.05] × 956 MPa (a lost detonation, a wrong charge mass or a placement with holes
/// moves them far outside; the coarse run's are 0.55–0.57); the axis and diagonal gauges,
/// equal in the spherically symmetric problem, within 5 % of each other (measured 3.0 %
/// and 1.7 %); energy conserved to 1e-3 (measured 3.3e-4).
#[test]
fn the_graded_tnt_octant_reaches_the_gauges_as_its_resolution_allows() {
    let out = temp_dir("graded-tnt-octant");
    let o = undex()
        .arg("run")
        .arg(case(GRADED_3D))
        .arg("--out")
        .arg(&out)
        .args(["--force", "-q", "--no-figures", "--threads", "1"])
        .output()
        .expect("the undex binary runs");
    assert_ok(&o, "graded TNT octant");
    let (_, gauges) = gauge_columns(&out);
    let s = summary(&out);
    let _ = std::fs::remove_dir_all(&out);
    let peak = |name: &str| -> f64 {
        let (_, p) = gauges.iter().find(|(n, _)| n.starts_with(name)).unwrap_or_else(|| panic!("no gauge {name}"));
        p.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
    };
    for (distance, reference) in [("R/a=2.5", 956e6), ("R/a=5", 277e6)] {
        let (axis, diagonal) = (peak(&format!("{distance} axis")), peak(&format!("{distance} diagonal")));
        eprintln!(
            "{distance}: axis {:.0} MPa, diagonal {:.0} MPa ({:+.1} %, {:+.1} % against 1D {:.0} MPa)",
            axis / 1e6,
            diagonal / 1e6,
            100.0 * (axis / reference - 1.0),
            100.0 * (diagonal / reference - 1.0),
            reference / 1e6
        );
        for p in [axis, diagonal] {
            assert!(p > 0.5 * reference && p < 1.05 * reference, "{distance}: peak {p} Pa against {reference} Pa");
        }
        assert!((axis / diagonal - 1.0).abs() < 0.05, "{distance}: axis {axis} Pa, diagonal {diagonal} Pa");
    }
    let de = s["conservation"]["relative_energy_change"].as_f64().unwrap();
    assert!(de.abs() < 1e-3, "energy change {de}");
}

/// Graded rings in r–z (`geometry = "axisymmetric"`, the centre on the axis): a water
/// ball of radius 1 m graded from 0.02 m by 5 %. Reference: ρ (4/3) π R³ = 4188.79 kg.
/// Measure: the initial mass (each particle the lattice rule's ring, 2π r ρ × its cell's
/// area, r the particle's radius rather than the cell's centroid, so O((Δ/R)²) off).
/// Tolerance 1e-3 (measured +5.2e-4).
#[test]
fn graded_rings_in_r_z_hold_the_mass_of_the_ball() {
    let dir = temp_dir("shells-rz-case");
    let path = dir.join("case.toml");
    std::fs::write(
        &path,
        r#"
[case]
name = "shells_rz"
dimension = 2
geometry = "axisymmetric"

[time]
end_s = 1e-9

[[region]]
material = "water_liu2003"
shape = { kind = "ball", centre_m = [0.0, 0.0], radius_m = 1.0 }
lattice = "shells"

[region.grading]
first_spacing_m = 0.02
growth = 1.05
max_spacing_m = 1.0

[[boundary]]
kind = "symmetry"
axis = "x"
side = "min"
position_m = 0.0
"#,
    )
    .unwrap();
    let out = dir.join("out");
    let o = undex()
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .args(["--force", "-q", "--no-figures", "--threads", "1"])
        .output()
        .expect("the undex binary runs");
    assert_ok(&o, "r–z shells");
    let m = summary(&out)["conservation"]["initial"]["mass_kg"].as_f64().unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let exact = 1000.0 * 4.0 / 3.0 * PI;
    eprintln!("r–z: mass {m} kg vs {exact} kg ({:+.2e})", m / exact - 1.0);
    assert!((m / exact - 1.0).abs() < 1e-3, "mass {m} vs {exact}");
}
