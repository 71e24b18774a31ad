//! Running a case: the time loop, outputs at the requested times, gauges every step,
//! checkpoints, interruption, failure diagnostics, and the summary.
//!
//! Output directory layout:
//!   case.toml               the case as run (after --set overrides)
//!   profiles/profile_NNNN.csv
//!   snapshots/particles_NNNN.vtp, snapshots/particles.pvd   (ParaView)
//!   gauges.csv              pressure histories at the gauges
//!   figures/*.png           when the case asks for figures
//!   checkpoint/checkpoint.bin   with --checkpoint-every, on interruption or failure
//!   summary.json            written last

use crate::case::Case;
use crate::case::{Layout, Setup};
use crate::checkpoint::{Checkpoint, RunRecord};
use crate::output::csv::{write_gauges, write_profile};
use crate::output::dir::OutputDir;
use crate::output::fields::{self, names, particle_fields, Particles};
use crate::output::vtk::{write_pvd, write_snapshot};
use crate::output::{write_atomic, write_atomic_with};
use crate::progress::Progress;
use crate::summary::{self, Components, Summary};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;
use undex_core::diagnostics::{Failure, Totals};
use undex_core::geometry::{Axisymmetric, Geometry, Planar, Spherical};
use undex_core::kernel::CubicSpline;
use undex_core::neighbours::{CellList, NeighbourSearch, SortedSweep};
use undex_core::particles::{FullStep, ParticleState};
use undex_core::{Field, Simulation};

/// When to write checkpoints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CheckpointEvery {
    Steps(u64),
    SimulatedTime(f64),
}

impl std::str::FromStr for CheckpointEvery {
    type Err = String;
    /// "500" = every 500 steps; "2e-6s" = every 2 µs of simulated time.
    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        if let Some(t) = s.strip_suffix('s') {
            let t: f64 = t.trim().parse().map_err(|_| {
                format!("`{s}`: expected a number of steps (500) or a simulated time in seconds (2e-6s)")
            })?;
            if !(t.is_finite() && t > 0.0) {
                return Err(format!("`{s}`: the interval must be a positive time"));
            }
            Ok(CheckpointEvery::SimulatedTime(t))
        } else {
            let n: u64 = s.parse().map_err(|_| {
                format!("`{s}`: expected a number of steps (500) or a simulated time in seconds (2e-6s)")
            })?;
            if n == 0 {
                return Err("the checkpoint interval must be at least 1 step".to_string());
            }
            Ok(CheckpointEvery::Steps(n))
        }
    }
}

/// Signal state shared with the signal handlers: 0 = none, else the signal number.
pub type InterruptFlag = Arc<AtomicUsize>;

/// Options of one run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub threads: Option<usize>,
    pub checkpoint_every: Option<CheckpointEvery>,
    pub show_progress: bool,
    pub draw_figures: bool,
    pub interrupt: Option<InterruptFlag>,
    /// Label of the progress bar.
    pub label: String,
    /// A bar to draw the progress on (one line of a multi-run display); `None` makes one.
    pub bar: Option<indicatif::ProgressBar>,
    /// Stop after this many steps (counted from t = 0) as if interrupted: checkpoint,
    /// partial summary, `undex resume` continues.
    pub stop_after: Option<u64>,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunStatus {
    Completed,
    /// Stopped by a signal (its number), or by --stop-after (0).
    Interrupted(usize),
    Failed(Failure),
    /// An output could not be written (disk full, directory removed, ...): the message
    /// names the file. The last good checkpoint is kept, so `undex resume` can continue.
    OutputFailed(String),
}

impl RunStatus {
    /// The status as summary.json records it.
    pub fn summary_status(&self) -> summary::Status {
        match self {
            RunStatus::Completed => summary::Status::Completed,
            RunStatus::Interrupted(_) => summary::Status::Interrupted,
            RunStatus::Failed(_) => summary::Status::Failed,
            RunStatus::OutputFailed(_) => summary::Status::OutputFailed,
        }
    }
}

/// Result of a run: its status and the summary written to summary.json.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    pub status: RunStatus,
    pub summary: Summary,
    pub out_dir: PathBuf,
    /// What went wrong after a completed simulation (its analysis, its figures).
    pub problems: Vec<String>,
}

/// Errors that are not the simulation's: files that cannot be written, etc.
#[derive(Debug)]
pub struct RunError(pub String);

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<std::io::Error> for RunError {
    fn from(e: std::io::Error) -> Self {
        RunError(e.to_string())
    }
}

/// Run a case from t = 0 into a claimed output directory.
pub fn run_case(case: &Case, out: &mut OutputDir, opts: &RunOptions) -> Result<RunOutcome, RunError> {
    dispatch(case, out, opts, None)
}

/// Continue a run from its checkpoint.
pub fn resume_case(
    case: &Case,
    out: &mut OutputDir,
    opts: &RunOptions,
    checkpoint: Checkpoint,
) -> Result<RunOutcome, RunError> {
    dispatch(case, out, opts, Some(checkpoint))
}

