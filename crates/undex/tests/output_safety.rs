//! Outputs and checkpoints that cannot be lost, mixed or forged (README, "When things go
//! wrong"). Each promise is tested on scratch directories under the system temp dir
//! only — never on a real home or root directory.
//!
//! * `--force` refuses the working directory, its parents, the case file's directory
//!   and directories undex did not write; it removes only what undex writes, and only
//!   once the new run has started;
//! * an output directory is locked for the whole run: a second run or a resume is
//!   refused naming the holder, and of two runs started at once exactly one runs;
//! * damaged checkpoints (bit flips anywhere, truncation) are refused with exit status
//!   2, never resumed and never a panic; a completed run keeps no checkpoint and is not
//!   resumed;
//! * an output that cannot be written stops the run with exit status 1, a summary that
//!   says why and a checkpoint from which `resume` finishes the run byte-identically;
//!   temporary files of a killed run are removed;
//! * every CSV loads in a standard CSV reader; an analysis failure is an error.

mod common;
use common::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const SLAB: &str = "cases/liu2003/tnt_slab_detonation/case.toml";
const MARKER: &str = ".undex-output";

/// `undex run` of the slab (400 particles, 3 µs, outputs every µs) into `out`.
fn slab(out: &Path, extra: &[&str]) -> Command {
    let mut c = undex();
    c.arg("run").arg(case(SLAB)).arg("--out").arg(out).args(["-q", "--no-figures"]);
    c.args(["--set", "region[0].particles=400", "--set", "time.end_s=3e-6"]);
    c.args(extra);
    c
}

fn output(mut c: Command) -> Output {
    c.output().expect("the undex binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_refused(o: &Output, words: &[&str], what: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{what}: exit status; stderr: {err}");
    assert!(!err.contains("panicked"), "{what}: panicked: {err}");
    for w in words {
        assert!(err.contains(w), "{what}: the message lacks `{w}`: {err}");
    }
}

/// Every file under `dir` (hidden ones included) with its content.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    files(dir).into_iter().map(|f| (f.clone(), std::fs::read(dir.join(&f)).unwrap())).collect()
}

/// All files of two runs are byte-identical, except summary.json (equal once timings
/// are removed) and the marker (it names the run).
fn assert_same_outputs(a: &Path, b: &Path) {
    let skip = |p: &PathBuf| p.starts_with("checkpoint") || p.as_os_str() == MARKER;
    let (ta, tb) = (tree(a), tree(b));
    let fa: Vec<_> = ta.keys().filter(|p| !skip(p)).collect();
    let fb: Vec<_> = tb.keys().filter(|p| !skip(p)).collect();
    assert_eq!(fa, fb, "the same files");
    for f in fa {
        if f.as_os_str() != "summary.json" {
            assert!(ta[f] == tb[f], "{} differs", f.display());
        }
    }
    assert_eq!(stable_summary(a), stable_summary(b));
}

/// Contract: `--force` never clears the working directory, one of its parents, the
/// directory of the case file, or a directory that is not an undex output — and
/// changes nothing when it refuses.
#[test]
fn force_refuses_protected_and_foreign_directories() {
    let scratch = temp_dir("force-guard");
    let work = scratch.join("work");
    std::fs::create_dir_all(work.join("sub")).unwrap();
    std::fs::copy(case(SLAB), work.join("case.toml")).unwrap();
    std::fs::write(work.join("sub/keep.txt"), b"precious\n").unwrap();
    let foreign = scratch.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("thesis.tex"), b"chapter 1\n").unwrap();
    let before = tree(&scratch);

    let run_in = |cwd: &Path, case_file: &str, out: &str, force: bool| {
        let mut c = undex();
        c.current_dir(cwd).args(["run", case_file, "--out", out, "-q", "--no-figures"]);
        c.args(["--set", "region[0].particles=100", "--set", "time.end_s=1e-7"]);
        if force {
            c.arg("--force");
        }
        output(c)
    };
    let sub = work.join("sub");
    assert_refused(&run_in(&sub, "../case.toml", ".", true), &["--force", "working directory"], "--out . --force");
    assert_refused(&run_in(&sub, "../case.toml", "..", true), &["--force", "working directory"], "--out .. --force");
    let w = work.to_str().unwrap();
    let case_file = work.join("case.toml");
    assert_refused(&run_in(&scratch, case_file.to_str().unwrap(), w, true), &["case file"], "--out <case dir> --force");
    let f = foreign.to_str().unwrap();
    assert_refused(
        &run_in(&scratch, case_file.to_str().unwrap(), f, true),
        &["not an undex output"],
        "foreign --force",
    );
    assert_refused(&run_in(&scratch, case_file.to_str().unwrap(), f, false), &["not empty", "--force"], "foreign");
    assert_eq!(tree(&scratch), before, "a refused run changed the scratch directories");
}

