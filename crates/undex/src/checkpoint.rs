//! Checkpoints: the complete state of a run, from which `undex resume` continues and
//! produces the same output files, byte for byte, as the uninterrupted run.
//!
//! Content: the case as run (TOML text), the code version, the particle state
//! (positions, leapfrog half-step values, the previous step's rates and Δt, burn
//! fractions and lighting times, ids, masses, materials, clock) and the run record
//! (gauge histories, outputs written so far, initial conserved totals), and in 2D/3D
//! the anchor of the neighbour lists in use: the positions and smoothing lengths they
//! were built from (`Simulation::neighbour_anchor`). The lists are kept for several
//! steps there, so without it a resumed run would build new ones at another step than
//! the uninterrupted run and sum in another order; with it, it builds the same lists
//! again. In 1D, the state of the outer pressure boundary, if the case has one
//! (`Simulation::outer_boundary_state`: its power, its work so far, the half step still
//! to be taken, and the last excess pressure and end velocity, which the spherical
//! absorbing condition integrates), so that a resumed run continues it and its
//! boundary work covers the whole run. There is no random number generator in undex. Encoded with `postcard`
//! (compact, exact f64 bits), behind a header: magic, format version, payload length
//! and a CRC-32 of the payload, so that a damaged file is refused rather than resumed.
//! Format 2 holds the checkpoint alone; format 3 appends the anchor to the payload;
//! format 4 appends the outer boundary's state instead (outer boundaries are 1D-only,
//! anchors 2D/3D-only: a checkpoint never holds both). A checkpoint with neither (a 1D
//! one without an outer pressure boundary) is written as format 2, byte for byte as
//! before; all three formats are read. A checkpoint that
//! decodes is then checked against its case (`Checkpoint::check`): the same particles
//! with their masses and materials, finite values, sorted positions inside the domain,
//! a clock within [0, end], a record that fits the case, an outer boundary's state if
//! and only if the case has an outer pressure boundary.
//!
//! The state's columns are listed once, in `StateColumns`; the fields that profiles and
//! snapshots write are another list (`output/fields.rs`), and changing it leaves this
//! format alone.

use crate::case::{Case, Layout, Setup};
use crate::summary::Status;
use serde::{Deserialize, Serialize};
use std::path::Path;
use undex_core::particles::{HalfStep, ParticleState, Rates};
use undex_core::OuterBoundaryState;

const MAGIC: &[u8; 8] = b"UNDEXCKP";
/// Format 2: header with payload length and CRC-32.
const FORMAT_WITHOUT_ANCHOR: u32 = 2;
/// Format 3: format 2 with the neighbour-list anchor after the checkpoint in the payload.
const FORMAT_WITH_ANCHOR: u32 = 3;
/// Format 4: format 2 with the outer pressure boundary's state after the checkpoint in
/// the payload (1D).
const FORMAT_WITH_OUTER_BOUNDARY: u32 = 4;
/// Magic, version, payload length, CRC-32.
const HEADER_BYTES: usize = 8 + 4 + 8 + 4;

/// What the run has recorded so far.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Times of the gauge samples \[s\] (every step).
    pub gauge_time: Vec<f64>,
    /// Pressure at each gauge \[Pa\], one vector per gauge.
    pub gauge_pressure: Vec<Vec<f64>>,
    /// (time \[s\], path relative to the output directory) of profiles written.
    pub profiles: Vec<(f64, String)>,
    /// (time \[s\], path) of snapshots written.
    pub snapshots: Vec<(f64, String)>,
    /// Index of the next output time.
    pub next_output: usize,
    /// Conserved totals at t = 0: mass, momentum, kinetic and internal energy.
    pub initial_totals: Vec<f64>,
    /// Wall time of earlier segments of this run \[s\] (before a resume).
    pub wall_time_before: f64,
    /// Smallest and largest time step taken so far \[s\].
    pub dt_range: (f64, f64),
}

/// The particle state by columns; vector quantities (position, half-step velocity,
/// acceleration) hold D numbers per particle, particle by particle, so a 1D state is
/// stored as it always was. This struct is the checkpoint's list of columns, in the order
/// stored; it is not the output fields' table (`output/fields.rs`), which lists what
/// profiles and snapshots show of the full step, another set than the state a restart
/// needs, and must not change the checkpoint's format when it changes.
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

