//! Particle storage (structure of arrays).
//!
//! `ParticleState` is everything that persists between time steps, and so everything a
//! checkpoint must hold: positions at the full step, the leapfrog half-step values of
//! velocity, density and specific energy, the rates of the previous step (the leapfrog
//! predictor needs them), the burn state, and the clock. Everything else is derived at
//! each evaluation (`FullStep`, `Rates`).

/// Leapfrog half-step values: v, ρ, u at t − Δt/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfStep<const D: usize> {
    /// Velocity [m/s].
    pub velocity: [f64; D],
    /// Density [kg/m³].
    pub density: f64,
    /// Specific internal energy [J/kg].
    pub specific_energy: f64,
}

/// Time derivatives of one particle, and its own time-step limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rates<const D: usize> {
    /// Dρ/Dt [kg/(m³·s)].
    pub density: f64,
    /// Dv/Dt [m/s²].
    pub acceleration: [f64; D],
    /// Du/Dt [W/kg].
    pub specific_energy: f64,
    /// Largest stable step for this particle by the CFL rule [s].
    pub time_step: f64,
}

impl<const D: usize> Default for Rates<D> {
    fn default() -> Self {
        Rates { density: 0.0, acceleration: [0.0; D], specific_energy: 0.0, time_step: f64::INFINITY }
    }
}

/// Field values of one particle at the full step t (after the leapfrog predictor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FullStep<const D: usize> {
    /// Density [kg/m³].
    pub density: f64,
    /// Velocity [m/s].
    pub velocity: [f64; D],
    /// Specific internal energy [J/kg].
    pub specific_energy: f64,
    /// Smoothing length [m].
    pub smoothing_length: f64,
    /// Pressure (burn fraction × EOS pressure) [Pa].
    pub pressure: f64,
    /// Sound speed [m/s].
    pub sound_speed: f64,
}

impl<const D: usize> Default for HalfStep<D> {
    fn default() -> Self {
        HalfStep { velocity: [0.0; D], density: 0.0, specific_energy: 0.0 }
    }
}

impl<const D: usize> Default for FullStep<D> {
    fn default() -> Self {
        FullStep {
            density: 0.0,
            velocity: [0.0; D],
            specific_energy: 0.0,
            smoothing_length: 0.0,
            pressure: 0.0,
            sound_speed: 0.0,
        }
    }
}

/// One particle as a case creates it at t = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialParticle<const D: usize> {
    pub position: [f64; D],
    pub velocity: [f64; D],
    pub density: f64,
    pub specific_energy: f64,
    pub mass: f64,
    /// Index into the run's material list.
    pub material: u16,
}

/// The persistent state of all particles.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleState<const D: usize> {
    /// Identity of each particle: its index at creation (kept across reordering).
    pub id: Vec<u32>,
    /// Material index.
    pub material: Vec<u16>,
    /// Mass [kg] (per unit cross-section area in 1D planar runs, kg/m²; the whole shell
    /// in spherical runs).
    pub mass: Vec<f64>,
    /// Position at the full step [m].
    pub position: Vec<[f64; D]>,
    /// Leapfrog half-step values.
    pub half: Vec<HalfStep<D>>,
    /// Rates of the previous step (zero before the first).
    pub previous_rates: Vec<Rates<D>>,
    /// Burn fraction F ∈ [0, 1] (1 for inert materials).
    pub burn_fraction: Vec<f64>,
    /// Lighting time of explosive particles [s] (−∞ for inert materials).
    pub lighting_time: Vec<f64>,
    /// Smoothing length at t = 0 [m] (used by the constant-h law).
    pub initial_smoothing_length: Vec<f64>,
    /// Simulated time t [s].
    pub time: f64,
    /// Number of completed steps.
    pub step: u64,
    /// The previous step Δt_{n−1} [s] (0 before the first step: this makes the first
    /// kick a half kick, the seed's start-up).
    pub previous_dt: f64,
}

impl<const D: usize> ParticleState<D> {
    /// State at t = 0 from a list of particles. Burn fractions start at 1 and lighting
    /// times at −∞; the detonation model sets those of explosive particles.
    pub fn new(particles: &[InitialParticle<D>]) -> Self {
        let n = particles.len();
        ParticleState {
            id: (0..n as u32).collect(),
            material: particles.iter().map(|p| p.material).collect(),
            mass: particles.iter().map(|p| p.mass).collect(),
            position: particles.iter().map(|p| p.position).collect(),
            half: particles
                .iter()
                .map(|p| HalfStep { velocity: p.velocity, density: p.density, specific_energy: p.specific_energy })
                .collect(),
            previous_rates: vec![Rates { time_step: f64::INFINITY, ..Default::default() }; n],
            burn_fraction: vec![1.0; n],
            lighting_time: vec![f64::NEG_INFINITY; n],
            initial_smoothing_length: vec![0.0; n],
            time: 0.0,
            step: 0,
            previous_dt: 0.0,
        }
    }

    pub fn len(&self) -> usize {
        self.id.len()
    }

    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// Whether positions are sorted along the first axis.
    pub fn is_sorted_along_x(&self) -> bool {
        self.position.windows(2).all(|w| w[0][0] <= w[1][0])
    }

    /// Reorder all per-particle arrays so that new index k holds old particle perm[k].
    pub fn reorder(&mut self, perm: &[usize]) {
        fn apply<T: Copy>(v: &mut Vec<T>, perm: &[usize]) {
            let old = v.clone();
            for (k, &p) in perm.iter().enumerate() {
                v[k] = old[p];
            }
        }
        apply(&mut self.id, perm);
        apply(&mut self.material, perm);
        apply(&mut self.mass, perm);
        apply(&mut self.position, perm);
        apply(&mut self.half, perm);
        apply(&mut self.previous_rates, perm);
        apply(&mut self.burn_fraction, perm);
        apply(&mut self.lighting_time, perm);
        apply(&mut self.initial_smoothing_length, perm);
    }

    /// Sort along x (ties broken by id so the result is unique); returns the
    /// permutation applied (new index k holds old particle perm[k]).
    pub fn sort_along_x(&mut self) -> Vec<usize> {
        let mut perm: Vec<usize> = (0..self.len()).collect();
        perm.sort_by(|&a, &b| self.position[a][0].total_cmp(&self.position[b][0]).then(self.id[a].cmp(&self.id[b])));
        self.reorder(&perm);
        perm
    }
}