fn dispatch(
    case: &Case,
    out: &mut OutputDir,
    opts: &RunOptions,
    checkpoint: Option<Checkpoint>,
) -> Result<RunOutcome, RunError> {
    // The one place where the dimension and geometry become types: each arm is a
    // monomorphised time loop.
    let work = || match (&case.layout, case.geometry()) {
        (Layout::Line(s), crate::case::schema::GeometryKind::Planar) => {
            run_with(case, s, out, opts, Planar::<1, _>::new(CubicSpline), SortedSweep::default(), checkpoint)
        }
        (Layout::Line(s), crate::case::schema::GeometryKind::Spherical) => {
            run_with(case, s, out, opts, Spherical, SortedSweep::default(), checkpoint)
        }
        (Layout::Line(_), crate::case::schema::GeometryKind::Axisymmetric) => {
            unreachable!("the case check refuses an axisymmetric case that is not 2D")
        }
        (Layout::Plane(s), crate::case::schema::GeometryKind::Axisymmetric) => {
            run_with(case, s, out, opts, Axisymmetric, CellList::<2>::default(), checkpoint)
        }
        (Layout::Plane(s), _) => {
            run_with(case, s, out, opts, Planar::<2, _>::new(CubicSpline), CellList::<2>::default(), checkpoint)
        }
        (Layout::Space(s), _) => {
            run_with(case, s, out, opts, Planar::<3, _>::new(CubicSpline), CellList::<3>::default(), checkpoint)
        }
    };
    // The run goes on a worker of its own pool (the default: one thread per core), so
    // that the step loop can keep the pool's other workers awake (`threads::KeepAwake`).
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = opts.threads {
        pool = pool.num_threads(n);
    }
    let threads = opts.threads.map_or_else(|| "the default number of".to_string(), |n| n.to_string());
    pool.build().map_err(|e| RunError(format!("cannot start {threads} threads: {e}")))?.install(work)
}

/// Mass, x momentum, kinetic and internal energy, then the other momentum components
/// (the 1D layout first, so that a 1D checkpoint's record keeps its meaning).
fn totals_vec(t: &Totals) -> Vec<f64> {
    let mut v = vec![t.mass, t.momentum[0], t.kinetic_energy, t.internal_energy];
    v.extend_from_slice(&t.momentum[1..]);
    v
}

/// The momentum of a totals vector: the number in 1D, the vector in 2D/3D.
fn momentum(v: &[f64]) -> Components {
    if v.len() == 4 {
        Components::One(v[1])
    } else {
        Components::Many([v[1]].iter().chain(&v[4..]).copied().collect())
    }
}

fn summary_totals(v: &[f64]) -> summary::Totals {
    summary::Totals {
        mass_kg: v[0],
        momentum_kg_m_s: momentum(v),
        kinetic_energy_j: v[2],
        internal_energy_j: v[3],
        total_energy_j: v[2] + v[3],
    }
}

struct Writer<'a> {
    case: &'a Case,
    dir: &'a Path,
}