impl StateColumns {
    /// The lengths of the per-particle columns: the vectors (D numbers per particle),
    /// then the others (one each). Every column is named here, so that a new one must
    /// be counted in its length checks.
    fn lengths(&self) -> ([usize; 3], [usize; 11]) {
        let StateColumns {
            id,
            material,
            mass,
            position,
            half_velocity,
            half_density,
            half_energy,
            rate_density,
            rate_acceleration,
            rate_energy,
            rate_time_step,
            burn_fraction,
            lighting_time,
            initial_smoothing_length,
            time: _,
            step: _,
            previous_dt: _,
        } = self;
        (
            [position.len(), half_velocity.len(), rate_acceleration.len()],
            [
                id.len(),
                material.len(),
                mass.len(),
                half_density.len(),
                half_energy.len(),
                rate_density.len(),
                rate_energy.len(),
                rate_time_step.len(),
                burn_fraction.len(),
                lighting_time.len(),
                initial_smoothing_length.len(),
            ],
        )
    }
}

/// 2D/3D: what the neighbour lists in use were built from, in the state's particle
/// order: positions (D numbers per particle) \[m\] and smoothing lengths \[m\].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct NeighbourAnchor {
    position: Vec<f64>,
    smoothing_length: Vec<f64>,
}

/// 1D: the state of the outer pressure boundary (`undex_core::OuterBoundaryState`):
/// power \[W\], work so far \[J\], the pending half step \[s\], and the last
/// (excess pressure \[Pa\], end velocity \[m/s\]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct OuterBoundaryRecord {
    power: f64,
    work: f64,
    pending: f64,
    last: Option<(f64, f64)>,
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
    /// Encoded after the checkpoint (format 3), so that one without it keeps format 2.
    #[serde(skip)]
    anchor: Option<NeighbourAnchor>,
    /// Encoded after the checkpoint (format 4), so that one without it keeps format 2.
    #[serde(skip)]
    outer: Option<OuterBoundaryRecord>,
}

