//! Contracts of the engine, each tested against its definition:
//! * no heap allocation inside a time step once buffers are sized (counting allocator);
//! * bitwise-identical results for 1 and 2 threads (determinism), in 1D and in 3D (Verlet
//!   lists kept and rebuilt, particles reordered along the Morton curve);
//! * mass exact, momentum conserved to round-off without boundaries, total energy
//!   conserved to the leapfrog's accuracy.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use undex_core::boundary::{Boundary, SymmetryPlane};
use undex_core::conduction::PriceConductivity;
use undex_core::detonation::{BurnRule, Detonation, Initiation};
use undex_core::eos::{Eos, IdealGas, Jwl, WaterPolynomial};
use undex_core::geometry::{Geometry, Planar, Spherical};
use undex_core::kernel::CubicSpline;
use undex_core::material::{Explosive, Material};
use undex_core::neighbours::{CellList, NeighbourSearch, SortedSweep};
use undex_core::particles::{InitialParticle, ParticleState};
use undex_core::viscosity::{Limiter, MonaghanViscosity, RiemannSolver};
use undex_core::{DensityMethod, Formulation, SchemeConfig, Simulation};

/// Counts allocations while `COUNTING` is set, made by the threads that run the
/// simulation (the test thread and the rayon pool's workers), not by the test harness.
struct Counting;
static COUNTING: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static ENROLLED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn counted() -> bool {
    COUNTING.load(Ordering::Relaxed) && ENROLLED.with(|e| e.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if counted() {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if counted() {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Only one test may count at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn gas() -> Material {
    Material { name: "gas".into(), eos: Eos::IdealGas(IdealGas::new(1.4).unwrap()), explosive: None }
}

fn tnt() -> Material {
    let jwl = Jwl::new(3.712e11, 0.0321e11, 4.15, 0.95, 0.30, 1630.0).unwrap();
    let cj = undex_core::detonation::chapman_jouguet(&jwl, 4.29e6);
    Material {
        name: "tnt".into(),
        eos: Eos::Jwl(jwl),
        explosive: Some(Explosive {
            detonation_velocity: 6930.0,
            specific_energy: 4.29e6,
            density: 1630.0,
            cj_relative_volume: cj.relative_volume,
        }),
    }
}

fn water() -> Material {
    Material {
        name: "water".into(),
        eos: Eos::WaterPolynomial(WaterPolynomial {
            a1: 2.2e9,
            a2: 9.54e9,
            a3: 1.457e10,
            b0: 0.28,
            b1: 0.28,
            rho0: 1000.0,
            pressure_floor: None,
        }),
        explosive: None,
    }
}

/// Sod-like 1D tube: n left particles, n/8 right, equal masses.
fn sod(n: usize) -> Vec<InitialParticle<1>> {
    let mut p = Vec::new();
    for i in 0..n {
        let w = 0.5 / n as f64;
        p.push(InitialParticle {
            position: [-0.5 + (i as f64 + 0.5) * w],
            velocity: [0.0],
            density: 1.0,
            specific_energy: 2.5,
            mass: w,
            material: 0,
        });
    }
    for i in 0..n / 8 {
        let w = 4.0 / n as f64;
        p.push(InitialParticle {
            position: [(i as f64 + 0.5) * w],
            velocity: [0.0],
            density: 0.125,
            specific_energy: 2.0,
            mass: 0.125 * w,
            material: 0,
        });
    }
    p
}

/// Equal-density pressure jump (1 | 0.1) on [−0.5, 0.5].
fn pressure_jump(n: usize) -> Vec<InitialParticle<1>> {
    let w = 1.0 / n as f64;
    (0..n)
        .map(|i| {
            let x = -0.5 + (i as f64 + 0.5) * w;
            let p = if x < 0.0 { 1.0 } else { 0.1 };
            InitialParticle {
                position: [x],
                velocity: [0.0],
                density: 1.0,
                specific_energy: p / 0.4,
                mass: w,
                material: 0,
            }
        })
        .collect()
}

/// A 1D TNT slab (symmetry plane at 0) followed by water.
fn slab_in_water(n_he: usize) -> Vec<InitialParticle<1>> {
    let dx = 0.01 / n_he as f64;
    let mut p = Vec::new();
    for i in 0..n_he {
        p.push(InitialParticle {
            position: [(i as f64 + 0.5) * dx],
            velocity: [0.0],
            density: 1630.0,
            specific_energy: 4.29e6,
            mass: 1630.0 * dx,
            material: 0,
        });
    }
    for i in 0..2 * n_he {
        p.push(InitialParticle {
            position: [0.01 + (i as f64 + 0.5) * dx],
            velocity: [0.0],
            density: 1000.0,
            specific_energy: 0.0,
            mass: 1000.0 * dx,
            material: 1,
        });
    }
    p
}

/// Two cold streams of the gas on [−0.5, 0.5] meeting at 0 with velocities ±`speed`.
fn colliding_streams(n: usize, speed: f64) -> Vec<InitialParticle<1>> {
    let w = 1.0 / n as f64;
    (0..n)
        .map(|i| {
            let x = -0.5 + (i as f64 + 0.5) * w;
            InitialParticle {
                position: [x],
                velocity: [if x < 0.0 { speed } else { -speed }],
                density: 1.0,
                specific_energy: 1e-6,
                mass: w,
                material: 0,
            }
        })
        .collect()
}

fn run<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(sim: &mut Simulation<D, G, S>, steps: usize) {
    for _ in 0..steps {
        let dt = sim.evaluate().expect("healthy run");
        sim.advance(dt, None);
    }
    sim.evaluate().expect("healthy run");
}

fn walls() -> Vec<Boundary<1>> {
    vec![Boundary::Symmetry(SymmetryPlane::new([-0.5], [1.0])), Boundary::Symmetry(SymmetryPlane::new([0.5], [-1.0]))]
}

/// The ideal gas on [−0.5, 0.5] between two symmetry walls, planar cubic spline.
fn gas_tube(
    scheme: SchemeConfig,
    particles: &[InitialParticle<1>],
) -> Simulation<1, Planar<1, CubicSpline>, SortedSweep> {
    Simulation::new(
        Planar::new(CubicSpline),
        SortedSweep::default(),
        scheme,
        vec![gas()],
        None,
        walls(),
        None,
        ParticleState::new(particles),
        true,
    )
}

/// A 3D ideal-gas block of n³ particles in the box [0, 1]³ (symmetry planes on its six
/// faces, so ghosts) with a Gaussian pressure bump, on the cell list. The particles are
/// listed out of lattice order (a stride through the lattice), so the first Morton
/// reorder moves them all; the bump's blast makes the lists be rebuilt every few steps.
fn gas_block_3d(n: usize, scheme: SchemeConfig) -> Simulation<3, Planar<3, CubicSpline>, CellList<3>> {
    let dx = 1.0 / n as f64;
    let total = n * n * n;
    let stride = 7919; // a prime: the stride visits every lattice site once
    assert!(!total.is_multiple_of(stride));
    let particles: Vec<InitialParticle<3>> = (0..total)
        .map(|m| {
            let q = m * stride % total;
            let c = [q % n, q / n % n, q / (n * n)].map(|i| (i as f64 + 0.5) * dx);
            let r2 = (c[0] - 0.3).powi(2) + (c[1] - 0.5).powi(2) + (c[2] - 0.5).powi(2);
            let p = 1.0 + 20.0 * (-r2 / 0.01).exp();
            InitialParticle {
                position: c,
                velocity: [0.0; 3],
                density: 1.0,
                specific_energy: p / 0.4,
                mass: dx * dx * dx,
                material: 0,
            }
        })
        .collect();
    gas_block_3d_from(ParticleState::new(&particles), scheme, true)
}

/// The simulation of `gas_block_3d` from `state` (`fresh`: at t = 0; else a restored one).
fn gas_block_3d_from(
    state: ParticleState<3>,
    scheme: SchemeConfig,
    fresh: bool,
) -> Simulation<3, Planar<3, CubicSpline>, CellList<3>> {
    Simulation::new(
        Planar::new(CubicSpline),
        CellList::default(),
        scheme,
        vec![gas()],
        None,
        box_faces(),
        None,
        state,
        fresh,
    )
}

/// Symmetry planes on the six faces of the unit cube.
fn box_faces() -> Vec<Boundary<3>> {
    let mut faces = Vec::new();
    for k in 0..3 {
        let mut normal = [0.0; 3];
        normal[k] = 1.0;
        faces.push(Boundary::Symmetry(SymmetryPlane::new([0.0; 3], normal)));
        normal[k] = -1.0;
        faces.push(Boundary::Symmetry(SymmetryPlane::new([1.0; 3], normal)));
    }
    faces
}

/// The ideal gas in spherical geometry, mirrored at the centre r = 0.
fn gas_sphere(scheme: SchemeConfig, particles: &[InitialParticle<1>]) -> Simulation<1, Spherical, SortedSweep> {
    Simulation::new(
        Spherical,
        SortedSweep::default(),
        scheme,
        vec![gas()],
        None,
        vec![Boundary::Symmetry(SymmetryPlane::new([0.0], [1.0]))],
        None,
        ParticleState::new(particles),
        true,
    )
}

/// Contract: after a few warm-up steps, a time step allocates nothing — a pressure jump
/// with continuity density, Sod with summation density and conduction, a detonating
/// slab in water, and a spherical charge. Measure: the counting global allocator, on a
/// one-thread pool (with more threads, rayon's work-stealing machinery — crossbeam's
/// epoch garbage bags, 2304 bytes — allocates now and then on its own; that is not the
/// time step's code). Tolerance: zero.
#[test]
fn a_time_step_allocates_nothing() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    counting_pool().install(|| {
        let mut cases: Vec<Box<dyn FnMut() -> usize>> = Vec::new();
        let mut s1 = gas_tube(SchemeConfig::default(), &pressure_jump(800));
        cases.push(Box::new(move || count(&mut s1).0));
        let scheme = SchemeConfig {
            density: DensityMethod::Summation,
            conduction: Some(PriceConductivity { alpha_u: 1.0 }),
            h_factor: 2.0,
            ..Default::default()
        };
        let mut s2 = gas_tube(scheme, &sod(512));
        cases.push(Box::new(move || count(&mut s2).0));
        let det = Detonation::Real {
            initiation: vec![Initiation::Plane { point: [0.0], normal: [1.0] }],
            rule: BurnRule::Ramp { width: 1.5 },
        };
        let mut s3 = Simulation::new(
            Planar::new(CubicSpline),
            SortedSweep::default(),
            SchemeConfig::default(),
            vec![tnt(), water()],
            Some(det.clone()),
            vec![Boundary::Symmetry(SymmetryPlane::new([0.0], [1.0]))],
            None,
            ParticleState::new(&slab_in_water(200)),
            true,
        );
        cases.push(Box::new(move || count(&mut s3).0));
        let mut sphere = slab_in_water(100);
        for p in &mut sphere {
            p.mass *= 4.0 * std::f64::consts::PI * p.position[0] * p.position[0];
        }
        let mut s4 = Simulation::new(
            Spherical,
            SortedSweep::default(),
            SchemeConfig::default(),
            vec![tnt(), water()],
            Some(Detonation::Real {
                initiation: vec![Initiation::Point { position: [0.0] }],
                rule: BurnRule::Ramp { width: 1.5 },
            }),
            vec![Boundary::Symmetry(SymmetryPlane::new([0.0], [1.0]))],
            None,
            ParticleState::new(&sphere),
            true,
        );
        cases.push(Box::new(move || count(&mut s4).0));
        for (k, c) in cases.iter_mut().enumerate() {
            assert_eq!(c(), 0, "case {k}: allocations during 50 steps");
        }
    });
}

/// Contract: a 3D step allocates nothing either, whether it keeps the neighbour lists
/// or rebuilds them after reordering the particles along the Morton curve (both happen
/// during the counted steps; the test checks it), with continuity and with summation
/// density. Measure and tolerance as above.
#[test]
fn a_3d_time_step_allocates_nothing_when_it_keeps_or_rebuilds_the_lists() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    counting_pool().install(|| {
        let summation = SchemeConfig { density: DensityMethod::Summation, ..Default::default() };
        for (name, scheme) in [("continuity", SchemeConfig::default()), ("summation", summation)] {
            let mut sim = gas_block_3d(12, scheme);
            // The blast first thickens the layers of ghosts, which grows the buffers.
            run(&mut sim, 80);
            let dt = sim.stable_time_step();
            sim.advance(dt, None);
            let (builds, order) = (sim.neighbour_list_builds(), sim.state.id.clone());
            ALLOCATIONS.store(0, Ordering::SeqCst);
            COUNTING.store(true, Ordering::SeqCst);
            for _ in 0..30 {
                let dt = sim.evaluate().unwrap();
                let _ = sim.interpolate(&[0.5, 0.5, 0.5], undex_core::Field::Pressure);
                sim.advance(dt, None);
            }
            COUNTING.store(false, Ordering::SeqCst);
            let rebuilt = sim.neighbour_list_builds() - builds;
            assert!((1..30).contains(&rebuilt), "{name}: {rebuilt} rebuilds in 30 steps");
            assert_ne!(sim.state.id, order, "{name}: the rebuilds reorder the particles");
            assert_eq!(ALLOCATIONS.load(Ordering::SeqCst), 0, "{name}: allocations during 30 steps");
        }
    });
}

/// Contract: a step in which particles cross, so that the engine re-sorts them along x
/// (1D runs keep them sorted), allocates nothing either. Two cold streams without
/// viscosity pass through each other (34 of the 50 counted steps re-sort); summation
/// density doubles in the overlap, so h halves and the neighbour counts, hence the
/// lists, do not grow. The test checks that the particle order changed during the
/// counted steps, so it cannot pass without a re-sort. Measure and tolerance as above
/// (with copies of the arrays at each re-sort: 408 allocations).
#[test]
fn a_time_step_that_re_sorts_allocates_nothing() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    counting_pool().install(|| {
        let scheme = SchemeConfig {
            density: DensityMethod::Summation,
            viscosity: MonaghanViscosity { alpha: 0.0, beta: 0.0, ..Default::default() },
            ..Default::default()
        };
        let mut sim = gas_tube(scheme, &colliding_streams(400, 1.0));
        let (allocations, resorted) = count(&mut sim);
        assert!(resorted, "the particles must cross during the counted steps");
        assert_eq!(allocations, 0, "allocations during 50 steps that re-sort");
    });
}

/// A one-thread pool whose thread is enrolled in the count (see above). The thread
/// leaves the count before it exits: a pool is dropped without joining its thread, and
/// the exiting thread's own clean-up (crossbeam-epoch pushes its garbage bag, an
/// allocation) could otherwise fall into the next test's counted steps.
fn counting_pool() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .start_handler(|_| ENROLLED.with(|e| e.set(true)))
        .exit_handler(|_| ENROLLED.with(|e| e.set(false)))
        .build()
        .unwrap()
}

