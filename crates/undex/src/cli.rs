//! The command line.

use crate::case::{load_case, Case};
use crate::checkpoint::resumable;
use crate::exit_code::{EXIT_BAD_INPUT, EXIT_ERROR, EXIT_FAILED, EXIT_OK, EXIT_STOPPED};
use crate::output::dir::{Layout, OutputDir};
use crate::run::{resume_case, run_case, CheckpointEvery, InterruptFlag, RunOptions, RunStatus};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicUsize;
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "undex",
    version,
    about = "SPH simulation of high-explosive detonation and underwater explosion (SI units throughout)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// clap turns these doc comments into the --help text, which shows them literally: the unit
// brackets ([m]) and placeholders (<case name>) there are not rustdoc links or HTML.
#[allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]
#[derive(Subcommand)]
enum Command {
    /// Run a case file.
    Run {
        /// The case file (TOML).
        case: PathBuf,
        /// Output directory [default: runs/<case name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a case value, e.g. --set detonation.model=artificial --set region[0].particles=1000.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Replace an existing output directory.
        #[arg(long)]
        force: bool,
        /// Number of threads, 1 to 1024 [default: all cores].
        #[arg(long, value_parser = parse_threads, allow_hyphen_values = true)]
        threads: Option<usize>,
        /// Write a checkpoint every N steps ("500") or every T seconds of simulated time ("2e-6s").
        #[arg(long, value_name = "STEPS|SECONDSs", allow_hyphen_values = true)]
        checkpoint_every: Option<CheckpointEvery>,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
        /// Do not draw the case's figures.
        #[arg(long)]
        no_figures: bool,
        /// Stop after N steps as if interrupted (checkpoint written; exit status 4).
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        stop_after: Option<u64>,
    },
    /// Check a case file without running it.
    Check {
        case: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Continue an interrupted or checkpointed run in its output directory.
    Resume {
        /// The run's output directory.
        dir: PathBuf,
        /// Number of threads, 1 to 1024 [default: all cores].
        #[arg(long, value_parser = parse_threads, allow_hyphen_values = true)]
        threads: Option<usize>,
        /// Write a checkpoint every N steps ("500") or every T seconds of simulated time ("2e-6s").
        #[arg(long, value_name = "STEPS|SECONDSs", allow_hyphen_values = true)]
        checkpoint_every: Option<CheckpointEvery>,
        #[arg(long, short)]
        quiet: bool,
        /// Stop after N steps (counted from t = 0) as if interrupted.
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        stop_after: Option<u64>,
    },
    /// Redo a completed run's analysis and figures from its written outputs, without
    /// running it again: reads case.toml, gauges.csv and the profiles listed in
    /// summary.json, and rewrites summary.json's "analysis" and "key_numbers" (or
    /// "analysis_error") and "figures" (the rest is kept). gauges.csv keeps rows
    /// output.gauge_interval_s apart, so numbers taken from gauge histories may differ a
    /// little from the run's, which saw every step.
    Analyse {
        /// The run's output directory.
        dir: PathBuf,
        /// Do not draw the case's figures (summary.json's "figures" is left as it was).
        #[arg(long)]
        no_figures: bool,
    },
    /// Measure throughput on fixed inputs (particle-steps/s, pair interactions/s).
    Bench {
        /// sod, sod-scaling, slab, sphere, lattice3d or all.
        #[arg(default_value = "all")]
        which: String,
        /// Steps per run [default: 1500 for sod, 300 for sod-scaling, 5000 for slab, 6000 for sphere, 20 for lattice3d].
        #[arg(long, allow_hyphen_values = true)]
        steps: Option<u64>,
        /// Threads; give several as a comma list, e.g. 1,2 [default: 1,2].
        #[arg(long, value_delimiter = ',', value_parser = parse_threads, allow_hyphen_values = true)]
        threads: Vec<usize>,
        /// Print one JSON object per run instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Reproduce the seed paper: all its cases in both detonation models, with figures and a report.
    Reproduce {
        /// Output directory [default: runs/reproduce (runs/reproduce-quick with --quick)].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Coarse resolutions: seconds instead of a minute (not the paper's resolution).
        #[arg(long)]
        quick: bool,
        /// The study file: its jobs, their overrides and the claims' thresholds
        /// [default: studies/liu2003.toml, or the copy built into undex where there is none].
        #[arg(long, value_name = "FILE")]
        study: Option<PathBuf>,
        /// Replace an existing output directory.
        #[arg(long, conflicts_with = "continue_study")]
        force: bool,
        /// Finish an earlier study in the output directory (an interrupted one, or one whose
        /// runs were damaged): keep each run that completed the case as it would be run now
        /// (same --quick, the same overrides in the study file, same undex: summary.json
        /// provenance.case_sha256), resume each that
        /// has a checkpoint of that case, run the others again; then the report and figures.
        #[arg(long = "continue", id = "continue_study")]
        continue_study: bool,
        /// Runs at a time, 1 to 1024 [default: number of cores].
        #[arg(long, value_parser = parse_threads, allow_hyphen_values = true)]
        jobs: Option<usize>,
        #[arg(long, short)]
        quiet: bool,
    },
    /// Write an exact reference solution as CSV.
    Reference {
        #[command(subcommand)]
        which: ReferenceCommand,
    },
    /// List the built-in materials.
    Materials {
        /// Also the CJ state of each explosive's JWL set and E0, against its detonation velocity.
        #[arg(long)]
        cj: bool,
    },
}

#[allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]
#[derive(Subcommand)]
enum ReferenceCommand {
    /// The Taylor wave behind a planar CJ detonation (JWL products).
    Taylor {
        /// Time since initiation [s].
        #[arg(long, allow_hyphen_values = true)]
        time: f64,
        /// The explosive: a built-in one [default: tnt_liu2003], or, with --case, one of
        /// the case's materials [default: the case's explosive].
        #[arg(long)]
        material: Option<String>,
        /// Take the explosive from this case file (its own [materials] or a built-in it uses).
        #[arg(long)]
        case: Option<PathBuf>,
        /// End condition at the initiation plane: rigid-wall (symmetry) or free-end.
        #[arg(long, default_value = "rigid-wall")]
        end: String,
        /// Number of points, 2 to 1000000.
        #[arg(long, default_value_t = 1001, allow_hyphen_values = true)]
        points: usize,
        /// Extent of the output [m] (default 1.1 D t).
        #[arg(long, allow_hyphen_values = true)]
        x_max: Option<f64>,
        /// Output file (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The gas bubble of a spherical charge at depth: Keller–Miksis with the products on
    /// their JWL isentrope, beside Cole's similitude for TNT (period, maximum radius).
    Bubble {
        /// Charge mass [kg].
        #[arg(long, allow_hyphen_values = true)]
        mass_kg: f64,
        /// Depth of the charge below the surface [m]; p_inf = 101325 Pa + rho g Z.
        #[arg(long, allow_hyphen_values = true)]
        depth_m: f64,
        /// A built-in explosive.
        #[arg(long, default_value = "tnt_liu2003")]
        explosive: String,
        /// Where the products start, at the charge's density: constant-volume (e = E0) or
        /// cj (on the isentrope through the CJ state).
        #[arg(long, default_value = "constant-volume")]
        state: String,
        /// Distances [m] at which to give the bubble-pulse peak pressure (a comma list).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        gauge_m: Vec<f64>,
        /// Write bubble.csv (R, R', R'', p_B against t) and bubble.json (the table) here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write into an output directory that is not empty.
        #[arg(long)]
        force: bool,
    },
    /// Run a 1D case with the Lagrangian finite-difference hydrocode (staggered grid), the
    /// cross-code check of the SPH: gauges.csv and peaks.json (SI units).
    Hydrocode {
        /// The case file (TOML; 1D planar or spherical).
        case: PathBuf,
        /// Zone width [m] in every region [default: one zone per particle of the case];
        /// several, coarse to fine, as a comma list run a resolution study (e.g. 0.004,0.002,0.001).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        zone_m: Vec<f64>,
        /// Output directory [default: runs/<case name>-hydrocode].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Artificial viscosity: standard (quadratic + linear) or limited (Christensen limiter on the linear term).
        #[arg(long, default_value = "standard")]
        viscosity: String,
        /// Override a case value, as in `undex run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Write into an output directory that is not empty.
        #[arg(long)]
        force: bool,
    },
}

/// A thread (or job) count: a whole number from 1 to 1024.
fn parse_threads(s: &str) -> Result<usize, String> {
    match s.trim().parse::<i64>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n as usize),
        Ok(n) => Err(format!("{n} is out of range; allowed: 1 to 1024")),
        Err(_) => Err(format!("`{s}` is not a whole number; allowed: 1 to 1024")),
    }
}

fn install_signal_handlers() -> InterruptFlag {
    let flag: InterruptFlag = Arc::new(AtomicUsize::new(0));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        let _ = signal_hook::flag::register_usize(sig, flag.clone(), sig as usize);
    }
    flag
}

