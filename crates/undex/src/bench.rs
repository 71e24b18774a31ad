//! `undex bench`: throughput on fixed inputs, reported the way the field does
//! (particle-steps per second and pair interactions per second), for a given number of
//! threads. Only the time-stepping loop is timed (no outputs).
//!
//! Inputs:
//! * `sod`: the Sod case of `cases/verification/sod_shock_tube/` (N = 2880 by default),
//!   a fixed number of steps;
//! * `sod-scaling`: the same at N = 2880 · 2^k, to show that the cost per step grows
//!   linearly with N;
//! * `slab`: the 4000-particle TNT slab of `cases/liu2003/tnt_slab_detonation/`;
//! * `sphere`: the 137 kg TNT sphere in water of `cases/liu2003/tnt_sphere_137kg/`
//!   (spherical geometry, two materials, graded shells) from ignition;
//! * `lattice3d`: a 3D ideal-gas lattice (46³ ≈ 97 000 particles) with a Gaussian
//!   pressure bump, on the 3D cell list, so the 3D path stays honest;
//! * `lattice3d-1m`: the same with 100³ = 10⁶ particles, a few steps, to check the
//!   memory a large 3D run needs (not part of `all`).
//!
//! Each run also reports the bytes per particle that the run's buffers hold
//! (`Simulation::memory_bytes`, after the timed steps), and the command ends with the
//! process's peak resident memory (Linux: `VmHWM`), which bounds what the largest of
//! its runs needed.

use crate::case::{build::build_case, load::parse_case_text, Case};
use serde_json::{json, Value};
use std::path::Path;
use std::time::Instant;
use undex_core::diagnostics::PhaseTimes;
use undex_core::eos::{Eos, IdealGas};
use undex_core::geometry::{Geometry, Planar, Spherical};
use undex_core::kernel::CubicSpline;
use undex_core::material::Material;
use undex_core::neighbours::{CellList, NeighbourSearch};
use undex_core::particles::{InitialParticle, ParticleState};
use undex_core::{SchemeConfig, Simulation};

pub const SOD_CASE: &str = include_str!("../../../cases/verification/sod_shock_tube/case.toml");
pub const SLAB_CASE: &str = include_str!("../../../cases/liu2003/tnt_slab_detonation/case.toml");
pub const SPHERE_CASE: &str = include_str!("../../../cases/liu2003/tnt_sphere_137kg/case.toml");

/// Result of one benchmark run.
#[derive(Clone, Debug)]
pub struct BenchResult {
    pub name: String,
    pub particles: usize,
    pub steps: u64,
    pub threads: usize,
    pub wall_time_s: f64,
    pub pair_interactions: u64,
    /// Times the neighbour lists were built during the timed steps.
    pub list_builds: u64,
    /// Bytes held by the run's buffers after the timed steps.
    pub memory_bytes: usize,
    pub phases: PhaseTimes,
}

impl BenchResult {
    pub fn particle_steps_per_s(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.wall_time_s
    }
    pub fn bytes_per_particle(&self) -> f64 {
        self.memory_bytes as f64 / self.particles as f64
    }
    pub fn to_json(&self) -> Value {
        json!({
            "name": self.name,
            "particles": self.particles,
            "steps": self.steps,
            "threads": self.threads,
            "wall_time_s": self.wall_time_s,
            "particle_steps_per_s": self.particle_steps_per_s(),
            "pair_interactions_per_s": self.pair_interactions as f64 / self.wall_time_s,
            "neighbour_list_builds": self.list_builds,
            "memory_bytes": self.memory_bytes,
            "bytes_per_particle": self.bytes_per_particle(),
            "phase_times_s": {
                "predict_eos": self.phases.predict_eos, "boundaries": self.phases.boundaries,
                "neighbours": self.phases.neighbours, "density": self.phases.density,
                "rates": self.phases.rates, "integrate": self.phases.integrate,
            },
        })
    }
}