impl Checkpoint {
    pub fn new<const D: usize>(
        case_path: &Path,
        case_text: &str,
        draw_figures: bool,
        state: &ParticleState<D>,
        anchor: Option<(&[[f64; D]], &[f64])>,
        outer: Option<OuterBoundaryState>,
        record: &RunRecord,
    ) -> Self {
        assert!(
            anchor.is_none() || outer.is_none(),
            "a neighbour-list anchor (2D/3D) and an outer pressure boundary (1D) never coexist"
        );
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
                position: s.position.iter().flatten().copied().collect(),
                half_velocity: s.half.iter().flat_map(|h| h.velocity).collect(),
                half_density: s.half.iter().map(|h| h.density).collect(),
                half_energy: s.half.iter().map(|h| h.specific_energy).collect(),
                rate_density: s.previous_rates.iter().map(|r| r.density).collect(),
                rate_acceleration: s.previous_rates.iter().flat_map(|r| r.acceleration).collect(),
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
            anchor: anchor.map(|(x, h)| NeighbourAnchor {
                position: x.iter().flatten().copied().collect(),
                smoothing_length: h.to_vec(),
            }),
            outer: outer.map(|b| OuterBoundaryRecord {
                power: b.power,
                work: b.work,
                pending: b.pending,
                last: b.last,
            }),
        }
    }

    /// The state of the outer pressure boundary, if the checkpoint holds one (1D).
    pub fn outer_boundary_state(&self) -> Option<OuterBoundaryState> {
        self.outer.map(|b| OuterBoundaryState { power: b.power, work: b.work, pending: b.pending, last: b.last })
    }

    /// The anchor of the neighbour lists (positions, smoothing lengths), if the
    /// checkpoint holds one, in D dimensions.
    pub fn neighbour_anchor<const D: usize>(&self) -> Option<(Vec<[f64; D]>, Vec<f64>)> {
        let a = self.anchor.as_ref()?;
        let n = a.smoothing_length.len();
        let x = (0..n).map(|i| std::array::from_fn(|k| a.position[i * D + k])).collect();
        Some((x, a.smoothing_length.clone()))
    }

    /// The particle state stored in the checkpoint, in D dimensions (an error if its
    /// vectors do not have D components per particle).
    pub fn state<const D: usize>(&self) -> Result<ParticleState<D>, String> {
        let c = &self.state;
        let n = c.id.len();
        if c.lengths().0.iter().any(|&l| l != n * D) {
            return Err(format!("the checkpoint's vectors do not have {D} components per particle"));
        }
        let vector = |v: &[f64], i: usize| -> [f64; D] { std::array::from_fn(|k| v[i * D + k]) };
        Ok(ParticleState {
            id: c.id.clone(),
            material: c.material.clone(),
            mass: c.mass.clone(),
            position: (0..n).map(|i| vector(&c.position, i)).collect(),
            half: (0..n)
                .map(|i| HalfStep {
                    velocity: vector(&c.half_velocity, i),
                    density: c.half_density[i],
                    specific_energy: c.half_energy[i],
                })
                .collect(),
            previous_rates: (0..n)
                .map(|i| Rates {
                    density: c.rate_density[i],
                    acceleration: vector(&c.rate_acceleration, i),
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
        })
    }

    pub fn time(&self) -> f64 {
        self.state.time
    }
    pub fn step(&self) -> u64 {
        self.state.step
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        let mut payload = postcard::to_stdvec(self).expect("checkpoint serialises");
        let version = match (&self.anchor, &self.outer) {
            (None, None) => FORMAT_WITHOUT_ANCHOR,
            (Some(a), None) => {
                payload.extend(postcard::to_stdvec(a).expect("anchor serialises"));
                FORMAT_WITH_ANCHOR
            }
            (None, Some(b)) => {
                payload.extend(postcard::to_stdvec(b).expect("outer boundary state serialises"));
                FORMAT_WITH_OUTER_BOUNDARY
            }
            (Some(_), Some(_)) => unreachable!("an anchor (2D/3D) and an outer boundary (1D) never coexist"),
        };
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&version.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        out.extend(payload);
        out
    }

    /// Decode a checkpoint, refusing one whose header, length or checksum is wrong.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            return Err("not an undex checkpoint (bad magic header)".to_string());
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
        if ![FORMAT_WITHOUT_ANCHOR, FORMAT_WITH_ANCHOR, FORMAT_WITH_OUTER_BOUNDARY].contains(&version) {
            return Err(format!(
                "checkpoint format {version} is not supported (this undex reads formats {FORMAT_WITHOUT_ANCHOR}, \
                 {FORMAT_WITH_ANCHOR} and {FORMAT_WITH_OUTER_BOUNDARY})"
            ));
        }
        if bytes.len() < HEADER_BYTES {
            return Err("damaged checkpoint: the file is shorter than its header".to_string());
        }
        let length = u64::from_le_bytes(bytes[12..20].try_into().unwrap());
        let checksum = u32::from_le_bytes(bytes[20..24].try_into().unwrap());
        let payload = &bytes[HEADER_BYTES..];
        if length != payload.len() as u64 {
            return Err(format!(
                "damaged checkpoint: {} bytes of data where the header says {length} (truncated or extended)",
                payload.len()
            ));
        }
        if crc32fast::hash(payload) != checksum {
            return Err("damaged checkpoint: the checksum does not match (the file was changed)".to_string());
        }
        let damaged = |e: postcard::Error| format!("damaged checkpoint: {e}");
        let (mut c, rest): (Checkpoint, _) = postcard::take_from_bytes(payload).map_err(damaged)?;
        let rest = match version {
            FORMAT_WITH_ANCHOR => {
                let (anchor, rest) = postcard::take_from_bytes(rest).map_err(damaged)?;
                c.anchor = Some(anchor);
                rest
            }
            FORMAT_WITH_OUTER_BOUNDARY => {
                let (outer, rest) = postcard::take_from_bytes(rest).map_err(damaged)?;
                c.outer = Some(outer);
                rest
            }
            _ => rest,
        };
        if !rest.is_empty() {
            return Err(format!("damaged checkpoint: {} bytes after its data", rest.len()));
        }
        let n = c.state.id.len();
        let s = &c.state;
        let (vector_lens, lens) = s.lengths();
        if vector_lens.iter().any(|&l| l != vector_lens[0] || (n > 0 && l % n != 0) || (n == 0 && l != 0)) {
            return Err("damaged checkpoint: vector arrays that do not fit the particle count".to_string());
        }
        if lens.iter().any(|&l| l != n) {
            return Err("damaged checkpoint: particle arrays of different lengths".to_string());
        }
        if let Some(a) = &c.anchor {
            if a.position.len() != s.position.len() || a.smoothing_length.len() != n {
                return Err("damaged checkpoint: a neighbour-list anchor that does not fit the particles".to_string());
            }
        }
        Ok(c)
    }

    /// Check that the state can be the state of a run of `case`: the case's particles
    /// (each id once, with its mass and material), finite values in their ranges,
    /// positions sorted and inside the domain, the clock within [0, end], a record
    /// that fits the case (a gauge sample per step, outputs in range), and the state of
    /// an outer pressure boundary if and only if the case has one.
    pub fn check(&self, case: &Case) -> Result<(), String> {
        match &case.layout {
            Layout::Line(s) => self.check_in(case, s),
            Layout::Plane(s) => self.check_in(case, s),
            Layout::Space(s) => self.check_in(case, s),
        }
    }

    fn check_in<const D: usize>(&self, case: &Case, setup: &Setup<D>) -> Result<(), String> {
        let s = &self.state;
        let n = s.id.len();
        if n != setup.particles.len() {
            return Err(format!("it holds {n} particles, its case {}", setup.particles.len()));
        }
        if s.position.len() != n * D {
            return Err(format!("its positions are not {D}D, as its case is"));
        }
        let mut seen = vec![false; n];
        for i in 0..n {
            let id = s.id[i] as usize;
            if id >= n || seen[id] {
                return Err(format!("particle ids are not 0 to {} once each (index {i} has id {id})", n - 1));
            }
            seen[id] = true;
            let p = &setup.particles[id];
            if s.material[i] != p.material || s.mass[i].to_bits() != p.mass.to_bits() {
                return Err(format!("particle {id} does not have the material and mass its case gives it"));
            }
        }
        let bad = |what: &str, i: usize, v: f64| Err(format!("{what} of particle {} is {v}", s.id[i]));
        let (lo, hi) = (setup.bounds.min, setup.bounds.max);
        for i in 0..n {
            for k in 0..D {
                let x = s.position[i * D + k];
                if !(x.is_finite() && (lo[k]..=hi[k]).contains(&x)) {
                    return bad("the position [m]", i, x);
                }
            }
            // a 1D state is kept sorted along x
            if D == 1 && i > 0 && s.position[i - 1] > s.position[i] {
                return Err(format!("positions are not sorted (index {i})"));
            }
            if !(s.half_density[i].is_finite() && s.half_density[i] > 0.0) {
                return bad("the density [kg/m³]", i, s.half_density[i]);
            }
            for k in 0..D {
                for (what, v) in [
                    ("the velocity [m/s]", s.half_velocity[i * D + k]),
                    ("the acceleration", s.rate_acceleration[i * D + k]),
                ] {
                    if !v.is_finite() {
                        return bad(what, i, v);
                    }
                }
            }
            for (what, v) in [
                ("the specific energy [J/kg]", s.half_energy[i]),
                ("the density rate", s.rate_density[i]),
                ("the energy rate", s.rate_energy[i]),
            ] {
                if !v.is_finite() {
                    return bad(what, i, v);
                }
            }
            if s.rate_time_step[i].is_nan() || s.rate_time_step[i] <= 0.0 {
                return bad("the time-step limit [s]", i, s.rate_time_step[i]);
            }
            if !(0.0..=1.0).contains(&s.burn_fraction[i]) {
                return bad("the burn fraction", i, s.burn_fraction[i]);
            }
            if s.lighting_time[i].is_nan() || s.lighting_time[i] == f64::INFINITY {
                return bad("the lighting time [s]", i, s.lighting_time[i]);
            }
            if !(s.initial_smoothing_length[i].is_finite() && s.initial_smoothing_length[i] > 0.0) {
                return bad("the initial smoothing length [m]", i, s.initial_smoothing_length[i]);
            }
        }
        let end = case.end_time();
        if !(s.time.is_finite() && s.time >= 0.0 && s.time <= end * (1.0 + 1e-12)) {
            return Err(format!("its time {} s is not within [0, {end}] s", s.time));
        }
        if !(s.previous_dt.is_finite() && s.previous_dt >= 0.0) || (s.step == 0 && s.previous_dt != 0.0) {
            return Err(format!("its previous time step {} s does not fit step {}", s.previous_dt, s.step));
        }
        if s.step > case.spec.time.max_steps {
            return Err(format!("its step {} is beyond time.max_steps = {}", s.step, case.spec.time.max_steps));
        }
        let r = &self.record;
        if r.gauge_pressure.len() != case.gauges.len() {
            return Err(format!("it records {} gauges, its case has {}", r.gauge_pressure.len(), case.gauges.len()));
        }
        if r.gauge_time.len() as u64 != s.step || r.gauge_pressure.iter().any(|p| p.len() != r.gauge_time.len()) {
            return Err(format!("its gauge record does not hold one sample per step ({} steps)", s.step));
        }
        if r.gauge_time.iter().any(|t| !(t.is_finite() && *t <= s.time)) || !r.gauge_time.is_sorted() {
            return Err("its gauge sample times are not increasing times up to its time".to_string());
        }
        if r.next_output > case.output_times.len()
            || r.profiles.len() > r.next_output
            || r.snapshots.len() > r.next_output
        {
            return Err("its record of outputs does not fit the case's output times".to_string());
        }
        let safe = |dir: &str, p: &str| {
            let path = Path::new(p);
            path.starts_with(dir) && path.components().all(|c| matches!(c, std::path::Component::Normal(_)))
        };
        if r.profiles.iter().any(|(t, p)| !t.is_finite() || !safe("profiles", p))
            || r.snapshots.iter().any(|(t, p)| !t.is_finite() || !safe("snapshots", p))
        {
            return Err("its record of outputs names files outside profiles/ and snapshots/".to_string());
        }
        if !(r.initial_totals.is_empty() || r.initial_totals.len() == 3 + D)
            || r.initial_totals.iter().any(|v| !v.is_finite())
        {
            return Err(format!("its initial conserved totals are not {} finite numbers", 3 + D));
        }
        if !(r.wall_time_before.is_finite() && r.wall_time_before >= 0.0) {
            return Err(format!("its wall time {} s is not a time", r.wall_time_before));
        }
        if let Some(a) = &self.anchor {
            if D == 1 {
                return Err("it holds a neighbour-list anchor, which 1D runs do not have".to_string());
            }
            if a.position.len() != n * D || a.smoothing_length.len() != n {
                return Err("its neighbour-list anchor does not fit its particles".to_string());
            }
            for i in 0..n {
                for k in 0..D {
                    let x = a.position[i * D + k];
                    if !(x.is_finite() && (lo[k]..=hi[k]).contains(&x)) {
                        return bad("the neighbour-list anchor's position [m]", i, x);
                    }
                }
                let h = a.smoothing_length[i];
                if !(h.is_finite() && h > 0.0) {
                    return bad("the neighbour-list anchor's smoothing length [m]", i, h);
                }
            }
        }
        match (&self.outer, setup.outer_pressure.is_some()) {
            (Some(_), false) => {
                return Err("it holds the state of an outer pressure boundary, which its case does not have".to_string())
            }
            (None, true) => {
                return Err("its case has an outer pressure boundary, whose state it does not hold \
                            (written by an undex that did not keep it)"
                    .to_string())
            }
            (Some(b), true) => {
                let (p, u) = b.last.unwrap_or((0.0, 0.0));
                for (what, v) in [
                    ("power [W]", b.power),
                    ("work [J]", b.work),
                    ("pending half step [s]", b.pending),
                    ("last excess pressure [Pa]", p),
                    ("last end velocity [m/s]", u),
                ] {
                    if !v.is_finite() {
                        return Err(format!("the outer boundary's {what} is {v}"));
                    }
                }
                if b.pending < 0.0 || (s.step == 0 && (b.pending != 0.0 || b.work != 0.0 || b.last.is_some())) {
                    return Err(format!(
                        "the outer boundary's state (pending half step {} s) does not fit step {}",
                        b.pending, s.step
                    ));
                }
            }
            (None, false) => {}
        }
        Ok(())
    }
}