fn outcome_code(status: &RunStatus) -> i32 {
    match status {
        RunStatus::Completed => EXIT_OK,
        RunStatus::Failed(_) => EXIT_FAILED,
        RunStatus::Interrupted(0) => EXIT_STOPPED,
        RunStatus::Interrupted(sig) => 128 + *sig as i32,
        RunStatus::OutputFailed(_) => EXIT_ERROR,
    }
}

/// Report a finished `run` or `resume` and turn it into the process exit code.
fn finish(case: &Case, result: Result<crate::run::RunOutcome, impl std::fmt::Display>) -> i32 {
    match result {
        Ok(outcome) => {
            report(case, &outcome);
            for p in &outcome.problems {
                eprintln!("error: {}: {p}", case.name());
            }
            match outcome_code(&outcome.status) {
                EXIT_OK if !outcome.problems.is_empty() => EXIT_ERROR,
                code => code,
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            EXIT_ERROR
        }
    }
}

fn report(case: &Case, outcome: &crate::run::RunOutcome) {
    let s = &outcome.summary;
    match &outcome.status {
        RunStatus::Completed => eprintln!(
            "undex: {} completed: {} particles, {} steps, {:.2} s ({:.3e} particle-steps/s); outputs in {}",
            case.name(),
            s.particles,
            s.steps,
            s.performance.wall_time_s,
            s.performance.particle_steps_per_s,
            outcome.out_dir.display()
        ),
        RunStatus::Interrupted(_) => eprintln!(
            "undex: {} stopped at t = {:e} s (step {}); checkpoint written; continue with: undex resume {}",
            case.name(),
            s.final_time_s,
            s.steps,
            outcome.out_dir.display()
        ),
        RunStatus::Failed(f) => {
            eprintln!("undex: {} FAILED: {f}", case.name());
            if let Some(last) = &s.last_good {
                eprintln!(
                    "undex: last good state (t = {} s): {}",
                    serde_json::Value::from(last.time_s),
                    outcome.out_dir.join(&last.snapshot).display()
                );
            }
            eprintln!("undex: details in {}", outcome.out_dir.join("summary.json").display());
        }
        RunStatus::OutputFailed(e) => {
            eprintln!(
                "undex: {} stopped at t = {:e} s: an output could not be written: {e}",
                case.name(),
                s.final_time_s
            );
            if s.checkpoint.is_some() {
                eprintln!(
                    "undex: the last good checkpoint is kept; once the cause is fixed, continue with: undex resume {}",
                    outcome.out_dir.display()
                );
            }
        }
    }
}

/// What the check found questionable, on standard error.
fn print_warnings(case: &Case) {
    for w in &case.warnings {
        eprintln!("warning: {}: {w}", case.path.display());
    }
}

pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { EXIT_BAD_INPUT } else { EXIT_OK };
        }
    };
    match cli.command {
        Command::Run { case: case_path, out, set, force, threads, checkpoint_every, quiet, no_figures, stop_after } => {
            let case = match load_case(&case_path, &set) {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("error: {e}");
                    return EXIT_BAD_INPUT;
                }
            };
            print_warnings(&case);
            let dir = out.unwrap_or_else(|| Path::new("runs").join(case.name()));
            let mut out_dir = match OutputDir::create(&dir, force, Layout::Run, Some(&case_path)) {
                Ok(d) => d,
                Err(e) => {
                    eprintln!("error: {e}");
                    return e.exit_code();
                }
            };
            for f in &out_dir.foreign {
                eprintln!("undex: --force keeps {}: undex did not write it", dir.join(f).display());
            }
            let opts = RunOptions {
                threads,
                checkpoint_every,
                show_progress: !quiet,
                draw_figures: !no_figures,
                interrupt: Some(install_signal_handlers()),
                label: case.name().to_string(),
                bar: None,
                stop_after,
            };
            finish(&case, run_case(&case, &mut out_dir, &opts))
        }
        Command::Check { case, set } => match load_case(&case, &set) {
            Ok(c) => {
                print_warnings(&c);
                println!("{}: ok", case.display());
                println!("  case: {} ({:?}, {}D)", c.name(), c.geometry(), c.spec.case.dimension);
                if let Some(d) = &c.spec.case.description {
                    println!("  description: {}", d.trim());
                }
                println!("  particles: {}", c.particle_count());
                if let Some(note) = c.outer_boundary_note() {
                    println!("  {note}");
                }
                for (i, r) in c.spec.regions.iter().enumerate() {
                    let name = r.name.as_deref().map(|n| format!(" ({n})")).unwrap_or_default();
                    match &r.shape {
                        None => println!("  region[{i}]{name}: {} on [{}, {}] m", r.material, r.x_min(), r.x_max()),
                        Some(s) => println!("  region[{i}]{name}: {}, {:?}", r.material, s.kind),
                    }
                }
                for m in &c.materials {
                    let explosive = match (&m.eos, &m.explosive) {
                        (undex_core::eos::Eos::Jwl(j), Some(ex)) => format!(
                            ", explosive: D = {} m/s programmed, D_CJ = {:.1} m/s of its JWL set and E0",
                            ex.detonation_velocity,
                            undex_core::detonation::chapman_jouguet(j, ex.specific_energy).detonation_velocity
                        ),
                        _ => String::new(),
                    };
                    println!("  material: {} ({}{explosive})", m.name, m.eos.name());
                }
                println!(
                    "  end time: {:e} s, {} output times, {} gauges",
                    c.end_time(),
                    c.output_times.len(),
                    c.gauges.len()
                );
                EXIT_OK
            }
            Err(e) => {
                eprintln!("error: {e}");
                EXIT_BAD_INPUT
            }
        },
        Command::Resume { dir, threads, checkpoint_every, quiet, stop_after } => {
            let mut out_dir = match OutputDir::reopen(&dir) {
                Ok(d) => d,
                Err(e) => {
                    eprintln!("error: {e}");
                    return e.exit_code();
                }
            };
            let (case, ck) = match resumable(&dir) {
                Ok(r) => r,
                Err(e) => {
                    eprintln!("error: {e}");
                    return EXIT_BAD_INPUT;
                }
            };
            let on_disk = dir.join("case.toml");
            if std::fs::read(&on_disk).ok().as_deref() != Some(ck.case_text.as_bytes()) {
                eprintln!(
                    "undex: warning: {} is not the case stored in the checkpoint; resume runs the stored case \
                     (the one that was run) and writes it back to case.toml",
                    on_disk.display()
                );
            }
            let opts = RunOptions {
                threads,
                checkpoint_every,
                show_progress: !quiet,
                draw_figures: ck.draw_figures,
                interrupt: Some(install_signal_handlers()),
                label: case.name().to_string(),
                bar: None,
                stop_after,
            };
            eprintln!("undex: resuming {} from t = {:e} s (step {})", case.name(), ck.time(), ck.step());
            finish(&case, resume_case(&case, &mut out_dir, &opts, ck))
        }
        Command::Reproduce { out, quick, study, force, continue_study, jobs, quiet } => {
            // The study and every case it runs are checked before any directory is touched.
            let (study, cases) = match crate::reproduce::prepare(study.as_deref(), quick) {
                Ok(x) => x,
                Err(e) => {
                    eprintln!("error: {e}");
                    return crate::exit_code::EXIT_BAD_INPUT;
                }
            };
            if study.builtin {
                eprintln!(
                    "undex: no {} here: running the copy of it built into undex",
                    crate::reproduce::study::DEFAULT_STUDY
                );
            }
            let dir =
                out.unwrap_or_else(|| PathBuf::from(if quick { "runs/reproduce-quick" } else { "runs/reproduce" }));
            // --continue on a missing or empty directory is a new study
            let earlier = std::fs::read_dir(&dir).is_ok_and(|mut d| d.next().is_some());
            let claim = if continue_study && earlier {
                OutputDir::reopen_study(&dir)
            } else {
                OutputDir::create(&dir, force, Layout::Reproduce, None)
            };
            let mut out_dir = match claim {
                Ok(d) => d,
                Err(e) => {
                    eprintln!("error: {e}");
                    return e.exit_code();
                }
            };
            for f in &out_dir.foreign {
                eprintln!("undex: --force keeps {}: undex did not write it", dir.join(f).display());
            }
            crate::reproduce::command(
                &study,
                cases,
                &mut out_dir,
                quick,
                continue_study,
                jobs,
                !quiet,
                Some(install_signal_handlers()),
            )
        }
        Command::Analyse { dir, no_figures } => crate::analyse_cmd::command(&dir, !no_figures),
        Command::Bench { which, steps, threads, json } => crate::bench::command(&which, steps, &threads, json),
        Command::Reference { which: ReferenceCommand::Taylor { time, material, case, end, points, x_max, out } } => {
            use undex_core::reference::taylor_wave::TaylorEnd;
            let end = match end.as_str() {
                "rigid-wall" => TaylorEnd::RigidWall,
                "free-end" => TaylorEnd::FreeEnd,
                other => {
                    eprintln!("error: --end {other}: allowed: rigid-wall, free-end");
                    return EXIT_BAD_INPUT;
                }
            };
            let explosive = match &case {
                Some(path) => load_case(path, &[]).map_err(|e| e.to_string()).and_then(|c| {
                    crate::reference_cmd::case_explosive(&c, material.as_deref())
                        .map_err(|e| format!("{}: --material: {e}", path.display()))
                }),
                None => crate::reference_cmd::library_explosive(material.as_deref().unwrap_or("tnt_liu2003")),
            };
            let mut buf = Vec::new();
            if let Err(e) =
                explosive.and_then(|ex| crate::reference_cmd::taylor(&ex, time, end, points, x_max, &mut buf))
            {
                eprintln!("error: {e}");
                return EXIT_BAD_INPUT;
            }
            match out {
                Some(path) => match crate::output::write_atomic(&path, &buf) {
                    Ok(()) => EXIT_OK,
                    Err(e) => {
                        eprintln!("error: {e}");
                        EXIT_ERROR
                    }
                },
                None => {
                    use std::io::Write;
                    // A closed pipe ends the process by SIGPIPE (main.rs); any other
                    // write error (a full disk) is an error, not a silent success.
                    match std::io::stdout().write_all(&buf).and_then(|()| std::io::stdout().flush()) {
                        Ok(()) => EXIT_OK,
                        Err(e) => {
                            eprintln!("error: writing the table to standard output: {e}");
                            EXIT_ERROR
                        }
                    }
                }
            }
        }
        Command::Reference {
            which: ReferenceCommand::Bubble { mass_kg, depth_m, explosive, state, gauge_m, out, force },
        } => crate::bubble_cmd::command(mass_kg, depth_m, &explosive, &state, &gauge_m, out.as_deref(), force),
        Command::Reference { which: ReferenceCommand::Hydrocode { case, zone_m, out, viscosity, set, force } } => {
            crate::hydrocode_cmd::command(&case, &set, &zone_m, out.as_deref(), &viscosity, force)
        }
        Command::Materials { cj } => {
            for name in crate::materials::library_names() {
                let Some(Ok(m)) = crate::materials::library_material(name) else {
                    continue;
                };
                println!("{name:24} {}", m.description.as_deref().unwrap_or_default());
                if let Some(src) = &m.source {
                    println!("{:24}   source: {}", "", src.trim());
                }
                if let Some(notes) = &m.notes {
                    println!("{:24}   notes: {}", "", notes.trim());
                }
                if let (true, Ok(ex)) = (cj && m.explosive.is_some(), crate::reference_cmd::library_explosive(name)) {
                    println!("{:24}   {}", "", crate::reference_cmd::cj_line(&ex));
                }
            }
            EXIT_OK
        }
    }
}