fn step_loop<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    name: &str,
    sim: &mut Simulation<D, G, S>,
    steps: u64,
) -> Result<BenchResult, String> {
    // One untimed step so buffers are allocated before timing.
    let dt = sim.evaluate().map_err(|e| e.to_string())?;
    sim.advance(dt, None);
    let pairs0 = sim.pair_interactions();
    let builds0 = sim.neighbour_list_builds();
    let phases0 = sim.phase_times();
    let t = Instant::now();
    let _awake = undex_core::threads::KeepAwake::new();
    for _ in 0..steps {
        let dt = sim.evaluate().map_err(|e| e.to_string())?;
        sim.advance(dt, None);
    }
    let wall = t.elapsed().as_secs_f64();
    let p1 = sim.phase_times();
    Ok(BenchResult {
        name: name.to_string(),
        particles: sim.len(),
        steps,
        threads: rayon::current_num_threads(),
        wall_time_s: wall,
        pair_interactions: sim.pair_interactions() - pairs0,
        list_builds: sim.neighbour_list_builds() - builds0,
        memory_bytes: sim.memory_bytes(),
        phases: p1.minus(&phases0),
    })
}

fn embedded_case(name: &str, text: &str, overrides: &[String]) -> Result<Case, String> {
    let path = Path::new(name);
    let (text, file) = parse_case_text(path, text, overrides).map_err(|e| e.to_string())?;
    build_case(path, text, file).map_err(|e| e.to_string())
}

/// The Sod case with `scale` × its particle count, for `steps` steps.
pub fn bench_sod(scale: u64, steps: u64) -> Result<BenchResult, String> {
    let case = embedded_case(
        "cases/verification/sod_shock_tube/case.toml",
        SOD_CASE,
        &[format!("region[0].particles={}", 2560 * scale), format!("region[1].particles={}", 320 * scale)],
    )?;
    let mut sim = crate::run::line_simulation(&case, Planar::new(CubicSpline))?;
    step_loop(&format!("sod N={}", case.particle_count()), &mut sim, steps)
}

/// The TNT slab detonation (4000 particles, real model: JWL products, programmed burn),
/// for `steps` steps from ignition.
pub fn bench_slab(steps: u64) -> Result<BenchResult, String> {
    let case = embedded_case("cases/liu2003/tnt_slab_detonation/case.toml", SLAB_CASE, &[])?;
    let mut sim = crate::run::line_simulation(&case, Planar::new(CubicSpline))?;
    step_loop(&format!("slab N={}", case.particle_count()), &mut sim, steps)
}

/// The 137 kg TNT sphere in water (real model), for `steps` steps from ignition: the
/// detonation and the first shock in the water.
pub fn bench_sphere(steps: u64) -> Result<BenchResult, String> {
    let case = embedded_case("cases/liu2003/tnt_sphere_137kg/case.toml", SPHERE_CASE, &[])?;
    let mut sim = crate::run::line_simulation(&case, Spherical)?;
    step_loop(&format!("sphere N={}", case.particle_count()), &mut sim, steps)
}

/// A 3D ideal-gas lattice of n³ particles (unit cube, ρ = 1, p = 1 plus a Gaussian
/// bump), on the cell list.
pub fn bench_lattice3d(n: usize, steps: u64) -> Result<BenchResult, String> {
    let dx = 1.0 / n as f64;
    let gamma = 1.4;
    let mut particles = Vec::with_capacity(n * n * n);
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx, (k as f64 + 0.5) * dx];
                let r2 = (x[0] - 0.5).powi(2) + (x[1] - 0.5).powi(2) + (x[2] - 0.5).powi(2);
                let p = 1.0 + 0.5 * (-r2 / 0.01).exp();
                particles.push(InitialParticle {
                    position: x,
                    velocity: [0.0; 3],
                    density: 1.0,
                    specific_energy: p / (gamma - 1.0),
                    mass: dx * dx * dx,
                    material: 0,
                });
            }
        }
    }
    let materials = vec![Material {
        name: "ideal_gas".into(),
        eos: Eos::IdealGas(IdealGas::new(gamma).map_err(|e| e.to_string())?),
        explosive: None,
    }];
    let mut sim = Simulation::new(
        Planar::<3, _>::new(CubicSpline),
        CellList::<3>::default(),
        SchemeConfig::default(),
        materials,
        None,
        Vec::new(),
        None,
        ParticleState::new(&particles),
        true,
    );
    step_loop(&format!("lattice3d N={}", n * n * n), &mut sim, steps)
}