/// Allocations during 50 steps after 21 of warm-up, and whether the particle order
/// changed (a re-sort) during them.
fn count<G: Geometry<1>>(sim: &mut Simulation<1, G, SortedSweep>) -> (usize, bool) {
    run(sim, 20);
    let dt = sim.stable_time_step();
    sim.advance(dt, None);
    let order_before = sim.state.id.clone();
    ALLOCATIONS.store(0, Ordering::SeqCst);
    COUNTING.store(true, Ordering::SeqCst);
    for _ in 0..50 {
        let dt = sim.evaluate().unwrap();
        let _ = sim.interpolate(&[0.1], undex_core::Field::Pressure);
        sim.advance(dt, None);
    }
    COUNTING.store(false, Ordering::SeqCst);
    (ALLOCATIONS.load(Ordering::SeqCst), sim.state.id != order_before)
}

/// Contract: the same input gives bitwise-identical states on 1 and 2 threads, for a
/// run large enough that the loops really split (40 500 particles, above
/// `PARALLEL_THRESHOLD`). Tolerance: none (bits).
#[test]
fn one_and_two_threads_give_identical_bits() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let one_d = |threads: usize| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            let mut s = gas_tube(SchemeConfig::default(), &sod(36_000));
            run(&mut s, 30);
            (s.state.position.clone(), s.state.half.clone(), s.current().to_vec())
        })
    };
    assert_eq!(one_d(1), one_d(2), "1D Sod, 40 500 particles");
}

