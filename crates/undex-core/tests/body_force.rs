//! The uniform body force (`Simulation::set_body_acceleration`, gravity), tested against
//! its definition: Dv/Dt = (pair sums) + g.
//! * the rates of a 2D block with and without g differ by exactly g for every particle
//!   (the pair sums are untouched), and a zero g changes no bit;
//! * a free block (no boundary) falls as a rigid body: the pair forces of the planar
//!   geometry are equal and opposite, so Σ m v = M g t to round-off and the centre of mass
//!   moves by ½ g t² (exact for the leapfrog under a constant force).

use undex_core::eos::{Eos, WaterPolynomial};
use undex_core::geometry::Planar;
use undex_core::kernel::CubicSpline;
use undex_core::material::Material;
use undex_core::neighbours::CellList;
use undex_core::particles::{InitialParticle, ParticleState};
use undex_core::{SchemeConfig, Simulation};

type Block = Simulation<2, Planar<2, CubicSpline>, CellList<2>>;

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

/// A 12 × 12 block of water at rest, 1 mm spacing, with a small density bump so that the
/// pair sums are not zero.
fn block() -> Block {
    let (n, dx) = (12, 1e-3);
    let particles: Vec<InitialParticle<2>> = (0..n * n)
        .map(|q| {
            let c = [(q % n) as f64 + 0.5, (q / n) as f64 + 0.5].map(|i| i * dx);
            let r2 = (c[0] - 6e-3).powi(2) + (c[1] - 6e-3).powi(2);
            let density = 1000.0 * (1.0 + 1e-3 * (-r2 / 4e-6).exp());
            InitialParticle {
                position: c,
                velocity: [0.0; 2],
                density,
                specific_energy: 0.0,
                mass: 1000.0 * dx * dx,
                material: 0,
            }
        })
        .collect();
    Simulation::new(
        Planar::new(CubicSpline),
        CellList::default(),
        SchemeConfig::default(),
        vec![water()],
        None,
        Vec::new(),
        None,
        ParticleState::new(&particles),
        true,
    )
}

const G: [f64; 2] = [0.0, -9.80665];

#[test]
fn the_body_acceleration_is_added_to_every_particle_and_nothing_else_changes() {
    let (mut plain, mut zero, mut heavy) = (block(), block(), block());
    zero.set_body_acceleration([0.0; 2]);
    heavy.set_body_acceleration(G);
    for s in [&mut plain, &mut zero, &mut heavy] {
        s.evaluate().unwrap();
    }
    let largest =
        plain.rates().iter().map(|r| r.acceleration[0].abs().max(r.acceleration[1].abs())).fold(0.0, f64::max);
    assert!(largest > 1.0, "the bump must give pair forces: {largest} m/s²");
    for ((p, z), h) in plain.rates().iter().zip(zero.rates()).zip(heavy.rates()) {
        assert_eq!(p.acceleration, z.acceleration);
        assert_eq!((p.density, p.specific_energy), (h.density, h.specific_energy));
        for ((hk, pk), gk) in h.acceleration.iter().zip(p.acceleration).zip(G) {
            // round-off of one addition to a pair sum
            assert!((hk - pk - gk).abs() <= 1e-15 * (pk.abs() + 10.0));
        }
    }
}

#[test]
fn a_free_block_falls_with_the_body_acceleration() {
    let mut s = block();
    s.set_body_acceleration(G);
    let com = |s: &Block| {
        let m: f64 = s.state.mass.iter().sum();
        s.state.position.iter().zip(&s.state.mass).map(|(x, mi)| x[1] * mi).sum::<f64>() / m
    };
    let z0 = com(&s);
    for _ in 0..200 {
        let dt = s.evaluate().unwrap();
        s.advance(dt, None);
    }
    s.evaluate().unwrap();
    let t = s.time();
    let m: f64 = s.state.mass.iter().sum();
    let p: f64 = s.current().iter().zip(&s.state.mass).map(|(f, mi)| f.velocity[1] * mi).sum();
    assert!(t > 0.0);
    assert!((p - m * G[1] * t).abs() < 1e-9 * (m * G[1] * t).abs(), "Σ m v_z = {p}, M g t = {}", m * G[1] * t);
    let dz = com(&s) - z0;
    let exact = 0.5 * G[1] * t * t;
    eprintln!(
        "t = {t} s, Σ m v_z / (M g t) − 1 = {:e}, Δz / (½ g t²) − 1 = {:e}",
        p / (m * G[1] * t) - 1.0,
        dz / exact - 1.0
    );
    // measured −6.6e-10 (the pair forces' round-off; Σ m v: −1e-13)
    assert!((dz - exact).abs() < 1e-6 * exact.abs(), "Δz = {dz}, ½ g t² = {exact}");
}