/// The `undex bench` command.
pub fn command(which: &str, steps: Option<u64>, threads: &[usize], json: bool) -> i32 {
    let threads = if threads.is_empty() { vec![1, 2] } else { threads.to_vec() };
    if steps == Some(0) {
        eprintln!("error: --steps must be at least 1");
        return crate::exit_code::EXIT_BAD_INPUT;
    }
    type Run = Box<dyn Fn() -> Result<Vec<BenchResult>, String> + Send + Sync>;
    let runs: Vec<(&str, Run)> = vec![
        ("sod", Box::new(move || Ok(vec![bench_sod(1, steps.unwrap_or(1500))?]))),
        (
            "sod-scaling",
            Box::new(move || (0..4).map(|k| bench_sod(1 << k, steps.unwrap_or(300))).collect::<Result<Vec<_>, _>>()),
        ),
        ("slab", Box::new(move || Ok(vec![bench_slab(steps.unwrap_or(5000))?]))),
        ("sphere", Box::new(move || Ok(vec![bench_sphere(steps.unwrap_or(6000))?]))),
        ("lattice3d", Box::new(move || Ok(vec![bench_lattice3d(46, steps.unwrap_or(20))?]))),
        ("lattice3d-1m", Box::new(move || Ok(vec![bench_lattice3d(100, steps.unwrap_or(3))?]))),
    ];
    // Too large for a routine `all`: only when asked for by name.
    let in_all = |name: &str| name != "lattice3d-1m";
    let known: Vec<&str> = runs.iter().map(|(n, _)| *n).collect();
    if which != "all" && !known.contains(&which) {
        eprintln!("error: unknown benchmark \"{which}\"; allowed: all, {}", known.join(", "));
        return crate::exit_code::EXIT_BAD_INPUT;
    }
    if !json {
        println!(
            "{:<22} {:>8} {:>7} {:>8} {:>10} {:>14} {:>14} {:>7} {:>11}",
            "benchmark", "N", "steps", "threads", "wall [s]", "particle-st/s", "pairs/s", "builds", "B/particle"
        );
    }
    let mut measured = Vec::new();
    for (name, run) in &runs {
        if !(which == *name || which == "all" && in_all(name)) {
            continue;
        }
        for &t in &threads {
            let pool = match rayon::ThreadPoolBuilder::new().num_threads(t).build() {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("error: cannot start {t} threads: {e}");
                    return crate::exit_code::EXIT_ERROR;
                }
            };
            match pool.install(run) {
                Ok(results) => {
                    for r in results {
                        if json {
                            println!("{}", r.to_json());
                        } else {
                            println!(
                                "{:<22} {:>8} {:>7} {:>8} {:>10.3} {:>14.3e} {:>14.3e} {:>7} {:>11.0}",
                                r.name,
                                r.particles,
                                r.steps,
                                r.threads,
                                r.wall_time_s,
                                r.particle_steps_per_s(),
                                r.pair_interactions as f64 / r.wall_time_s,
                                r.list_builds,
                                r.bytes_per_particle()
                            );
                        }
                        measured.push(r);
                    }
                }
                Err(e) => {
                    eprintln!("error: benchmark {name}: {e}");
                    return crate::exit_code::EXIT_FAILED;
                }
            }
        }
    }
    if !json {
        print_phase_table(&measured);
        if let Some(bytes) = peak_resident_bytes() {
            println!();
            println!("peak resident memory of the process: {:.0} MB", bytes as f64 / 1e6);
        }
    }
    crate::exit_code::EXIT_OK
}

/// The process's peak resident set size \[B\] (`VmHWM` of /proc/self/status); `None`
/// where that is not available.
fn peak_resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Where the time of each run went: nanoseconds per particle-step in each phase of the
/// step, so that an optimisation can be aimed at the phase that costs most.
fn print_phase_table(results: &[BenchResult]) {
    println!();
    println!(
        "{:<22} {:>8} {:>12} {:>10} {:>10} {:>8} {:>8} {:>10} {:>8}",
        "ns per particle-step",
        "threads",
        "predict+eos",
        "boundaries",
        "neighbours",
        "density",
        "rates",
        "integrate",
        "total"
    );
    for r in results {
        let per = 1e9 / (r.particles as f64 * r.steps as f64);
        let p = &r.phases;
        println!(
            "{:<22} {:>8} {:>12.1} {:>10.1} {:>10.1} {:>8.1} {:>8.1} {:>10.1} {:>8.1}",
            r.name,
            r.threads,
            p.predict_eos * per,
            p.boundaries * per,
            p.neighbours * per,
            p.density * per,
            p.rates * per,
            p.integrate * per,
            r.wall_time_s * per
        );
    }
}