/// Contract: the same for a 1D run below `PARALLEL_THRESHOLD`, whose pairwise loop runs
/// in blocks chosen by the pair work (`rates::PairBlocks`): a hot gas on the left third
/// of the tube drives a shock into gas at rest without pressure on the right, whose
/// pairs are skipped, so the blocks are far from equal counts and move as the shock
/// runs. Stepped with `advance_to`, which keeps the second worker awake
/// (`threads::KeepAwake`). Tolerance: none (bits).
#[test]
fn one_and_two_threads_give_identical_bits_in_a_small_1d_run_partly_at_rest() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let n = 3000;
    let particles: Vec<InitialParticle<1>> = (0..n)
        .map(|i| {
            let w = 1.0 / n as f64;
            InitialParticle {
                position: [-0.5 + (i as f64 + 0.5) * w],
                velocity: [0.0],
                density: 1.0,
                specific_energy: if i < n / 3 { 2.5 } else { 0.0 },
                mass: w,
                material: 0,
            }
        })
        .collect();
    let one_d = |threads: usize| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            let mut s = gas_tube(SchemeConfig::default(), &particles);
            let steps = s.advance_to(0.05).expect("healthy run");
            assert!(steps > 100, "{steps} steps");
            s.evaluate().expect("healthy run");
            (s.state.position.clone(), s.state.half.clone(), s.current().to_vec(), s.rates().to_vec())
        })
    };
    let (one, two) = (one_d(1), one_d(2));
    // The shock has not reached the far end: part of the gas is still at rest.
    assert!(one.2.iter().any(|f| f.pressure == 0.0) && one.2.iter().any(|f| f.pressure > 0.0));
    assert!(one == two, "1D tube partly at rest, {n} particles");
}