impl Writer<'_> {
    /// The fields that profiles and snapshots write.
    fn fields<const D: usize>(&self) -> Vec<fields::Field<D>> {
        particle_fields(fields::mass(self.case.dimension(), self.case.geometry()))
    }

    /// Write profile `name` of the state at time `time` \[s\], a row per particle in
    /// `output_order`.
    fn profile<const D: usize>(
        &self,
        name: &str,
        time: f64,
        positions: &[[f64; D]],
        fields: &[FullStep<D>],
        state: &ParticleState<D>,
    ) -> std::io::Result<String> {
        let rel = format!("profiles/{name}.csv");
        let material_names = self.material_names();
        let particles = Particles { positions, fields, state, material_names: &material_names };
        write_atomic_with(&self.dir.join(&rel), |w| {
            write_profile(w, time, &self.fields(), &particles, &output_order(state))
        })?;
        Ok(rel)
    }

    /// Write snapshot `name` of the state at time `time` \[s\], the points in `output_order`.
    fn snapshot<const D: usize>(
        &self,
        name: &str,
        time: f64,
        positions: &[[f64; D]],
        fields: &[FullStep<D>],
        state: &ParticleState<D>,
    ) -> std::io::Result<String> {
        let rel = format!("snapshots/{name}.vtp");
        let material_names = self.material_names();
        let particles = Particles { positions, fields, state, material_names: &material_names };
        write_atomic_with(&self.dir.join(&rel), |w| {
            write_snapshot(w, &self.fields(), &particles, &output_order(state), time)
        })?;
        Ok(rel)
    }

    fn material_names(&self) -> Vec<&str> {
        self.case.materials.iter().map(|m| m.name.as_str()).collect()
    }

    /// Write probe line `k` of every `[[output.line]]`: the Shepard-interpolated fields at
    /// its points (NaN where no particle's kernel reaches the point), in columns named as
    /// the profiles' (`fields::names`). Not through the field table: the values are
    /// interpolated at points, not read from particles, and the columns have their own
    /// order (pressure before velocity).
    fn lines<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
        &self,
        sim: &Simulation<D, G, S>,
        k: usize,
        time: f64,
    ) -> std::io::Result<()> {
        let columns: Vec<&str> = ["distance_m"]
            .iter()
            .chain(&names::POSITION[..D])
            .chain(&[names::DENSITY, names::PRESSURE])
            .chain(names::velocity::<D>())
            .chain(&[names::SPECIFIC_ENERGY, "time_s"])
            .copied()
            .collect();
        for line in &self.case.lines {
            let path = self.dir.join(line.file(k));
            write_atomic_with(&path, |w| {
                writeln!(w, "{}", columns.join(","))?;
                for j in 0..line.points {
                    let p: [f64; D] = line.point(j);
                    let field = |f: Field| sim.interpolate(&p, f).unwrap_or(f64::NAN);
                    let s = if line.points > 1 { j as f64 / (line.points - 1) as f64 } else { 0.0 };
                    write!(w, "{:e}", s * line.length())?;
                    for x in p {
                        write!(w, ",{x:e}")?;
                    }
                    write!(w, ",{:e},{:e}", field(Field::Density), field(Field::Pressure))?;
                    for c in 0..D {
                        write!(w, ",{:e}", field(Field::Velocity(c)))?;
                    }
                    writeln!(w, ",{:e},{time:e}", field(Field::SpecificEnergy))?;
                }
                Ok(())
            })?;
        }
        Ok(())
    }

    fn collection(&self, snapshots: &[(f64, String)]) -> std::io::Result<()> {
        let entries: Vec<(f64, &str)> =
            snapshots.iter().map(|(t, p)| (*t, p.strip_prefix("snapshots/").unwrap_or(p))).collect();
        write_atomic_with(&self.dir.join("snapshots/particles.pvd"), |w| write_pvd(w, &entries))
    }

    fn gauges(&self, record: &RunRecord) -> std::io::Result<()> {
        let names: Vec<String> = self.case.gauges.iter().map(|g| g.name.clone()).collect();
        let interval = self.case.spec.output.gauge_interval_s.unwrap_or(self.case.end_time() / 5000.0);
        write_atomic_with(&self.dir.join("gauges.csv"), |w| {
            write_gauges(w, &names, &record.gauge_time, &record.gauge_pressure, interval)
        })
    }

    /// Write the profiles and snapshots due at the current time. The record counts an
    /// output time only once all its files are written, so a failed write is redone
    /// by a resume.
    fn due_outputs<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
        &self,
        sim: &Simulation<D, G, S>,
        record: &mut RunRecord,
        tol: f64,
    ) -> std::io::Result<()> {
        let times = &self.case.output_times;
        let out = &self.case.spec.output;
        while record.next_output < times.len() && sim.time() >= times[record.next_output] - tol {
            let k = record.next_output;
            let t = times[k];
            let (x, f, st) = (&sim.state.position, sim.current(), &sim.state);
            let profile =
                if out.profiles { Some(self.profile(&format!("profile_{k:04}"), t, x, f, st)?) } else { None };
            if out.snapshots {
                let snap = self.snapshot(&format!("particles_{k:04}"), t, x, f, st)?;
                let mut all = record.snapshots.clone();
                all.push((t, snap));
                self.collection(&all)?;
                record.snapshots = all;
            }
            self.lines(sim, k, t)?;
            if let Some(p) = profile {
                record.profiles.push((t, p));
            }
            record.next_output += 1;
        }
        Ok(())
    }

    /// Write the checkpoint of `sim`'s state and, in 2D/3D, of the anchor of its
    /// neighbour lists, in 1D of its outer pressure boundary (if any); `sampled`: the record holds a gauge sample of this state,
    /// which the checkpoint leaves out (resuming takes it again); `wall_time` is this
    /// segment's wall time so far \[s\].
    fn checkpoint<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
        &self,
        sim: &Simulation<D, G, S>,
        record: &RunRecord,
        sampled: bool,
        draw_figures: bool,
        wall_time: f64,
    ) -> std::io::Result<String> {
        let d = self.dir.join("checkpoint");
        std::fs::create_dir_all(&d).map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", d.display())))?;
        let mut c = Checkpoint::new(
            &self.case.path,
            &self.case.text,
            draw_figures,
            &sim.state,
            sim.neighbour_anchor(),
            sim.outer_boundary_state(),
            record,
        );
        if sampled {
            c.record.gauge_time.pop();
            for p in &mut c.record.gauge_pressure {
                p.pop();
            }
        }
        c.record.wall_time_before += wall_time;
        write_atomic(&self.dir.join(CHECKPOINT), &c.to_bytes())?;
        Ok(CHECKPOINT.to_string())
    }
}

