//! summary.json of a run, as typed structs: `undex run` and `undex resume` write it,
//! `undex analyse`, `undex reproduce` and the CLI read it back. A key renamed here is a
//! compile error in every reader, not a missing number in a report.
//!
//! The fields of each struct are in alphabetical order: the order summary.json has
//! always had (it was written from a `serde_json::Value`, whose maps are sorted).
//! Numbers that can be missing or not finite are `Option<f64>` (null in the file).
//! Reading accepts older summaries: a missing optional field is `None`, a missing
//! list empty, and keys this undex does not know are kept aside (`Summary::other`).

use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;

/// summary.json of one run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Summary {
    pub case: CaseInfo,
    /// The checkpoint to resume from, relative to the run directory.
    pub checkpoint: Option<String>,
    /// Null when the run failed (no final state to total).
    pub conservation: Option<Conservation>,
    pub end_time_s: f64,
    pub failure: Option<FailureInfo>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub figures: Option<Figures>,
    pub final_time_s: f64,
    #[serde(default)]
    pub gauges: Vec<Gauge>,
    pub gauges_csv: String,
    /// The case's analysis (`crate::analysis`): one of its key-number structs, or
    /// `{"error": ...}`; read with [`Summary::key_numbers_as`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key_numbers: Option<Value>,
    pub last_good: Option<LastGood>,
    #[serde(default)]
    pub lines: Vec<Line>,
    pub machine: Machine,
    pub particles: usize,
    pub performance: Performance,
    #[serde(default)]
    pub profiles: Vec<Output>,
    pub provenance: Provenance,
    /// Written by `undex analyse`: who redid the analysis, and when.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reanalysis: Option<Provenance>,
    pub snapshots: Snapshots,
    pub status: Status,
    pub steps: u64,
    pub time_step_s: TimeStepRange,
    pub undex_version: String,
    #[serde(default)]
    pub warnings: Vec<String>,
    /// Keys this undex does not write (a summary of another version), kept as they
    /// were when `undex analyse` rewrites the summary.
    #[serde(flatten)]
    pub other: serde_json::Map<String, Value>,
}

impl Summary {
    /// The key numbers as the analysis that wrote them (`None`: no analysis, its error,
    /// or numbers of another kind).
    pub fn key_numbers_as<T: serde::de::DeserializeOwned>(&self) -> Option<T> {
        self.key_numbers.as_ref().and_then(|v| T::deserialize(v).ok())
    }

    /// The text of summary.json (pretty-printed, as it has always been).
    pub fn to_text(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary serialises")
    }
}

/// Read a run's summary.json.
pub fn read(path: &Path) -> Result<Summary, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_slice(&bytes).map_err(|e| format!("{}: not a run's summary: {e}", path.display()))
}

/// How a run ended (`crate::run::RunStatus` without its details).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Completed,
    Interrupted,
    Failed,
    OutputFailed,
}

impl Status {
    /// The name summary.json gives it.
    pub fn name(self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Interrupted => "interrupted",
            Status::Failed => "failed",
            Status::OutputFailed => "output_failed",
        }
    }
}

/// The case as run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseInfo {
    pub ambient_pressure_pa: f64,
    pub detonation_model: Option<String>,
    pub dimension: usize,
    pub file: String,
    pub geometry: String,
    pub name: String,
    pub title: Option<String>,
}

/// A number in 1D, a vector in 2D/3D (momenta, gauge positions).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Components {
    One(f64),
    Many(Vec<f64>),
}

/// What went wrong: the simulation's failure or an output that could not be written.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FailureInfo {
    pub message: String,
    pub particle: Option<FailedParticle>,
    pub problem: String,
    pub quantity: String,
    pub step: u64,
    pub time_s: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FailedParticle {
    pub id: u32,
    pub index: usize,
    pub material: String,
    pub position_m: Vec<f64>,
}

/// The last good state of a failed run, written as a snapshot and a profile.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LastGood {
    pub profile: String,
    pub snapshot: String,
    pub step: u64,
    pub time_s: f64,
}

/// Conserved totals at the start and at the end.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Conservation {
    /// The work of an outer pressure boundary on the particles (1D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary_work_j: Option<f64>,
    #[serde(rename = "final")]
    pub last: Totals,
    pub initial: Totals,
    pub momentum_change_kg_m_s: Components,
    /// (E1 − E0 − W_b)/|E0| with an outer pressure boundary.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relative_energy_balance: Option<f64>,
    pub relative_energy_change: Option<f64>,
    pub relative_mass_change: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Totals {
    pub internal_energy_j: f64,
    pub kinetic_energy_j: f64,
    pub mass_kg: f64,
    pub momentum_kg_m_s: Components,
    pub total_energy_j: f64,
}

/// The figures of a run: their files, or why there are none.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Figures {
    Files(Vec<String>),
    Failed { error: String },
}

/// A gauge and its peak.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Gauge {
    /// "fixed" or "lagrangian".
    pub kind: String,
    pub name: String,
    pub particle_id: Option<u32>,
    pub peak_pressure_pa: Option<f64>,
    pub peak_time_s: Option<f64>,
    pub position_m: Components,
}

/// A probe line and its files.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Line {
    #[serde(default)]
    pub files: Vec<Output>,
    pub from_m: Vec<f64>,
    pub name: String,
    pub points: usize,
    pub to_m: Vec<f64>,
}

/// An output file at a time, its path relative to the run directory.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Output {
    pub path: String,
    pub time_s: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshots {
    /// The ParaView collection (null when the case writes no snapshots).
    pub collection: Option<String>,
    #[serde(default)]
    pub files: Vec<Output>,
}

/// The smallest and largest time step taken (null before any step).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TimeStepRange {
    pub max: Option<f64>,
    pub min: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Performance {
    pub pair_interactions_per_s: f64,
    pub particle_steps_per_s: f64,
    pub peak_memory_bytes: Option<u64>,
    pub phase_times_s: PhaseTimes,
    pub threads: usize,
    pub wall_time_s: f64,
}

/// Wall time of each phase of the time step in this segment of the run \[s\].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PhaseTimes {
    pub boundaries: f64,
    pub gauges: f64,
    pub integrate: f64,
    pub neighbours: f64,
    pub outputs_and_rest: f64,
    pub predict_eos: f64,
    pub rates: f64,
}

/// The machine a run used (`crate::machine`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Machine {
    pub arch: String,
    pub cores: usize,
    pub cpu: Option<String>,
    pub os: String,
}

/// Where a result comes from (`crate::provenance`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Provenance {
    /// SHA-256 of the case as run (absent in a re-analysis' provenance).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case_sha256: Option<String>,
    pub date_utc: String,
    pub git_commit: String,
    /// Null where the build could not tell.
    pub git_dirty: Option<bool>,
    pub rustc: String,
    pub undex_version: String,
}