/// Contract: `--force` over an earlier run removes what undex wrote there (stale
/// temporary files included) and keeps everything else, saying so.
#[test]
fn force_replaces_only_what_undex_wrote() {
    let d = temp_dir("force-owned");
    let out = d.join("run");
    assert_ok(&output(slab(&out, &[])), "first run");
    std::fs::write(out.join("notes.txt"), b"my notes\n").unwrap();
    std::fs::write(out.join("profiles/mine.txt"), b"mine\n").unwrap();
    std::fs::write(out.join("profiles/profile_9999.csv"), b"x_m\n").unwrap();
    std::fs::write(out.join(".summary.json.tmp-99999"), b"{").unwrap();
    let o = output(slab(&out, &["--force", "--set", "region[0].particles=200"]));
    assert_ok(&o, "--force run");
    assert!(stderr(&o).contains("keeps") && stderr(&o).contains("notes.txt"), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("notes.txt")).unwrap(), b"my notes\n");
    assert_eq!(std::fs::read(out.join("profiles/mine.txt")).unwrap(), b"mine\n");
    assert!(!out.join("profiles/profile_9999.csv").exists(), "an earlier run's profile is removed");
    assert!(!out.join(".summary.json.tmp-99999").exists(), "a stale temporary file is removed");
    assert_eq!(summary(&out)["particles"], 200);
}

/// Contract: the earlier outputs go only once the new run has started: a run that
/// cannot start its threads (1024 under a 400 MB address-space limit) exits 1 and leaves
/// them byte for byte; into a new directory it leaves no directory behind.
///
/// Under the limit the threads' stacks and allocator arenas race the main thread for the
/// last megabytes: now and then (seen once in a full test run on a 2-core machine) a small
/// allocation of the main thread fails first and the process aborts on a signal before
/// undex can report anything. That is the allocator's limit, not the behaviour tested:
/// such a start is tried again, up to 5 times, and the outputs are checked after every
/// try. Into a new directory an aborted try leaves the directories it made (a process
/// killed by a signal cannot remove them; the retry, finding them, would not either):
/// they are removed before the next try.
#[cfg(target_os = "linux")]
#[test]
fn a_run_that_fails_to_start_changes_nothing() {
    let d = temp_dir("fail-start");
    let out = d.join("run");
    assert_ok(&output(slab(&out, &[])), "first run");
    let before = tree(&out);
    // `made`: what the run would create, removed after an aborted try (a process killed
    // by a signal cannot clean up; what is tested is a start that fails and says so).
    let limited = |out: &Path, extra: &str, made: Option<&Path>| {
        let exe = env!("CARGO_BIN_EXE_undex");
        for _ in 0..5 {
            let mut c = Command::new("/bin/sh");
            c.arg("-c").arg("ulimit -v 400000; exec \"$0\" \"$@\"").arg(exe);
            c.arg("run").arg(case(SLAB)).arg("--out").arg(out);
            c.args(["-q", "--no-figures", "--threads", "1024", "--set", "region[0].particles=400"]);
            if !extra.is_empty() {
                c.arg(extra);
            }
            let o = output(c);
            if o.status.code().is_some() {
                return o;
            }
            if extra == "--force" {
                assert_eq!(tree(out), before, "an aborted start changed the earlier outputs");
            }
            if let Some(made) = made.filter(|m| m.exists()) {
                std::fs::remove_dir_all(made).unwrap();
            }
        }
        panic!("five starts under the limit all aborted on a signal");
    };
    let o = limited(&out, "--force", None);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("threads"), "{}", stderr(&o));
    assert_eq!(tree(&out), before, "the earlier outputs changed");
    let fresh = d.join("new/deeper");
    let o = limited(&fresh, "", Some(&d.join("new")));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(!d.join("new").exists(), "the directories created for the run are removed again");
}