/// Where a run keeps its checkpoint, relative to the output directory.
pub const CHECKPOINT: &str = "checkpoint/checkpoint.bin";

fn peak_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with("VmHWM:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<u64>().ok()? * 1024)
}

/// The order in which profiles and snapshots list the particles: the state's in 1D
/// (kept sorted along x), by id in 2D/3D, where the engine reorders the state along the
/// Morton curve at each rebuild of its neighbour lists; so a row or point is the same
/// particle in every output, in the order of the initial lattice.
fn output_order<const D: usize>(state: &ParticleState<D>) -> Vec<usize> {
    let mut order: Vec<usize> = (0..state.len()).collect();
    if D > 1 {
        order.sort_unstable_by_key(|&i| state.id[i]);
    }
    order
}

/// The simulation of `case`, whose `setup` is in D dimensions, in `geometry` with the
/// neighbour `search`, from `state` (`fresh`: a new run rather than one restored from a
/// checkpoint).
pub fn case_simulation<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    case: &Case,
    setup: &Setup<D>,
    geometry: G,
    search: S,
    state: ParticleState<D>,
    fresh: bool,
) -> Simulation<D, G, S> {
    let mut sim = Simulation::new(
        geometry,
        search,
        case.scheme.clone(),
        case.materials.clone(),
        setup.detonation.clone(),
        setup.boundaries.clone(),
        Some(setup.bounds),
        state,
        fresh,
    );
    if let Some(outer) = setup.outer_pressure {
        sim.set_outer_pressure(outer);
    }
    if let Some(surface) = &case.spec.free_surface {
        sim.set_body_acceleration(surface.body_acceleration::<D>());
    }
    sim
}

/// A fresh simulation of a 1D case in `geometry` (benchmarks, tools).
pub fn line_simulation<G: Geometry<1>>(case: &Case, geometry: G) -> Result<Simulation<1, G, SortedSweep>, String> {
    let line = case.line()?;
    Ok(case_simulation(case, line, geometry, SortedSweep::default(), ParticleState::new(&line.particles), true))
}

fn run_with<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    case: &Case,
    setup: &Setup<D>,
    out_dir: &mut OutputDir,
    opts: &RunOptions,
    geometry: G,
    search: S,
    checkpoint: Option<Checkpoint>,
) -> Result<RunOutcome, RunError> {
    let wall = Instant::now();
    let (mut sim, mut record, fresh) = restore_or_start(case, setup, geometry, search, checkpoint)?;
    let start_step = sim.step();
    let dir = prepare_output_dir(case, out_dir)?;
    let writer = Writer { case, dir };
    let ended = step_loop(case, opts, &writer, &mut sim, &mut record, fresh, &wall);
    let ending = what_happened(opts, &writer, &sim, &record, ended, &wall);
    let mut summary = build_summary(case, &mut sim, &record, &ending, start_step, &wall);
    let Ending { status, mut problems, .. } = ending;
    if status == RunStatus::Completed && opts.draw_figures && !case.spec.output.figures.is_empty() {
        summary.figures = Some(draw_figures(case, dir, &record, &summary, &mut problems));
    }
    write_summary(dir, &summary, &status)?;
    Ok(RunOutcome { status, summary, out_dir: dir.to_path_buf(), problems })
}

/// The simulation of a run and its record: restored from `checkpoint`, or new at t = 0
/// (then `true`: a fresh run).
fn restore_or_start<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    case: &Case,
    setup: &Setup<D>,
    geometry: G,
    search: S,
    checkpoint: Option<Checkpoint>,
) -> Result<(Simulation<D, G, S>, RunRecord, bool), RunError> {
    let Some(c) = checkpoint else {
        let record = RunRecord {
            gauge_pressure: vec![Vec::new(); case.gauges.len()],
            dt_range: (f64::INFINITY, 0.0),
            ..Default::default()
        };
        let state = ParticleState::new(&setup.particles);
        return Ok((case_simulation(case, setup, geometry, search, state, true), record, true));
    };
    let state = c.state::<D>().map_err(RunError)?;
    let mut sim = case_simulation(case, setup, geometry, search, state, false);
    // 2D/3D: the lists the interrupted run had, so that this one keeps and rebuilds
    // them at the same steps and sums in the same order.
    if let Some((x, h)) = c.neighbour_anchor::<D>() {
        sim.restore_neighbour_anchor(&x, &h).map_err(|e| RunError(format!("the checkpoint: {e}")))?;
    }
    // 1D: the outer pressure boundary as the interrupted run left it (the spherical
    // absorbing condition's last values, the work so far), so that this one continues
    // it and its boundary work covers the whole run.
    if let Some(b) = c.outer_boundary_state() {
        sim.restore_outer_boundary_state(b).map_err(|e| RunError(format!("the checkpoint: {e}")))?;
    }
    Ok((sim, c.record, false))
}