/// The case and checkpoint of a run directory that can be resumed: not completed, with
/// a checkpoint that is intact (checksum), of this undex version, and consistent with
/// its case.
pub fn resumable(dir: &Path) -> Result<(Case, Checkpoint), String> {
    let summary = dir.join("summary.json");
    let previous = crate::summary::read(&summary).ok();
    match previous.as_ref().map(|s| s.status) {
        Some(Status::Completed) => {
            return Err(format!(
                "{}: the run is already completed; there is nothing to resume (run the case again into a new directory with --out)",
                summary.display()
            ))
        }
        Some(Status::Failed) => {
            return Err(format!(
                "{}: the run failed ({}); resuming would fail the same way (its checkpoint holds the state at the start of the failing step, kept for inspection)",
                summary.display(),
                previous.as_ref().and_then(|s| s.failure.as_ref()).map_or("see the summary", |f| f.message.as_str())
            ))
        }
        _ => {}
    }
    let path = dir.join(crate::run::CHECKPOINT);
    if !path.is_file() {
        return Err(format!("{}: no checkpoint to resume from", path.display()));
    }
    let bytes = std::fs::read(&path).map_err(|e| format!("{}: cannot read the checkpoint: {e}", path.display()))?;
    let ck = Checkpoint::from_bytes(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    if ck.code_version != env!("CARGO_PKG_VERSION") {
        return Err(format!(
            "{}: written by undex {}, this is undex {}; resume with the same version",
            path.display(),
            ck.code_version,
            env!("CARGO_PKG_VERSION")
        ));
    }
    let case_path = std::path::PathBuf::from(&ck.case_path);
    let case = crate::case::load::parse_case_text(&case_path, &ck.case_text, &[])
        .and_then(|(text, file)| crate::case::build::build_case(&case_path, text, file))
        .map_err(|e| format!("{}: the checkpoint's case: {e}", path.display()))?;
    ck.check(&case).map_err(|e| format!("{}: damaged checkpoint: {e}", path.display()))?;
    Ok((case, ck))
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
        let c = Checkpoint::new(Path::new("case.toml"), "[case]", true, &s, None, None, &rec);
        let back = Checkpoint::from_bytes(&c.to_bytes()).unwrap();
        assert_eq!(back, c);
        assert_eq!(back.state::<1>(), Ok(s));
        assert!(Checkpoint::from_bytes(b"garbage!").is_err());
    }

    /// The slab case (200 particles, a gauge) and a checkpoint of it after 3 steps.
    fn slab_checkpoint() -> (Case, Checkpoint) {
        let path = Path::new("slab.toml");
        let sets = ["region[0].particles=200".to_string()];
        let (text, file) = crate::case::load::parse_case_text(path, crate::reproduce::SLAB_IN_WATER, &sets).unwrap();
        let case = crate::case::build::build_case(path, text, file).unwrap();
        let mut s = ParticleState::new(&case.line().unwrap().particles);
        s.initial_smoothing_length.iter_mut().for_each(|h| *h = 1e-4);
        (s.time, s.step, s.previous_dt) = (3e-9, 3, 1e-9);
        let rec = RunRecord {
            gauge_time: vec![0.0, 1e-9, 2e-9],
            gauge_pressure: vec![vec![0.0; 3]; case.gauges.len()],
            next_output: 1,
            ..Default::default()
        };
        let c = Checkpoint::new(path, &case.text, false, &s, None, None, &rec);
        (case, c)
    }

    #[test]
    fn a_state_that_cannot_be_its_cases_is_refused() {
        let (case, good) = slab_checkpoint();
        good.check(&case).unwrap();
        type Forge = fn(&mut Checkpoint);
        let forged: &[(&str, Forge)] = &[
            ("time NaN", |c| c.state.time = f64::NAN),
            ("time -1", |c| c.state.time = -1.0),
            ("time after the end", |c| c.state.time = 1.0),
            ("material out of range", |c| c.state.material[5] = 7),
            ("another particle's mass", |c| c.state.mass[5] *= 2.0),
            ("an id twice", |c| c.state.id[5] = c.state.id[6]),
            ("an id out of range", |c| c.state.id[5] = 99_999),
            ("positions not sorted", |c| c.state.position.swap(5, 6)),
            ("a position outside the domain", |c| c.state.position[0] = -1e3),
            ("negative density", |c| c.state.half_density[5] = -1.0),
            ("NaN velocity", |c| c.state.half_velocity[5] = f64::NAN),
            ("burn fraction 2", |c| c.state.burn_fraction[5] = 2.0),
            ("zero smoothing length", |c| c.state.initial_smoothing_length[5] = 0.0),
            ("a particle fewer", |c| c.state.id.truncate(199)),
            ("a gauge sample missing", |c| c.record.gauge_time.truncate(2)),
            ("an output beyond the last", |c| c.record.next_output = 1000),
            ("a profile outside profiles/", |c| c.record.profiles.push((0.0, "../../etc/x".into()))),
            ("step beyond max_steps", |c| c.state.step = u64::MAX),
        ];
        for (what, forge) in forged {
            let mut c = good.clone();
            forge(&mut c);
            // a forgery with a valid checksum decodes (lengths permitting) and is refused by the check
            match Checkpoint::from_bytes(&c.to_bytes()) {
                Ok(back) => assert!(back.check(&case).is_err(), "{what}: accepted"),
                Err(e) => assert!(e.contains("damaged"), "{what}: {e}"),
            }
        }
    }

    /// The 3D octant case and a checkpoint of its initial state with an anchor (the
    /// positions and a smoothing length of 0.03 m).
    fn octant_checkpoint() -> (Case, Checkpoint) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/inputs/good/octant_charge_3d.toml");
        let case = crate::case::load::load_case(&path, &[]).unwrap();
        let Layout::Space(setup) = &case.layout else { panic!("a 3D case") };
        let mut s = ParticleState::new(&setup.particles);
        s.initial_smoothing_length.iter_mut().for_each(|h| *h = 0.03);
        let rec = RunRecord { gauge_pressure: vec![Vec::new(); case.gauges.len()], ..Default::default() };
        let h = vec![0.03; s.len()];
        let c = Checkpoint::new(&path, &case.text, false, &s, Some((&s.position[..], &h[..])), None, &rec);
        (case, c)
    }

    /// Format: a checkpoint without an anchor (1D) is format 2, one with an anchor is
    /// format 3 and gives its anchor back bit for bit; another format is refused with
    /// the formats this undex reads; an anchor appended to a format-2 payload, or a
    /// format-3 header on a payload without one, is damage.
    #[test]
    fn formats_2_and_3_and_the_anchor() {
        let (_, one_d) = slab_checkpoint();
        let bytes = one_d.to_bytes();
        assert_eq!(&bytes[8..12], &2u32.to_le_bytes());
        assert_eq!(&bytes[HEADER_BYTES..], &postcard::to_stdvec(&one_d).unwrap()[..], "format 2 as before");
        let (case, three_d) = octant_checkpoint();
        three_d.check(&case).unwrap();
        let bytes = three_d.to_bytes();
        assert_eq!(&bytes[8..12], &3u32.to_le_bytes());
        let back = Checkpoint::from_bytes(&bytes).unwrap();
        assert_eq!(back, three_d);
        let s = three_d.state::<3>().unwrap();
        let (x, h) = back.neighbour_anchor::<3>().unwrap();
        assert_eq!((x, h), (s.position.clone(), vec![0.03; s.len()]));
        assert_eq!(one_d.neighbour_anchor::<1>(), None);
        // a header of another version, with a valid checksum
        let with_version = |b: &[u8], v: u32| {
            let mut b = b.to_vec();
            b[8..12].copy_from_slice(&v.to_le_bytes());
            b
        };
        let e = Checkpoint::from_bytes(&with_version(&bytes, 5)).unwrap_err();
        assert!(e.contains("format 5 is not supported") && e.contains("formats 2, 3 and 4"), "{e}");
        let e = Checkpoint::from_bytes(&with_version(&bytes, 2)).unwrap_err();
        assert!(e.contains("damaged") && e.contains("bytes after its data"), "{e}");
        let mut no_anchor = three_d.clone();
        no_anchor.anchor = None;
        let e = Checkpoint::from_bytes(&with_version(&no_anchor.to_bytes(), 3)).unwrap_err();
        assert!(e.contains("damaged"), "{e}");
    }

    /// An anchor that cannot be its run's is refused: in 1D, a NaN or outside position,
    /// a smoothing length of zero.
    #[test]
    fn an_anchor_that_cannot_be_its_runs_is_refused() {
        let (case, mut c) = slab_checkpoint();
        let n = c.state.id.len();
        c.anchor = Some(NeighbourAnchor { position: c.state.position.clone(), smoothing_length: vec![1e-4; n] });
        let e = c.check(&case).unwrap_err();
        assert!(e.contains("1D runs do not have"), "{e}");
        let (case, good) = octant_checkpoint();
        type Forge = fn(&mut NeighbourAnchor);
        let forged: &[(&str, Forge)] = &[
            ("NaN position", |a| a.position[4] = f64::NAN),
            ("a position outside the domain", |a| a.position[4] = -3.0),
            ("zero smoothing length", |a| a.smoothing_length[4] = 0.0),
            ("infinite smoothing length", |a| a.smoothing_length[4] = f64::INFINITY),
        ];
        for (what, forge) in forged {
            let mut c = good.clone();
            forge(c.anchor.as_mut().unwrap());
            let back = Checkpoint::from_bytes(&c.to_bytes()).unwrap();
            let e = back.check(&case).unwrap_err();
            assert!(e.contains("anchor"), "{what}: {e}");
        }
        let mut short = good.clone();
        short.anchor.as_mut().unwrap().smoothing_length.pop();
        assert!(Checkpoint::from_bytes(&short.to_bytes()).unwrap_err().contains("damaged"));
    }

    /// The 1D planar pulse case with a non-reflecting end and a checkpoint of it after
    /// 3 steps with an outer boundary state.
    fn outer_boundary_checkpoint() -> (Case, Checkpoint) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/inputs/good/outer_boundary_pulse.toml");
        let case = crate::case::load::load_case(&path, &[]).unwrap();
        let line = case.line().unwrap();
        assert!(line.outer_pressure.is_some());
        let mut s = ParticleState::new(&line.particles);
        s.initial_smoothing_length.iter_mut().for_each(|h| *h = 1e-3);
        (s.time, s.step, s.previous_dt) = (3e-9, 3, 1e-9);
        let rec = RunRecord {
            gauge_time: vec![0.0, 1e-9, 2e-9],
            gauge_pressure: vec![vec![0.0; 3]; case.gauges.len()],
            ..Default::default()
        };
        // values with all 64 bits in use, to show that they come back exactly
        let b = OuterBoundaryState {
            power: -1.0 / 3.0,
            work: std::f64::consts::PI * 1e-7,
            pending: 0.5e-9,
            last: Some((1.0 / 7.0, -2.0 / 9.0)),
        };
        let c = Checkpoint::new(&path, &case.text, false, &s, None, Some(b), &rec);
        (case, c)
    }

    /// Format 4: a checkpoint with an outer boundary state gives it back bit for bit and
    /// fits its case; one without it still is format 2 and reads; a state where the case
    /// has no outer boundary, or none where it has one, is refused; a format-4 header
    /// on a payload without the state, or the state behind a format-2 header, is damage.
    #[test]
    fn format_4_and_the_outer_boundary_state() {
        let (case, c) = outer_boundary_checkpoint();
        let bytes = c.to_bytes();
        assert_eq!(&bytes[8..12], &4u32.to_le_bytes());
        let back = Checkpoint::from_bytes(&bytes).unwrap();
        assert_eq!(back, c);
        back.check(&case).unwrap();
        let b = back.outer_boundary_state().unwrap();
        assert_eq!(b, c.outer_boundary_state().unwrap());
        assert_eq!(b.work.to_bits(), (std::f64::consts::PI * 1e-7).to_bits());
        assert_eq!(back.neighbour_anchor::<1>(), None);
        // without the state: format 2, which reads, but not for this case
        let mut without = c.clone();
        without.outer = None;
        let bytes2 = without.to_bytes();
        assert_eq!(&bytes2[8..12], &2u32.to_le_bytes());
        assert_eq!(&bytes2[HEADER_BYTES..], &postcard::to_stdvec(&without).unwrap()[..]);
        let back2 = Checkpoint::from_bytes(&bytes2).unwrap();
        assert_eq!(back2.outer_boundary_state(), None);
        let e = back2.check(&case).unwrap_err();
        assert!(e.contains("outer pressure boundary, whose state it does not hold"), "{e}");
        // a state where the case has none
        let (slab, mut forged) = slab_checkpoint();
        forged.outer = c.outer;
        let e = Checkpoint::from_bytes(&forged.to_bytes()).unwrap().check(&slab).unwrap_err();
        assert!(e.contains("which its case does not have"), "{e}");
        // values out of range
        type Forge = fn(&mut OuterBoundaryRecord);
        let forgeries: &[(&str, Forge)] = &[
            ("NaN work", |b| b.work = f64::NAN),
            ("infinite power", |b| b.power = f64::INFINITY),
            ("negative pending half step", |b| b.pending = -1e-9),
            ("NaN last excess", |b| b.last = Some((f64::NAN, 0.0))),
        ];
        for (what, forge) in forgeries {
            let mut f = c.clone();
            forge(f.outer.as_mut().unwrap());
            let e = Checkpoint::from_bytes(&f.to_bytes()).unwrap().check(&case).unwrap_err();
            assert!(e.contains("outer boundary"), "{what}: {e}");
        }
        // headers that do not fit the payload (valid checksums)
        let with_version = |b: &[u8], v: u32| {
            let mut b = b.to_vec();
            b[8..12].copy_from_slice(&v.to_le_bytes());
            b
        };
        let e = Checkpoint::from_bytes(&with_version(&bytes, 2)).unwrap_err();
        assert!(e.contains("damaged") && e.contains("bytes after its data"), "{e}");
        let e = Checkpoint::from_bytes(&with_version(&bytes2, 4)).unwrap_err();
        assert!(e.contains("damaged"), "{e}");
    }

    /// An anchor and an outer boundary state never go into one checkpoint.
    #[test]
    #[should_panic(expected = "never coexist")]
    fn an_anchor_and_an_outer_boundary_state_are_refused_together() {
        let s = ParticleState::<1>::new(&[]);
        let rec = RunRecord::default();
        let _ = Checkpoint::new(
            Path::new("x.toml"),
            "",
            false,
            &s,
            Some((&[][..], &[][..])),
            Some(OuterBoundaryState::default()),
            &rec,
        );
    }

    #[test]
    fn every_single_bit_flip_is_detected() {
        let (_, good) = slab_checkpoint();
        let bytes = good.to_bytes();
        // every header byte, then every 7th byte of the data (CRC-32 detects any single-bit error)
        for i in (0..HEADER_BYTES).chain((HEADER_BYTES..bytes.len()).step_by(7)) {
            let mut b = bytes.clone();
            b[i] ^= 1 << (i % 8);
            assert!(Checkpoint::from_bytes(&b).is_err(), "bit {} of byte {i} of {}", i % 8, bytes.len());
        }
    }
}
