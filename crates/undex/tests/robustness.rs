//! The robustness promises, each tested: determinism, checkpoint/restart identity,
//! interruption by a signal, failure diagnostics.

mod common;
use common::*;
use std::path::Path;

const SLAB: &str = "cases/liu2003/tnt_slab_detonation/case.toml";

/// A short slab detonation: 400 particles, 3 µs, outputs every µs.
fn slab_args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<String> {
    let mut v: Vec<String> = ["run", case(SLAB).to_str().unwrap(), "--out", out, "--force", "-q", "--no-figures"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    v.extend(["--set", "region[0].particles=400", "--set", "time.end_s=3e-6"].iter().map(|s| s.to_string()));
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

fn run_owned(args: &[String]) -> std::process::Output {
    undex().args(args).output().unwrap()
}

/// All output files of two runs are byte-identical, except summary.json, which is
/// equal once timings, machine and checkpoint location are removed.
fn assert_same_outputs(a: &Path, b: &Path, skip_checkpoint: bool) {
    let fa: Vec<_> = files(a).into_iter().filter(|p| !(skip_checkpoint && p.starts_with("checkpoint"))).collect();
    let fb: Vec<_> = files(b).into_iter().filter(|p| !(skip_checkpoint && p.starts_with("checkpoint"))).collect();
    assert_eq!(fa, fb, "the same files");
    for f in &fa {
        // summary.json: compared below without timings; the marker names the run
        if f.as_os_str() == "summary.json" || f.as_os_str() == ".undex-output" {
            continue;
        }
        assert!(std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(), "{} differs", f.display());
    }
    assert_eq!(stable_summary(a), stable_summary(b));
}

/// Contract: the same input gives byte-identical outputs run to run and for 1 and 2
/// threads.
#[test]
fn outputs_are_identical_for_1_and_2_threads_and_run_to_run() {
    let d = temp_dir("determinism");
    let (a, b, c) = (d.join("a"), d.join("b"), d.join("c"));
    for (dir, t) in [(&a, "1"), (&b, "2"), (&c, "2")] {
        let o = run_owned(&slab_args(dir.to_str().unwrap(), &["--threads", t]));
        assert_ok(&o, "slab run");
    }
    assert_same_outputs(&a, &b, false);
    assert_same_outputs(&b, &c, false);
}

/// Contract: a run stopped and resumed from its checkpoint produces the same output
/// files, byte for byte, as the uninterrupted run.
#[test]
fn resumed_run_equals_uninterrupted_run() {
    let d = temp_dir("restart");
    let (full, part) = (d.join("full"), d.join("part"));
    assert_ok(&run_owned(&slab_args(full.to_str().unwrap(), &[])), "uninterrupted run");
    let steps = summary(&full)["steps"].as_u64().unwrap();
    let o = run_owned(&slab_args(part.to_str().unwrap(), &["--stop-after", &(steps / 2).to_string()]));
    assert_eq!(o.status.code(), Some(4), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(summary(&part)["status"], "interrupted");
    let o = run(&["resume", part.to_str().unwrap(), "-q"]);
    assert_ok(&o, "resume");
    assert_eq!(summary(&part)["status"], "completed");
    assert_same_outputs(&full, &part, true);
}

/// Contract: SIGINT writes a checkpoint and a partial summary marked "interrupted"
/// and exits with 128 + 2; the run then resumes to the same result.
#[test]
fn sigint_checkpoints_and_resumes() {
    let d = temp_dir("sigint");
    let (full, part) = (d.join("full"), d.join("part"));
    // Long enough to be interrupted: 2000 particles, 14 µs.
    let args = |out: &Path| {
        let mut a = slab_args(out.to_str().unwrap(), &[]);
        for v in a.iter_mut() {
            if v == "region[0].particles=400" {
                *v = "region[0].particles=2000".into();
            }
            if v == "time.end_s=3e-6" {
                *v = "time.end_s=14e-6".into();
            }
        }
        a
    };
    let mut child = undex().args(args(&part)).spawn().unwrap();
    // Wait for the run to be under way (its t = 0 profile exists), then interrupt.
    let t0 = std::time::Instant::now();
    while !part.join("profiles/profile_0001.csv").exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    unsafe_kill(child.id(), 2);
    let status = child.wait().unwrap();
    if status.code() == Some(0) {
        // The run finished before the signal arrived; nothing to test on this machine.
        eprintln!("run completed before SIGINT; skipping the resume check");
        return;
    }
    assert_eq!(status.code(), Some(130), "exit status after SIGINT");
    let s = summary(&part);
    assert_eq!(s["status"], "interrupted");
    assert!(part.join("checkpoint/checkpoint.bin").exists());
    assert_ok(&run(&["resume", part.to_str().unwrap(), "-q"]), "resume");
    assert_ok(&undex().args(args(&full)).output().unwrap(), "uninterrupted run");
    assert_same_outputs(&full, &part, true);
}

fn unsafe_kill(pid: u32, sig: i32) {
    let o = std::process::Command::new("kill").args([&format!("-{sig}"), &pid.to_string()]).output().unwrap();
    assert!(o.status.success(), "kill failed");
}

/// Contract: a time step below the floor stops the run with a message naming the
/// quantity, the particle, the step and the time; exit status 3; summary "failed" with
/// the last good state (snapshot and profile) and a checkpoint.
#[test]
fn failure_is_diagnosed_and_the_last_good_state_kept() {
    let d = temp_dir("failure");
    let (ok, out) = (d.join("ok"), d.join("fail"));
    assert_ok(&run_owned(&slab_args(ok.to_str().unwrap(), &[])), "reference run");
    // A floor above the smallest step the run needs (but below the first one).
    let floor = 1.5 * summary(&ok)["time_step_s"]["min"].as_f64().unwrap();
    let set = format!("scheme.min_time_step_s={floor:e}");
    let o = run_owned(&slab_args(out.to_str().unwrap(), &["--set", &set]));
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("time step")
            && err.contains("below the floor")
            && err.contains("particle index")
            && err.contains("at step"),
        "{err}"
    );
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    assert_eq!(s["failure"]["quantity"], "time step");
    assert!(s["failure"]["particle"]["position_m"].is_array());
    let snap = s["last_good"]["snapshot"].as_str().expect("a last good snapshot");
    assert!(out.join(snap).exists());
    assert!(out.join(s["last_good"]["profile"].as_str().unwrap()).exists());
    assert!(out.join("checkpoint/checkpoint.bin").exists());
}

/// Contract: a particle leaving the domain stops the run and names it.
#[test]
fn leaving_the_domain_is_diagnosed() {
    let d = temp_dir("domain");
    let out = d.join("run");
    // Artificial model: the free end expands at once; a domain ending 0.1 mm beyond the
    // charge is left within a few microseconds.
    let o = run_owned(&slab_args(
        out.to_str().unwrap(),
        &["--set", "detonation.model=artificial", "--set", "domain.x_max_m=0.1001"],
    ));
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    let s = summary(&out);
    assert_eq!(s["failure"]["quantity"], "position");
    assert!(s["failure"]["problem"].as_str().unwrap().contains("left the domain"));
    assert_eq!(s["failure"]["particle"]["material"], "tnt_liu2003");
}

/// A closed pipe ends the command quietly, as it does `cat` or `grep` (SIGPIPE at its
/// default): `undex materials` into a pipe whose reader has gone (`| head -1` once it has
/// its line). Before, the first print panicked ("failed printing to stdout: Broken pipe").
#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_a_listing_quietly() {
    use std::os::unix::process::ExitStatusExt;
    use std::process::Stdio;
    // The read end is closed before undex starts, so every print meets a pipe without a
    // reader. (Closing it after the spawn raced undex's first print: a fast child filled
    // the pipe's buffer first and exited 0.)
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let out = undex().arg("materials").stdout(writer).stderr(Stdio::piped()).output().expect("undex runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.signal(), Some(libc_sigpipe()), "{:?}: {stderr}", out.status);
}

/// SIGPIPE's number on Linux and the BSDs.
#[cfg(unix)]
fn libc_sigpipe() -> i32 {
    13
}

/// A write error other than a closed pipe is an error, not a silent success: `undex
/// reference taylor` into /dev/full (every write fails with "No space left on device")
/// exits 1 and says what failed. Before, it exited 0 with nothing written.
#[cfg(target_os = "linux")]
#[test]
fn a_failed_write_to_standard_output_is_an_error() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full opens");
    let out = undex().args(["reference", "taylor", "--time", "1e-5"]).stdout(full).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("standard output"), "{stderr}");
}