/// Take over the output directory: an earlier run's outputs go, the case as run is
/// written and the subdirectories made. Called once the run has started (threads up,
/// state allocated), so that a run that cannot start leaves the earlier outputs.
fn prepare_output_dir<'a>(case: &Case, out_dir: &'a mut OutputDir) -> Result<&'a Path, RunError> {
    out_dir
        .begin(case.name())
        .map_err(|e| RunError(format!("{}: cannot replace the earlier outputs: {e}", out_dir.path().display())))?;
    let dir = out_dir.path();
    let case_toml = dir.join("case.toml");
    if std::fs::read(&case_toml).ok().as_deref() != Some(case.text.as_bytes()) {
        write_atomic(&case_toml, case.text.as_bytes())?;
    }
    let subdirs: &[&str] =
        if case.lines.is_empty() { &["profiles", "snapshots"] } else { &["profiles", "snapshots", "lines"] };
    for sub in subdirs {
        let d = dir.join(sub);
        std::fs::create_dir_all(&d).map_err(|e| RunError(format!("{}: cannot create: {e}", d.display())))?;
    }
    Ok(dir)
}

/// How the step loop ended.
struct LoopEnd {
    status: RunStatus,
    /// The record holds a gauge sample of the current, not yet advanced, state (a
    /// checkpoint must not: resuming samples it again).
    sampled: bool,
    /// The checkpoint written last.
    checkpoint: Option<String>,
}

/// The time loop: at each step evaluate, sample the gauges, write the outputs due, stop
/// at the end (or the step limit), else step towards the next output time, then stop if
/// interrupted, or write a checkpoint if one is due.
fn step_loop<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    case: &Case,
    opts: &RunOptions,
    writer: &Writer,
    sim: &mut Simulation<D, G, S>,
    record: &mut RunRecord,
    fresh: bool,
    wall: &Instant,
) -> LoopEnd {
    let end = case.end_time();
    let tol = 1e-12 * end;
    let mut progress = Progress::new(&opts.label, sim.time(), end, opts.show_progress, opts.bar.clone());
    let mut gauges = GaugeSampler::new(case);
    let mut last_checkpoint = (sim.step(), sim.time());
    let mut checkpoint = None;
    let mut sampled = false;
    let _awake = undex_core::threads::KeepAwake::new();
    let status = loop {
        if let Err(f) = sim.evaluate() {
            break RunStatus::Failed(f);
        }
        if fresh && sim.step() == 0 {
            record.initial_totals = totals_vec(&sim.totals());
        }
        gauges.sample(case, sim, record);
        sampled = true;
        if let Err(e) = writer.due_outputs(sim, record, tol) {
            break RunStatus::OutputFailed(e.to_string());
        }
        if let Some(status) = end_reached(case, sim, tol) {
            break status;
        }
        let target = case.output_times.get(record.next_output).copied().unwrap_or(end).min(end);
        let dt = sim.step_towards(target);
        record.dt_range = (record.dt_range.0.min(dt), record.dt_range.1.max(dt));
        sampled = false;
        progress.update(sim.time(), sim.step(), dt);
        if let Some(status) = stop_requested(opts, sim.step()) {
            break status;
        }
        if checkpoint_due(opts.checkpoint_every, (sim.step(), sim.time()), last_checkpoint) {
            match writer.checkpoint(sim, record, false, opts.draw_figures, wall.elapsed().as_secs_f64()) {
                Ok(p) => checkpoint = Some(p),
                Err(e) => break RunStatus::OutputFailed(e.to_string()),
            }
            last_checkpoint = (sim.step(), sim.time());
        }
    };
    progress.finish();
    LoopEnd { status, sampled, checkpoint }
}

/// Samples the gauges' pressures into the record, at every step.
struct GaugeSampler<const D: usize> {
    /// Where each Lagrangian gauge's particle was last seen (re-sorts move it locally).
    index: Vec<usize>,
    points: Vec<[f64; D]>,
}

impl<const D: usize> GaugeSampler<D> {
    fn new(case: &Case) -> Self {
        GaugeSampler {
            index: case.gauges.iter().map(|g| g.particle.unwrap_or(0) as usize).collect(),
            points: case.gauges.iter().map(|g| std::array::from_fn(|k| g.position[k])).collect(),
        }
    }

    /// Sample the evaluated state of `sim`: a fixed gauge interpolates, a Lagrangian one
    /// reads its particle.
    fn sample<G: Geometry<D>, S: NeighbourSearch<D>>(
        &mut self,
        case: &Case,
        sim: &mut Simulation<D, G, S>,
        record: &mut RunRecord,
    ) {
        let start = Instant::now();
        record.gauge_time.push(sim.time());
        for (k, g) in case.gauges.iter().enumerate() {
            let p = match g.particle {
                None => sim.interpolate(&self.points[k], Field::Pressure).unwrap_or(f64::NAN),
                Some(id) => sim.current()[follow(&sim.state.id, id, &mut self.index[k])].pressure,
            };
            record.gauge_pressure[k].push(p);
        }
        sim.add_gauge_time(start.elapsed().as_secs_f64());
    }
}