/// Contract: the same in 3D, where the pair loop runs in fixed blocks of particles, the
/// lists are kept between rebuilds and each rebuild reorders the particles: 18³ = 5832
/// particles (two blocks), 30 steps with several rebuilds. Tolerance: none (bits).
#[test]
fn one_and_two_threads_give_identical_bits_in_3d() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let three_d = |threads: usize| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            let mut s = gas_block_3d(18, SchemeConfig::default());
            run(&mut s, 30);
            let builds = s.neighbour_list_builds();
            assert!((3..31).contains(&builds), "{builds} list builds in 31 evaluations");
            (
                s.state.id.clone(),
                s.state.position.clone(),
                s.state.half.clone(),
                s.current().to_vec(),
                s.rates().to_vec(),
            )
        })
    };
    assert_eq!(three_d(1), three_d(2), "3D block, 5832 particles");
}

/// Contract: a 3D run restored from its persistent state and the anchor of its neighbour
/// lists (`Simulation::neighbour_anchor`, what a checkpoint keeps) continues bit for bit
/// as the run that was not interrupted, while the lists are kept and across later
/// rebuilds; the state alone does not (its first evaluation rebuilds the lists, so sums
/// run in another order). The stop is at a step where the lists are kept, built at an
/// earlier step. Tolerance: none (bits).
#[test]
fn a_3d_run_restored_with_its_neighbour_anchor_continues_bit_for_bit() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let summation = SchemeConfig { density: DensityMethod::Summation, ..Default::default() };
    for (name, scheme) in [("continuity", SchemeConfig::default()), ("summation", summation)] {
        let mut whole = gas_block_3d(12, scheme.clone());
        // Up to a step whose evaluation kept the lists of an earlier one.
        let mut steps = 0;
        loop {
            let builds = whole.neighbour_list_builds();
            let dt = whole.evaluate().unwrap();
            steps += 1;
            let kept = whole.neighbour_list_builds() == builds;
            whole.advance(dt, None);
            if kept && steps > 5 {
                break;
            }
            assert!(steps < 100, "{name}: the lists are never kept");
        }
        let (x, h) = whole.neighbour_anchor().expect("3D lists were built");
        let (x, h) = (x.to_vec(), h.to_vec());
        assert_ne!(x, whole.state.position, "{name}: the lists were built at an earlier step");
        let mut restored = gas_block_3d_from(whole.state.clone(), scheme.clone(), false);
        restored.restore_neighbour_anchor(&x, &h).unwrap();
        let mut plain = gas_block_3d_from(whole.state.clone(), scheme.clone(), false);
        let builds = whole.neighbour_list_builds();
        run(&mut whole, 30);
        run(&mut restored, 30);
        run(&mut plain, 30);
        assert!(whole.neighbour_list_builds() - builds >= 2, "{name}: rebuilds after the restart");
        let bits = |s: &Simulation<3, _, _>| {
            (s.state.id.clone(), s.state.position.clone(), s.state.half.clone(), s.current().to_vec())
        };
        assert!(bits(&restored) == bits(&whole), "{name}: the restored run differs");
        assert!(bits(&plain) != bits(&whole), "{name}: without the anchor the bits should differ");
    }
    // Refused: in 1D, with the wrong length, after the first evaluation.
    let mut tube = gas_tube(SchemeConfig::default(), &sod(80));
    assert!(tube.restore_neighbour_anchor(&[[0.0]; 90], &[0.01; 90]).is_err());
    let mut block = gas_block_3d(4, SchemeConfig::default());
    let n = block.state.len();
    assert!(block.restore_neighbour_anchor(&[[0.5; 3]; 3], &[0.1; 3]).is_err());
    assert!(block.restore_neighbour_anchor(&vec![[0.5; 3]; n], &vec![0.0; n]).is_err());
    block.evaluate().unwrap();
    let (x, h) = block.neighbour_anchor().map(|(x, h)| (x.to_vec(), h.to_vec())).unwrap();
    assert!(block.restore_neighbour_anchor(&x, &h).is_err());
}

