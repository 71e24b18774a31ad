//! Checkpoints: the complete state of a run, from which `undex resume` continues and
//! produces the same output files, byte for byte, as the uninterrupted run.
//!
//! Content: the case as run (TOML text), the code version, the particle state
//! (positions, leapfrog half-step values, the previous step's rates and Δt, burn
//! fractions and lighting times, ids, masses, materials, clock) and the run record
//! (gauge histories, outputs written so far, initial conserved totals). There is no
//! random number generator in undex. Encoded with `postcard` (compact, exact f64
//! bits), behind a magic header and format version.

use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::particles::{HalfStep, ParticleState, Rates};

const MAGIC: &[u8; 8] = b"UNDEXCKP";
const FORMAT_VERSION: u32 = 1;

/// What the run has recorded so far.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Times of the gauge samples [s] (every step).
    pub gauge_time: Vec<f64>,
    /// Pressure at each gauge [Pa], one vector per gauge.
    pub gauge_pressure: Vec<Vec<f64>>,
    /// (time [s], path relative to the output directory) of profiles written.
    pub profiles: Vec<(f64, String)>,
    /// (time [s], path) of snapshots written.
    pub snapshots: Vec<(f64, String)>,
    /// Index of the next output time.
    pub next_output: usize,
    /// Conserved totals at t = 0: mass, momentum, kinetic and internal energy.
    pub initial_totals: Vec<f64>,
    /// Wall time of earlier segments of this run [s] (before a resume).
    pub wall_time_before: f64,
    /// Smallest and largest time step taken so far [s].
    pub dt_range: (f64, f64),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct StateColumns {
    id: Vec<u32>,
    material: Vec<u16>,
    mass: Vec<f64>,
    position: Vec<f64>,
    half_velocity: Vec<f64>,
    half_density: Vec<f64>,
    half_energy: Vec<f64>,
    rate_density: Vec<f64>,
    rate_acceleration: Vec<f64>,
    rate_energy: Vec<f64>,
    rate_time_step: Vec<f64>,
    burn_fraction: Vec<f64>,
    lighting_time: Vec<f64>,
    initial_smoothing_length: Vec<f64>,
    time: f64,
    step: u64,
    previous_dt: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    pub code_version: String,
    /// Path of the case file as given when the run started.
    pub case_path: String,
    /// The case as run (after overrides).
    pub case_text: String,
    /// Extra run options that affect outputs (figures on/off).
    pub draw_figures: bool,
    state: StateColumns,
    pub record: RunRecord,
}

impl Checkpoint {
    pub fn new(
        case_path: &Path,
        case_text: &str,
        draw_figures: bool,
        state: &ParticleState<1>,
        record: &RunRecord,
    ) -> Self {
        let s = state;
        Checkpoint {
            code_version: env!("CARGO_PKG_VERSION").to_string(),
            case_path: case_path.display().to_string(),
            case_text: case_text.to_string(),
            draw_figures,
            state: StateColumns {
                id: s.id.clone(),
                material: s.material.clone(),
                mass: s.mass.clone(),
                position: s.position.iter().map(|x| x[0]).collect(),
                half_velocity: s.half.iter().map(|h| h.velocity[0]).collect(),
                half_density: s.half.iter().map(|h| h.density).collect(),
                half_energy: s.half.iter().map(|h| h.specific_energy).collect(),
                rate_density: s.previous_rates.iter().map(|r| r.density).collect(),
                rate_acceleration: s.previous_rates.iter().map(|r| r.acceleration[0]).collect(),
                rate_energy: s.previous_rates.iter().map(|r| r.specific_energy).collect(),
                rate_time_step: s.previous_rates.iter().map(|r| r.time_step).collect(),
                burn_fraction: s.burn_fraction.clone(),
                lighting_time: s.lighting_time.clone(),
                initial_smoothing_length: s.initial_smoothing_length.clone(),
                time: s.time,
                step: s.step,
                previous_dt: s.previous_dt,
            },
            record: record.clone(),
        }
    }

    /// The particle state stored in the checkpoint.
    pub fn state(&self) -> ParticleState<1> {
        let c = &self.state;
        let n = c.id.len();
        ParticleState {
            id: c.id.clone(),
            material: c.material.clone(),
            mass: c.mass.clone(),
            position: c.position.iter().map(|&x| [x]).collect(),
            half: (0..n)
                .map(|i| HalfStep {
                    velocity: [c.half_velocity[i]],
                    density: c.half_density[i],
                    specific_energy: c.half_energy[i],
                })
                .collect(),
            previous_rates: (0..n)
                .map(|i| Rates {
                    density: c.rate_density[i],
                    acceleration: [c.rate_acceleration[i]],
                    specific_energy: c.rate_energy[i],
                    time_step: c.rate_time_step[i],
                })
                .collect(),
            burn_fraction: c.burn_fraction.clone(),
            lighting_time: c.lighting_time.clone(),
            initial_smoothing_length: c.initial_smoothing_length.clone(),
            time: c.time,
            step: c.step,
            previous_dt: c.previous_dt,
        }
    }

    pub fn time(&self) -> f64 {
        self.state.time
    }
    pub fn step(&self) -> u64 {
        self.state.step
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend(postcard::to_stdvec(self).expect("checkpoint serialises"));
        out
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            return Err("not an undex checkpoint (bad magic header)".to_string());
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
        if version != FORMAT_VERSION {
            return Err(format!(
                "checkpoint format {version} is not supported (this undex reads format {FORMAT_VERSION})"
            ));
        }
        let c: Checkpoint = postcard::from_bytes(&bytes[12..]).map_err(|e| format!("corrupt checkpoint: {e}"))?;
        let n = c.state.id.len();
        let s = &c.state;
        let lens = [
            s.material.len(),
            s.mass.len(),
            s.position.len(),
            s.half_velocity.len(),
            s.half_density.len(),
            s.half_energy.len(),
            s.rate_density.len(),
            s.rate_acceleration.len(),
            s.rate_energy.len(),
            s.rate_time_step.len(),
            s.burn_fraction.len(),
            s.lighting_time.len(),
            s.initial_smoothing_length.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err("corrupt checkpoint: particle arrays of different lengths".to_string());
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use undex_core::particles::InitialParticle;

    #[test]
    fn round_trip_is_exact() {
        let p: Vec<_> = (0..5)
            .map(|i| InitialParticle {
                position: [i as f64 * 0.1 + 1e-17],
                velocity: [0.3],
                density: 1.0 + i as f64,
                specific_energy: 2.5,
                mass: 0.1,
                material: 0,
            })
            .collect();
        let mut s = ParticleState::new(&p);
        s.time = 1.234e-6;
        s.step = 42;
        s.previous_dt = 3e-10;
        s.lighting_time[2] = 7e-7;
        let rec = RunRecord { gauge_time: vec![0.0, 1e-9], gauge_pressure: vec![vec![1.0, 2.0]], ..Default::default() };
        let c = Checkpoint::new(Path::new("case.toml"), "[case]", true, &s, &rec);
        let back = Checkpoint::from_bytes(&c.to_bytes()).unwrap();
        assert_eq!(back, c);
        assert_eq!(back.state(), s);
        assert!(Checkpoint::from_bytes(b"garbage!").is_err());
    }
}