/// `Completed` at the end time, `Failed` at the step limit before it; `None` while the
/// run goes on.
fn end_reached<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    case: &Case,
    sim: &Simulation<D, G, S>,
    tol: f64,
) -> Option<RunStatus> {
    let max_steps = case.spec.time.max_steps;
    if sim.time() >= case.end_time() - tol {
        Some(RunStatus::Completed)
    } else if sim.step() >= max_steps {
        Some(RunStatus::Failed(Failure {
            quantity: "step count".to_string(),
            problem: format!("reached time.max_steps = {max_steps} before the end time"),
            particle: None,
            step: sim.step(),
            time: sim.time(),
        }))
    } else {
        None
    }
}

/// `Interrupted` by a signal (its number) or by --stop-after at `step` (0).
fn stop_requested(opts: &RunOptions, step: u64) -> Option<RunStatus> {
    if let Some(flag) = &opts.interrupt {
        let sig = flag.load(Ordering::SeqCst);
        if sig != 0 {
            return Some(RunStatus::Interrupted(sig));
        }
    }
    opts.stop_after.is_some_and(|n| step >= n).then_some(RunStatus::Interrupted(0))
}

/// Whether a checkpoint is due at `now` (step, time \[s\]) after the one at `last`.
fn checkpoint_due(every: Option<CheckpointEvery>, now: (u64, f64), last: (u64, f64)) -> bool {
    match every {
        None => false,
        Some(CheckpointEvery::Steps(n)) => now.0 - last.0 >= n,
        Some(CheckpointEvery::SimulatedTime(t)) => now.1 - last.1 >= t,
    }
}

/// What the end of a run leaves for its summary.
struct Ending {
    status: RunStatus,
    failure: Option<summary::FailureInfo>,
    last_good: Option<summary::LastGood>,
    checkpoint: Option<String>,
    /// The case's analysis (of a completed run): its key numbers, or why it failed.
    analysis: Result<Option<crate::analysis::KeyNumbers>, String>,
    /// What went wrong besides the status (later output errors, the analysis).
    problems: Vec<String>,
}

impl Ending {
    /// The first output error decides the status (unless the simulation failed first);
    /// later ones are problems.
    fn output_error(&mut self, e: std::io::Error) {
        match self.status {
            RunStatus::Completed | RunStatus::Interrupted(_) => self.status = RunStatus::OutputFailed(e.to_string()),
            _ => self.problems.push(e.to_string()),
        }
    }
}

/// After the loop: the failure and its last good state, the gauges, the checkpoint of a
/// run that did not complete, the analysis of one that did.
fn what_happened<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    opts: &RunOptions,
    writer: &Writer,
    sim: &Simulation<D, G, S>,
    record: &RunRecord,
    ended: LoopEnd,
    wall: &Instant,
) -> Ending {
    let mut ending = Ending {
        status: ended.status,
        failure: None,
        last_good: None,
        checkpoint: ended.checkpoint,
        analysis: Ok(None),
        problems: Vec::new(),
    };
    if let RunStatus::Failed(f) = &ending.status {
        ending.failure = Some(failure_info(f));
        match write_last_good(writer, sim) {
            Ok(last_good) => ending.last_good = last_good,
            Err(e) => ending.output_error(e),
        }
    }
    if let Err(e) = writer.gauges(record) {
        ending.output_error(e);
    }
    if ending.status != RunStatus::Completed {
        // Interrupted: the state after the last step. Failed: still the state at the start
        // of the failing step. Output failed: the state whose outputs failed. A checkpoint
        // that cannot be written leaves the last good one in place.
        match writer.checkpoint(sim, record, ended.sampled, opts.draw_figures, wall.elapsed().as_secs_f64()) {
            Ok(p) => ending.checkpoint = Some(p),
            Err(e) => ending.output_error(e),
        }
    }
    if ending.status == RunStatus::Completed {
        ending.analysis = crate::analysis::analyse(writer.case, writer.dir, record);
        if let Err(e) = &ending.analysis {
            ending.problems.push(format!("the analysis failed: {e}"));
        }
        ending.checkpoint = None; // removed once the summary is written
    }
    if let RunStatus::OutputFailed(message) = &ending.status {
        if ending.checkpoint.is_none() {
            // not even the earlier one: a completed run keeps no checkpoint
            ending.checkpoint = writer.dir.join(CHECKPOINT).is_file().then(|| CHECKPOINT.to_string());
        }
        ending.failure = Some(summary::FailureInfo {
            message: message.clone(),
            quantity: "output".to_string(),
            problem: message.clone(),
            step: sim.step(),
            time_s: sim.time(),
            particle: None,
        });
    }
    ending
}