/// Reference: exact conservation laws of the pair-symmetric SPH equations (seed).
/// A free 1D gas blob (no boundary) with a pressure bump: total mass exact, total
/// momentum zero to round-off (1e-12 of Σ m|v|), total energy within 1e-5 after 400
/// steps (the leapfrog's truncation; it shrinks with the time step).
#[test]
fn free_gas_conserves_mass_momentum_and_energy() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let n = 800;
    let dx = 1.0 / n as f64;
    let p: Vec<_> = (0..n)
        .map(|i| {
            let x = (i as f64 + 0.5) * dx;
            let pr = 1.0 + 2.0 * (-(x - 0.4f64).powi(2) / 0.005).exp();
            InitialParticle {
                position: [x],
                velocity: [0.0],
                density: 1.0,
                specific_energy: pr / 0.4,
                mass: dx,
                material: 0,
            }
        })
        .collect();
    let mut s = Simulation::new(
        Planar::new(CubicSpline),
        SortedSweep::default(),
        SchemeConfig::default(),
        vec![gas()],
        None,
        Vec::new(),
        None,
        ParticleState::new(&p),
        true,
    );
    s.evaluate().unwrap();
    let t0 = s.totals();
    run(&mut s, 400);
    let t1 = s.totals();
    assert_eq!(t0.mass, t1.mass);
    let scale: f64 = s.current().iter().zip(&s.state.mass).map(|(f, m)| m * f.velocity[0].abs()).sum();
    assert!(scale > 1e-3, "the blob must be moving: Σ m|v| = {scale}");
    assert!(t1.momentum[0].abs() < 1e-12 * scale, "momentum {} vs scale {scale}", t1.momentum[0]);
    let de = (t1.total_energy() - t0.total_energy()) / t0.total_energy();
    assert!(de.abs() < 1e-5, "relative energy change {de}");
}

