//! Advancing a simulation towards a time: the steps any front end (the command line now,
//! a Python API or a distributed driver later) takes to land on its output times.
//!
//! The rule itself is `clock::step_towards` (land exactly on the target, no last sliver
//! step); these methods apply it to the simulation's clock and its stable step, so that
//! no driver copies it.

use crate::clock;
use crate::diagnostics::Failure;
use crate::engine::Simulation;
use crate::geometry::Geometry;
use crate::neighbours::NeighbourSearch;

impl<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>> Simulation<D, G, S> {
    /// Take one step towards `target` \[s\], later than the current time, and return the
    /// step taken \[s\]: the stable step of the last `evaluate`, or the rest of the way
    /// (the clock then reads `target` exactly), or half of it where the stable step
    /// covers more than half (`clock::step_towards`). A driver that does something at
    /// every step (gauges, outputs) calls `evaluate`, does it, then this.
    pub fn step_towards(&mut self, target: f64) -> f64 {
        assert!(self.evaluated, "evaluate() must precede step_towards()");
        let clock::Step { dt, land_on } = clock::step_towards(self.time(), target, self.stable_dt);
        self.advance(dt, land_on);
        dt
    }

    /// Step until the clock reads `target` \[s\] exactly, and return the number of steps
    /// taken (none when the clock is already there or past it). On a failure the state
    /// is the one whose evaluation failed.
    pub fn advance_to(&mut self, target: f64) -> Result<u64, Failure> {
        let mut steps = 0;
        let _awake = crate::threads::KeepAwake::new();
        while self.time() < target {
            self.evaluate()?;
            self.step_towards(target);
            steps += 1;
        }
        Ok(steps)
    }
}

#[cfg(test)]
mod tests {
    use crate::boundary::{Boundary, SymmetryPlane};
    use crate::clock;
    use crate::engine::{SchemeConfig, Simulation};
    use crate::eos::{Eos, IdealGas};
    use crate::geometry::Planar;
    use crate::kernel::CubicSpline;
    use crate::material::Material;
    use crate::neighbours::SortedSweep;
    use crate::particles::{InitialParticle, ParticleState};

    /// A Sod-like ideal-gas tube on [−0.5, 0.5] between two walls: its stable step changes
    /// from step to step.
    fn tube() -> Simulation<1, Planar<1, CubicSpline>, SortedSweep> {
        let n = 200;
        let particles: Vec<InitialParticle<1>> = (0..n)
            .map(|i| {
                let w = 1.0 / n as f64;
                let left = i < n / 2;
                let density = if left { 1.0 } else { 0.125 };
                InitialParticle {
                    position: [-0.5 + (i as f64 + 0.5) * w],
                    velocity: [0.0],
                    density,
                    specific_energy: if left { 2.5 } else { 2.0 },
                    mass: density * w,
                    material: 0,
                }
            })
            .collect();
        let gas = Material { name: "gas".into(), eos: Eos::IdealGas(IdealGas::new(1.4).unwrap()), explosive: None };
        let walls = vec![
            Boundary::Symmetry(SymmetryPlane::new([-0.5], [1.0])),
            Boundary::Symmetry(SymmetryPlane::new([0.5], [-1.0])),
        ];
        Simulation::new(
            Planar::new(CubicSpline),
            SortedSweep::default(),
            SchemeConfig::default(),
            vec![gas],
            None,
            walls,
            None,
            ParticleState::new(&particles),
            true,
        )
    }

    /// Contract: each step towards a target is the one `clock::step_towards` documents
    /// for the clock and the stable step at that time, and the clock lands on the target
    /// bit for bit. Reference: the clock rule. The target, 2.1 stable steps ahead, is
    /// where taking the stable step until the last would leave a sliver of 0.1: the rule
    /// takes a full step and two halves of the rest instead, so no step is below 0.4 of
    /// the first (measured: 1, 0.55 and 0.55 of it). Tolerance: none (bits); the bound
    /// 0.4 leaves room for the stable step's change over the three steps.
    #[test]
    fn steps_towards_a_target_land_on_it_without_a_sliver() {
        let mut sim = tube();
        // Past the start, where the stable step still changes fast as the waves form.
        for _ in 0..20 {
            let dt = sim.evaluate().unwrap();
            sim.advance(dt, None);
        }
        let first = sim.evaluate().unwrap();
        let target = sim.time() + 2.1 * first;
        let mut taken = Vec::new();
        while sim.time() < target {
            let (now, stable) = (sim.time(), sim.evaluate().unwrap());
            let expected = clock::step_towards(now, target, stable);
            let dt = sim.step_towards(target);
            assert_eq!(dt.to_bits(), expected.dt.to_bits(), "step {} from t = {now}", taken.len());
            taken.push(dt);
        }
        assert_eq!(sim.time().to_bits(), target.to_bits(), "the clock lands on the target");
        assert_eq!(taken.len(), 3, "{taken:?}");
        assert!(taken.iter().all(|&dt| dt >= 0.4 * first), "a sliver step: {taken:?} (first stable {first})");
    }

    /// Contract: `advance_to` takes the same steps as `step_towards` driven by hand and
    /// ends on the target exactly; a target already reached takes none. Reference: the
    /// hand-driven run. Tolerance: none (bits).
    #[test]
    fn advance_to_lands_on_the_target_like_steps_taken_by_hand() {
        let (mut by_hand, mut at_once) = (tube(), tube());
        let target = 7.3 * by_hand.evaluate().unwrap();
        let mut steps = 0;
        while by_hand.time() < target {
            by_hand.evaluate().unwrap();
            by_hand.step_towards(target);
            steps += 1;
        }
        assert_eq!(at_once.advance_to(target).unwrap(), steps);
        assert_eq!(at_once.time().to_bits(), target.to_bits());
        let bits = |s: &Simulation<1, _, _>| s.state.position.iter().map(|x| x[0].to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&at_once), bits(&by_hand));
        assert_eq!(at_once.advance_to(target).unwrap(), 0, "already there");
    }
}