/// The simulation's failure as summary.json records it.
fn failure_info(f: &Failure) -> summary::FailureInfo {
    summary::FailureInfo {
        message: f.to_string(),
        quantity: f.quantity.clone(),
        problem: f.problem.clone(),
        step: f.step,
        time_s: f.time,
        particle: f.particle.as_ref().map(|p| summary::FailedParticle {
            index: p.index,
            id: p.id,
            material: p.material.clone(),
            position_m: p.position.clone(),
        }),
    }
}

/// Write the last good state of a failed run as a snapshot and a profile (`None`: it
/// failed before its first step).
fn write_last_good<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    writer: &Writer,
    sim: &Simulation<D, G, S>,
) -> std::io::Result<Option<summary::LastGood>> {
    let Some((x, fields, t, step)) = sim.last_good() else {
        return Ok(None);
    };
    let snapshot = writer.snapshot("last_good", t, x, fields, &sim.state)?;
    let profile = writer.profile("last_good", t, x, fields, &sim.state)?;
    Ok(Some(summary::LastGood { time_s: t, step, snapshot, profile }))
}

/// summary.json of the run (without its figures): the case, how it ended, its outputs,
/// conservation, gauge peaks, performance and provenance.
fn build_summary<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    case: &Case,
    sim: &mut Simulation<D, G, S>,
    record: &RunRecord,
    ending: &Ending,
    start_step: u64,
    wall: &Instant,
) -> Summary {
    let wall_time = record.wall_time_before + wall.elapsed().as_secs_f64();
    let final_totals = match ending.status {
        RunStatus::Completed | RunStatus::Interrupted(_) => sim.evaluate().ok().map(|_| totals_vec(&sim.totals())),
        RunStatus::Failed(_) | RunStatus::OutputFailed(_) => None,
    };
    let conservation =
        final_totals.and_then(|last| conservation::<D>(&record.initial_totals, &last, sim.boundary_work()));
    let listed = |files: &[(f64, String)]| -> Vec<summary::Output> {
        files.iter().map(|(t, p)| summary::Output { time_s: *t, path: p.clone() }).collect()
    };
    let mut summary = Summary {
        undex_version: env!("CARGO_PKG_VERSION").to_string(),
        case: summary::CaseInfo {
            name: case.name().to_string(),
            title: case.spec.case.title.clone(),
            file: case.path.display().to_string(),
            dimension: D,
            geometry: format!("{:?}", case.geometry()).to_lowercase(),
            detonation_model: case.spec.detonation.as_ref().map(|d| format!("{:?}", d.model).to_lowercase()),
            ambient_pressure_pa: case.ambient_pressure_pa,
        },
        status: ending.status.summary_status(),
        warnings: case.warnings.clone(),
        failure: ending.failure.clone(),
        last_good: ending.last_good.clone(),
        checkpoint: ending.checkpoint.clone(),
        particles: sim.len(),
        steps: sim.step(),
        end_time_s: case.end_time(),
        final_time_s: sim.time(),
        time_step_s: summary::TimeStepRange { min: finite(record.dt_range.0), max: finite(record.dt_range.1) },
        conservation,
        profiles: listed(&record.profiles),
        lines: line_outputs(case, record),
        snapshots: summary::Snapshots {
            collection: case.spec.output.snapshots.then(|| "snapshots/particles.pvd".to_string()),
            files: listed(&record.snapshots),
        },
        gauges_csv: "gauges.csv".to_string(),
        gauges: gauge_peaks::<D>(case, record),
        performance: performance(sim, start_step, wall_time, wall),
        machine: crate::machine::describe(),
        provenance: crate::provenance::describe(Some(&case.text)),
        key_numbers: None,
        analysis_error: None,
        figures: None,
        reanalysis: None,
        other: serde_json::Map::new(),
    };
    summary.set_analysis(ending.analysis.clone());
    summary
}

/// The conserved totals at the start and the end of a run, and their changes (`None`
/// when the start's totals are not of a D-dimensional run).
fn conservation<const D: usize>(
    initial: &[f64],
    last: &[f64],
    boundary_work: Option<f64>,
) -> Option<summary::Conservation> {
    if initial.len() != 3 + D {
        return None;
    }
    let e0 = initial[2] + initial[3];
    let e1 = last[2] + last[3];
    // An outer pressure boundary does work on the particles: the balance is
    // E1 − E0 − W_b (momentum is not conserved: the outside pushes).
    Some(summary::Conservation {
        initial: summary_totals(initial),
        last: summary_totals(last),
        relative_mass_change: finite((last[0] - initial[0]) / initial[0]),
        relative_energy_change: finite((e1 - e0) / e0.abs().max(f64::MIN_POSITIVE)),
        momentum_change_kg_m_s: if D == 1 {
            Components::One(last[1] - initial[1])
        } else {
            Components::Many([1].into_iter().chain(4..3 + D).map(|k| last[k] - initial[k]).collect())
        },
        boundary_work_j: boundary_work,
        relative_energy_balance: boundary_work.map(|w| (e1 - e0 - w) / e0.abs().max(f64::MIN_POSITIVE)),
    })
}