/// Contract: a running run holds its output directory: `run --force` and `resume` on it
/// are refused naming the holder's pid, and the run's own files stay its own.
#[test]
fn a_running_output_directory_is_locked() {
    let d = temp_dir("lock");
    let out = d.join("run");
    // long enough to be caught running: 2000 particles, 14 µs (seconds)
    let mut first = slab(&out, &["--set", "region[0].particles=2000", "--set", "time.end_s=14e-6"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while !std::fs::read_to_string(out.join(MARKER)).unwrap_or_default().contains("pid") {
        assert!(t0.elapsed() < Duration::from_secs(60), "the run did not start");
        std::thread::sleep(Duration::from_millis(5));
    }
    let pid = format!("pid {}", first.id());
    let o = output(slab(&out, &["--force"]));
    let still_running = first.try_wait().unwrap().is_none();
    if still_running {
        assert_refused(&o, &["in use", &pid], "run --force on a running run");
        let o = run(&["resume", out.to_str().unwrap(), "-q"]);
        assert_refused(&o, &["in use", &pid], "resume of a running run");
        let _ = Command::new("kill").args(["-2", &first.id().to_string()]).status();
    } else {
        eprintln!("the first run finished before the second started; the lock was not exercised");
    }
    let status = first.wait().unwrap();
    assert!(matches!(status.code(), Some(0) | Some(130)), "the first run: {status:?}");
    assert_eq!(summary(&out)["particles"], 2000, "summary.json is the first run's");
    assert!(std::fs::read_to_string(out.join("case.toml")).unwrap().contains("particles = 2000"));
}

/// Contract: of two runs started at the same instant into one new directory, exactly
/// one runs; the other is refused (20 tries).
#[test]
fn of_two_simultaneous_runs_exactly_one_runs() {
    let d = temp_dir("race");
    for k in 0..20 {
        let out = d.join(format!("run_{k}"));
        let spawn = || slab(&out, &[]).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
        let (a, b) = (spawn(), spawn());
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        let codes = [a.status.code(), b.status.code()];
        assert!(
            codes == [Some(0), Some(2)] || codes == [Some(2), Some(0)],
            "try {k}: exit statuses {codes:?}; stderr: {} / {}",
            stderr(&a),
            stderr(&b)
        );
        assert_eq!(summary(&out)["status"], "completed");
    }
}

/// A run stopped after `steps` steps, with its checkpoint.
fn stopped_run(name: &str, steps: &str) -> PathBuf {
    let out = temp_dir(name).join("run");
    let o = output(slab(&out, &["--stop-after", steps]));
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    out
}

/// Contract: a checkpoint with a single bit flipped anywhere (every header byte and 200
/// places in the data), cut short or extended is refused with exit status 2 and a
/// message, never a panic, and nothing in the directory changes; the intact one resumes.
#[test]
fn damaged_checkpoints_are_refused() {
    let out = stopped_run("bitflip", "50");
    let path = out.join("checkpoint/checkpoint.bin");
    let good = std::fs::read(&path).unwrap();
    let before = tree(&out);
    let mut offsets: Vec<usize> = (0..24).collect();
    offsets.extend((0..200).map(|k| 24 + k * (good.len() - 25) / 199));
    let mut variants: Vec<(String, Vec<u8>)> = offsets
        .iter()
        .map(|&i| {
            let mut b = good.clone();
            b[i] ^= 1 << (i % 8);
            (format!("bit {} of byte {i}", i % 8), b)
        })
        .collect();
    variants.push(("truncated".into(), good[..good.len() - 7].to_vec()));
    variants.push(("extended".into(), [good.as_slice(), b"extra"].concat()));
    variants.push(("empty".into(), Vec::new()));
    for (what, bytes) in &variants {
        std::fs::write(&path, bytes).unwrap();
        let o = run(&["resume", out.to_str().unwrap(), "-q"]);
        assert_refused(&o, &[], what);
        let err = stderr(&o).replace(path.to_str().unwrap(), "<file>");
        assert!(
            ["damaged checkpoint", "not an undex checkpoint", "is not supported"].iter().any(|w| err.contains(w)),
            "{what}: the message does not say the checkpoint is damaged: {err}"
        );
    }
    std::fs::write(&path, &good).unwrap();
    assert_eq!(tree(&out), before, "a refused resume changed the directory");
    assert_ok(&run(&["resume", out.to_str().unwrap(), "-q"]), "resume from the intact checkpoint");
}

/// Contract: a completed run keeps no checkpoint (even with --checkpoint-every), and
/// `resume` of it is refused ("already completed") without touching its outputs.
#[test]
fn a_completed_run_is_not_resumed() {
    let out = temp_dir("completed").join("run");
    assert_ok(&output(slab(&out, &["--checkpoint-every", "100"])), "run");
    assert!(!out.join("checkpoint").exists(), "a completed run keeps no checkpoint");
    assert!(summary(&out)["checkpoint"].is_null());
    let before = tree(&out);
    for extra in [&[][..], &["--stop-after", "5"][..]] {
        let mut args = vec!["resume", out.to_str().unwrap(), "-q"];
        args.extend(extra);
        assert_refused(&run(&args), &["already completed"], "resume of a completed run");
    }
    assert_eq!(tree(&out), before);
}

/// Contract: an output that cannot be written (here a directory standing where the
/// profile at 2 µs goes) stops the run with exit status 1 naming the file, a summary
/// "output_failed" and a checkpoint; once the cause is gone, `resume` finishes the run
/// with outputs byte-identical to an uninterrupted run. Temporary files of a killed run
/// are removed by the resume.
#[test]
fn an_output_that_cannot_be_written_stops_the_run_resumably() {
    let full = temp_dir("io-full").join("run");
    assert_ok(&output(slab(&full, &[])), "uninterrupted run");
    let part = stopped_run("io-part", "50");
    let blocker = part.join("profiles/profile_0002.csv");
    std::fs::create_dir_all(blocker.join("in_the_way")).unwrap();
    std::fs::write(part.join(".gauges.csv.tmp-99999"), b"t").unwrap();
    std::fs::write(part.join("profiles/.profile_0001.csv.tmp-99999"), b"x").unwrap();
    let o = run(&["resume", part.to_str().unwrap(), "-q"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("profile_0002.csv") && stderr(&o).contains("undex resume"), "{}", stderr(&o));
    let s = summary(&part);
    assert_eq!(s["status"], "output_failed");
    assert!(s["failure"]["message"].as_str().unwrap().contains("profile_0002.csv"));
    assert!(part.join("checkpoint/checkpoint.bin").is_file(), "the checkpoint is kept");
    assert!(
        !part.join(".gauges.csv.tmp-99999").exists() && !part.join("profiles/.profile_0001.csv.tmp-99999").exists()
    );
    std::fs::remove_dir_all(&blocker).unwrap();
    assert_ok(&run(&["resume", part.to_str().unwrap(), "-q"]), "resume once the cause is gone");
    assert_same_outputs(&full, &part);
}

/// Contract: every CSV undex writes loads in a standard CSV reader (the `csv` crate,
/// strict about field counts): the same number of fields in every row as in the header.
#[test]
fn every_csv_loads_in_a_standard_reader() {
    let out = temp_dir("csv").join("run");
    let mut c = undex();
    c.arg("run").arg(case("cases/liu2003/tnt_slab_in_water/case.toml")).arg("--out").arg(&out);
    c.args(["-q", "--no-figures", "--set", "region[0].particles=50", "--set", "region[1].grading.growth=1.05"]);
    c.args(["--set", "region[1].grading.first_spacing_m=2e-3", "--set", "region[1].grading.max_spacing_m=2e-2"]);
    c.args(["--set", "time.end_s=2e-5", "--set", "time.output_times_s=[1e-5]"]);
    assert_ok(&output(c), "slab in water");
    let csvs: Vec<PathBuf> = files(&out).into_iter().filter(|f| f.extension().is_some_and(|e| e == "csv")).collect();
    assert!(csvs.len() >= 3, "{csvs:?}");
    for f in &csvs {
        let mut r = csv::ReaderBuilder::new().flexible(false).from_path(out.join(f)).unwrap();
        let width = r.headers().unwrap().len();
        let mut rows = 0;
        for rec in r.records() {
            let rec = rec.unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            assert_eq!(rec.len(), width, "{}", f.display());
            rows += 1;
        }
        assert!(width >= 2 && rows > 0, "{}: {width} columns, {rows} rows", f.display());
    }
}

/// Contract: a run whose analysis fails (a Noh analysis on the Sod case) reports it on
/// standard error and exits 1; summary.json keeps the error, and no key numbers.
#[test]
fn an_analysis_failure_is_an_error() {
    let out = temp_dir("analysis").join("run");
    let mut c = undex();
    c.arg("run").arg(case("cases/verification/sod_shock_tube/case.toml")).arg("--out").arg(&out);
    c.args(["-q", "--no-figures", "--set", "analysis.kind=noh"]);
    let o = output(c);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("analysis failed"), "{}", stderr(&o));
    let s = summary(&out);
    assert!(s["analysis_error"].as_str().is_some_and(|e| e.contains("inflow")), "{s}");
    assert!(s.get("key_numbers").is_none(), "{s}");
}