/// Σ m (v·Dv/Dt + Du/Dt), the rate of change of total energy from the last evaluation,
/// and its scale Σ m (|v·Dv/Dt| + |Du/Dt|).
fn work_plus_heat(s: &Simulation<1, Spherical, SortedSweep>) -> (f64, f64) {
    let (mut sum, mut scale) = (0.0, 0.0);
    for ((f, r), m) in s.current().iter().zip(s.rates()).zip(&s.state.mass) {
        let (work, heat) = (m * f.velocity[0] * r.acceleration[0], m * r.specific_energy);
        sum += work + heat;
        scale += work.abs() + heat.abs();
    }
    (sum, scale)
}

/// Reference: the spherical equations give back as heat exactly the work of their
/// forces (geometry::spherical (S6)), so d/dt Σ m (u + v²/2) = Σ m (v·Dv/Dt + Du/Dt) = 0
/// in the semi-discrete equations. Measure: that sum on a rough state — shells of
/// uneven spacing with irregular velocities and pressures, compressing and expanding
/// pairs (artificial viscosity on), mirror particles at the centre — for both
/// formulations, with and without artificial conduction, with the viscosity or the
/// pairwise Riemann solver (`viscosity::riemann`), on every pair or on the pairs of one
/// of two materials (`SchemeConfig::riemann_materials`). Tolerance: 1e-12 of
/// Σ m (|v·Dv/Dt| + |Du/Dt|) (round-off). The earlier source-term form (−2pv/(ρr) per
/// particle) missed it by 6.5e-3 of that scale on this state (seed form).
#[test]
fn spherical_heating_equals_the_work_of_the_forces() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let n = 120;
    let dr = 1.0 / n as f64;
    let particles: Vec<InitialParticle<1>> = (0..n)
        .map(|i| {
            let s = i as f64;
            let r = (s + 0.5 + 0.2 * (1.7 * s).sin()) * dr;
            InitialParticle {
                position: [r],
                velocity: [0.3 * (2.3 * s).sin() + 0.5 * r],
                density: 1.0 + 0.2 * (0.9 * s).cos(),
                specific_energy: 2.0 + (1.3 * s).sin(),
                mass: 4.0 * std::f64::consts::PI * r * r * dr,
                material: 0,
            }
        })
        .collect();
    let conduction = PriceConductivity { alpha_u: 1.0 };
    // The pairwise Riemann solver in the place of the viscosity (its defaults, and first
    // order) too: its pair term enters where Π_ij does.
    let solvers = [
        None,
        Some(RiemannSolver::default()),
        Some(RiemannSolver { limiter: Limiter::FirstOrder, ..RiemannSolver::default() }),
    ];
    for formulation in [Formulation::Standard, Formulation::DensityWeighted] {
        for (conduction, riemann) in [None, Some(conduction)].into_iter().flat_map(|c| solvers.map(|r| (c, r))) {
            let scheme = SchemeConfig { formulation, conduction, riemann, ..SchemeConfig::default() };
            let mut s = gas_sphere(scheme, &particles);
            s.evaluate().unwrap();
            let (sum, scale) = work_plus_heat(&s);
            assert!(scale > 0.0);
            assert!(
                sum.abs() < 1e-12 * scale,
                "{formulation:?}, conduction {}, riemann {riemann:?}: {sum:e} of {scale:e}",
                conduction.is_some()
            );
        }
    }
    // The solver on the outer of two materials only (`SchemeConfig::riemann_materials`):
    // viscosity pairs inside, solver pairs across the contact and outside.
    let mut two = particles.clone();
    for p in &mut two[n / 2..] {
        p.material = 1;
    }
    let riemann = Some(RiemannSolver::default());
    for formulation in [Formulation::Standard, Formulation::DensityWeighted] {
        let scheme =
            SchemeConfig { formulation, riemann, riemann_materials: vec![false, true], ..SchemeConfig::default() };
        let mut s = Simulation::new(
            Spherical,
            SortedSweep::default(),
            scheme,
            vec![gas(), Material { name: "outer gas".into(), ..gas() }],
            None,
            vec![Boundary::Symmetry(SymmetryPlane::new([0.0], [1.0]))],
            None,
            ParticleState::new(&two),
            true,
        );
        s.evaluate().unwrap();
        let (sum, scale) = work_plus_heat(&s);
        assert!(sum.abs() < 1e-12 * scale, "{formulation:?}, solver on one material: {sum:e} of {scale:e}");
    }
}