/// Each gauge and the peak of its pressure history.
fn gauge_peaks<const D: usize>(case: &Case, record: &RunRecord) -> Vec<summary::Gauge> {
    case.gauges
        .iter()
        .enumerate()
        .map(|(k, g)| {
            let p = &record.gauge_pressure[k];
            let (mut peak, mut peak_t) = (f64::NEG_INFINITY, f64::NAN);
            for (j, &v) in p.iter().enumerate() {
                if v > peak {
                    peak = v;
                    peak_t = record.gauge_time[j];
                }
            }
            summary::Gauge {
                name: g.name.clone(),
                kind: if g.particle.is_some() { "lagrangian" } else { "fixed" }.to_string(),
                position_m: if D == 1 { Components::One(g.position[0]) } else { Components::Many(g.position.clone()) },
                particle_id: g.particle,
                peak_pressure_pa: finite(peak),
                peak_time_s: finite(peak_t),
            }
        })
        .collect()
}

/// Each probe line and its files written so far.
fn line_outputs(case: &Case, record: &RunRecord) -> Vec<summary::Line> {
    case.lines
        .iter()
        .map(|l| summary::Line {
            name: l.name.clone(),
            from_m: l.from.clone(),
            to_m: l.to.clone(),
            points: l.points,
            files: (0..record.next_output)
                .map(|k| summary::Output { time_s: case.output_times[k], path: l.file(k) })
                .collect(),
        })
        .collect()
}

/// The speed of this segment of the run (from `start_step`, over `wall`'s time) and the
/// wall time of the whole run, `wall_time` \[s\].
fn performance<const D: usize, G: Geometry<D>, S: NeighbourSearch<D>>(
    sim: &Simulation<D, G, S>,
    start_step: u64,
    wall_time: f64,
    wall: &Instant,
) -> summary::Performance {
    let phase = sim.phase_times();
    let segment_steps = sim.step() - start_step;
    let segment_time = wall.elapsed().as_secs_f64();
    summary::Performance {
        wall_time_s: wall_time,
        threads: rayon::current_num_threads(),
        particle_steps_per_s: (sim.len() as f64 * segment_steps as f64) / segment_time.max(1e-9),
        pair_interactions_per_s: sim.pair_interactions() as f64 / segment_time.max(1e-9),
        phase_times_s: summary::PhaseTimes {
            predict_eos: phase.predict_eos,
            boundaries: phase.boundaries,
            neighbours: phase.neighbours,
            rates: phase.rates,
            integrate: phase.integrate,
            gauges: phase.gauges,
            outputs_and_rest: (segment_time - phase.total()).max(0.0),
        },
        peak_memory_bytes: peak_memory_bytes(),
    }
}

/// The case's figures of a completed run, or why there are none (then also a problem).
fn draw_figures(
    case: &Case,
    dir: &Path,
    record: &RunRecord,
    summary: &Summary,
    problems: &mut Vec<String>,
) -> summary::Figures {
    match crate::figures::case_figures(case, dir, record, summary) {
        Ok(files) => summary::Figures::Files(files),
        Err(e) => {
            problems.push(format!("the figures failed: {e}"));
            summary::Figures::Failed { error: e }
        }
    }
}

/// Write summary.json, last; a completed run then drops its checkpoint (`resume`
/// refuses it; summary.json says why).
fn write_summary(dir: &Path, summary: &Summary, status: &RunStatus) -> Result<(), RunError> {
    write_atomic(&dir.join("summary.json"), summary.to_text().as_bytes())?;
    if *status == RunStatus::Completed {
        let ck = dir.join("checkpoint");
        if ck.exists() {
            std::fs::remove_file(dir.join(CHECKPOINT)).or_else(ignore_missing)?;
            std::fs::remove_dir(&ck).or_else(ignore_missing)?;
        }
    }
    Ok(())
}

fn ignore_missing(e: std::io::Error) -> std::io::Result<()> {
    if e.kind() == std::io::ErrorKind::NotFound {
        Ok(())
    } else {
        Err(e)
    }
}

/// The index of the particle `id` in `ids`, searched outward from `hint` (particles move
/// only a few places at a re-sort); `hint` is updated.
fn follow(ids: &[u32], id: u32, hint: &mut usize) -> usize {
    let n = ids.len();
    for d in 0..n {
        for i in [hint.saturating_add(d), hint.wrapping_sub(d)] {
            if i < n && ids[i] == id {
                *hint = i;
                return i;
            }
        }
    }
    unreachable!("particle {id} is in the state")
}

/// A number for summary.json: `None` (null) where not finite.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}