/// Reference: a homologous expansion v = αr at uniform p and ρ has ∇·v = 3α, so
/// Du/Dt = −3α p/ρ exactly. Measure: the energy rate of every shell of a uniform lattice
/// with mirror particles at the centre (expanding pairs: no artificial viscosity), both
/// formulations. Tolerance: 1.5 % away from the outer edge, the innermost shells
/// included (the residual is the cubic spline's lattice sum at h = 1.5 Δr, 80/81;
/// without the pairs' hoop work the rate is a third of the exact one).
#[test]
fn spherical_homologous_expansion_has_the_exact_energy_rate() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (n, alpha, rho, u) = (80, 2.0, 1.0, 2.5);
    let dr = 1.0 / n as f64;
    let particles: Vec<InitialParticle<1>> = (0..n)
        .map(|i| {
            let r = (i as f64 + 0.5) * dr;
            InitialParticle {
                position: [r],
                velocity: [alpha * r],
                density: rho,
                specific_energy: u,
                mass: 4.0 * std::f64::consts::PI * r * r * rho * dr,
                material: 0,
            }
        })
        .collect();
    let exact = -3.0 * alpha * 0.4 * u; // −3α p/ρ, p/ρ = (γ − 1) u
    for formulation in [Formulation::Standard, Formulation::DensityWeighted] {
        let scheme = SchemeConfig { formulation, ..SchemeConfig::default() };
        let mut s = gas_sphere(scheme, &particles);
        s.evaluate().unwrap();
        for (i, r) in s.rates().iter().enumerate().take(n - 5) {
            let e = (r.specific_energy - exact) / exact;
            assert!(
                e.abs() < 1.5e-2,
                "{formulation:?}, shell {i}: Du/Dt = {} vs {exact} ({e:+.3e})",
                r.specific_energy
            );
        }
    }
}

/// Definition of the mirror-symmetric problem: a particle that drifts through a
/// symmetry plane is exchanged for its image, which drifts in. Measure: after one step
/// of 0.1 s, a gas column moving at v = (−1, 0.3) m/s towards the plane x = 0 from
/// x = 0.05 m is back on the inner side at x = 0.05 m with v_x = +1 (without viscosity
/// and at p ≈ 0 the kick is negligible), its y motion unchanged.
#[test]
fn a_particle_crossing_a_symmetry_plane_is_replaced_by_its_mirror_image() {
    let mut particles = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            particles.push(InitialParticle {
                position: [0.05 + 0.1 * i as f64, 0.05 + 0.1 * j as f64],
                velocity: [-1.0, 0.3],
                density: 1.0,
                specific_energy: 1e-6,
                mass: 0.01,
                material: 0,
            });
        }
    }
    let mut sim = Simulation::new(
        Planar::<2, _>::new(CubicSpline),
        undex_core::neighbours::CellList::<2>::default(),
        // no viscosity and a near-zero pressure: the particles coast, so the step shows
        // the kinematics of the plane alone
        SchemeConfig {
            viscosity: MonaghanViscosity { alpha: 0.0, beta: 0.0, eta_factor: 0.1 },
            ..SchemeConfig::default()
        },
        vec![gas()],
        None,
        vec![Boundary::Symmetry(SymmetryPlane::new([0.0, 0.0], [1.0, 0.0]))],
        None,
        ParticleState::new(&particles),
        true,
    );
    sim.evaluate().unwrap();
    sim.advance(0.1, None);
    for (i, x) in sim.state.position.iter().enumerate() {
        assert!(x[0] > 0.0, "particle {i} at x = {} m is beyond the plane", x[0]);
    }
    let first = sim.state.id.iter().position(|&id| id == 0).unwrap();
    let (x, v) = (sim.state.position[first], sim.state.half[first].velocity);
    assert!((x[0] - 0.05).abs() < 1e-3 && (v[0] - 1.0).abs() < 1e-2, "x = {x:?}, v = {v:?}");
    assert!((x[1] - 0.08).abs() < 1e-3 && (v[1] - 0.3).abs() < 1e-2, "x = {x:?}, v = {v:?}");
}
