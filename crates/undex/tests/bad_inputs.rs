//! Bad input must be refused cleanly: a message naming the file (and the field and line
//! where known), exit status 2, no panic, nothing written.
//!
//! * every `tests/inputs/bad/*.toml` fixture is refused with exit status 2, no panic
//!   text, its path in the message, every `# expect:` line of its header a substring of
//!   stderr (with the path taken out, so that an expectation cannot match the file
//!   name), `<path>:<n>:` in stderr where it has a `# line: <n>`, and within
//!   `# max-seconds:` (default 10; run under a 2 GiB address-space limit on Linux);
//! * every `tests/inputs/good/*.toml` passes `undex check`;
//! * `--set` errors, unreadable paths, and `run` on bad input or into a non-empty
//!   output directory;
//! * a deterministic fuzz test: mutated versions of the good files never make
//!   `undex check` panic, hang or exit with anything but 0 or 2.
//!
//! The crate has no library target, so everything goes through the binary.

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

const EXIT_BAD_INPUT: i32 = 2;

fn inputs(kind: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/inputs").join(kind)
}

fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

/// A fresh, empty directory under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().subsec_nanos();
    let d = std::env::temp_dir().join(format!(
        "undex-test-{tag}-{}-{nanos}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    fs::create_dir_all(&d).unwrap();
    d
}

struct Outcome {
    /// Exit status; None when killed by a signal or by the timeout.
    code: Option<i32>,
    timed_out: bool,
    stdout: String,
    stderr: String,
    elapsed: Duration,
}

impl Outcome {
    fn panicked(&self) -> bool {
        let all = format!("{}{}", self.stdout, self.stderr);
        all.contains("panicked") || all.contains("RUST_BACKTRACE") || all.contains("stack backtrace")
    }
    fn describe(&self) -> String {
        let status = if self.timed_out {
            format!("timed out after {:.1} s", self.elapsed.as_secs_f64())
        } else {
            match self.code {
                Some(c) => format!("exit {c}"),
                None => "killed by a signal".to_string(),
            }
        };
        // the panic message without its backtrace
        let mut err = self.stderr.split("stack backtrace:").next().unwrap_or("").trim().to_string();
        if err.len() > 600 {
            let mut cut = 600;
            while !err.is_char_boundary(cut) {
                cut -= 1;
            }
            err.truncate(cut);
            err.push_str(" […]");
        }
        format!("{status}; stderr: {err}")
    }
}

fn read_all(mut r: impl Read + Send + 'static) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut buf = Vec::new();
        let _ = r.read_to_end(&mut buf);
        String::from_utf8_lossy(&buf).into_owned()
    })
}

/// Run `undex args…` in `cwd`, killing it after `timeout`. With `mem_limit_kib` (Linux)
/// the address space is limited, so a check that allocates before refusing a huge
/// particle count aborts instead of exhausting the machine.
fn undex_in(cwd: Option<&Path>, args: &[&std::ffi::OsStr], timeout: Duration, mem_limit_kib: Option<u64>) -> Outcome {
    let exe = env!("CARGO_BIN_EXE_undex");
    let mut cmd = match mem_limit_kib {
        Some(kib) if cfg!(target_os = "linux") && Path::new("/bin/sh").exists() => {
            let mut c = Command::new("/bin/sh");
            c.arg("-c").arg(format!("ulimit -v {kib} 2>/dev/null; exec \"$0\" \"$@\"")).arg(exe);
            c
        }
        _ => Command::new(exe),
    };
    cmd.args(args).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped());
    if let Some(d) = cwd {
        cmd.current_dir(d);
    }
    let start = Instant::now();
    let mut child = cmd.spawn().expect("cannot start the undex binary");
    let out = read_all(child.stdout.take().unwrap());
    let err = read_all(child.stderr.take().unwrap());
    let mut timed_out = false;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            timed_out = true;
            break child.wait().unwrap();
        }
        std::thread::sleep(Duration::from_millis(1));
    };
    let elapsed = start.elapsed();
    Outcome {
        code: if timed_out { None } else { status.code() },
        timed_out,
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
        elapsed,
    }
}

fn undex<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Outcome {
    let a: Vec<&std::ffi::OsStr> = args.iter().map(|s| s.as_ref()).collect();
    undex_in(None, &a, Duration::from_secs(30), None)
}

/// A fixture's header: `# tests:` (what it tests), `# expect:` (substrings of stderr,
/// matched with the file's path taken out so that they cannot match the file name),
/// `# line:` (stderr names `<path>:<line>:`) and `# max-seconds:`.
struct Header {
    tests: Option<String>,
    expects: Vec<String>,
    line: Option<usize>,
    max_seconds: f64,
}

fn header(text: &str) -> Header {
    let mut h = Header { tests: None, expects: Vec::new(), line: None, max_seconds: 10.0 };
    for line in text.lines() {
        if let Some(t) = line.strip_prefix("# tests:") {
            h.tests = Some(t.trim().to_string());
        } else if let Some(e) = line.strip_prefix("# expect:") {
            h.expects.push(e.trim().to_string());
        } else if let Some(n) = line.strip_prefix("# line:") {
            h.line = Some(n.trim().parse().expect("# line: takes a line number"));
        } else if let Some(s) = line.strip_prefix("# max-seconds:") {
            h.max_seconds = s.trim().parse().expect("# max-seconds: takes a number");
        }
    }
    h
}

/// What is wrong with a run that should have been refused: exit status 2, no panic,
/// the file named, every expected substring in stderr (without the file's path),
/// within `max_seconds`.
fn refusal_problems(out: &Outcome, path_text: &str, expects: &[String], max_seconds: f64) -> Vec<String> {
    let mut p = Vec::new();
    if out.code == Some(0) {
        let e: Vec<String> = expects.iter().map(|e| format!("`{e}`")).collect();
        p.push(format!("accepted (exit 0); it should be refused with a message containing {}", e.join(", ")));
        return p;
    }
    if out.code != Some(EXIT_BAD_INPUT) {
        p.push(format!("exit status is not {EXIT_BAD_INPUT}"));
    }
    if out.panicked() {
        p.push("it panicked".to_string());
    }
    if !out.stderr.contains(path_text) {
        p.push(format!("the message does not name the file {path_text}"));
    }
    let message = out.stderr.replace(path_text, "<file>");
    for e in expects {
        if !message.contains(e.as_str()) {
            p.push(format!("the message lacks `{e}`"));
        }
    }
    if out.elapsed.as_secs_f64() > max_seconds {
        p.push(format!("took {:.2} s (at most {max_seconds} s)", out.elapsed.as_secs_f64()));
    }
    p
}

#[test]
fn bad_inputs_are_refused_with_a_clear_message() {
    let files = toml_files(&inputs("bad"));
    assert!(files.len() >= 50, "expected the fixtures in {}", inputs("bad").display());
    let mut failures = Vec::new();
    for f in &files {
        let text = String::from_utf8_lossy(&fs::read(f).unwrap()).into_owned();
        let h = header(&text);
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        if h.tests.is_none() || h.expects.is_empty() {
            failures.push(format!("{name}: the fixture needs a `# tests:` line and at least one `# expect:` line"));
            continue;
        }
        // 2 GiB of address space: far more than a refusal needs, far less than the
        // huge particle counts some fixtures ask for.
        let out = undex_in(
            None,
            &["check".as_ref(), f.as_os_str()],
            Duration::from_secs_f64(h.max_seconds.max(10.0) + 20.0),
            Some(2 << 20),
        );
        let path_text = f.display().to_string();
        let mut problems = refusal_problems(&out, &path_text, &h.expects, h.max_seconds);
        if let Some(n) = h.line {
            if out.code != Some(0) && !out.stderr.contains(&format!("{path_text}:{n}:")) {
                problems.push(format!("the message does not give the line as {path_text}:{n}:"));
            }
        }
        if !problems.is_empty() {
            failures.push(format!(
                "{name} ({}): {}\n    got: {}",
                h.tests.unwrap(),
                problems.join("; "),
                out.describe()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad inputs are not refused as they should be:\n\n{}\n",
        failures.len(),
        files.len(),
        failures.join("\n\n")
    );
}

#[test]
fn good_inputs_pass_the_check() {
    let files = toml_files(&inputs("good"));
    assert!(!files.is_empty());
    let mut failures = Vec::new();
    for f in &files {
        let out = undex(&["check".as_ref(), f.as_os_str()]);
        if out.code != Some(0) || out.panicked() || !out.stdout.contains(": ok") {
            failures.push(format!("{}: {}", f.display(), out.describe()));
        }
    }
    assert!(failures.is_empty(), "good inputs refused:\n{}", failures.join("\n"));
}

#[test]
fn set_errors_are_refused_with_a_clear_message() {
    let one_region = inputs("good").join("minimal.toml");
    let slab = inputs("good").join("tnt_slab_artificial.toml");
    let cases: &[(&Path, &str, &[&str])] = &[
        (&one_region, "novalue", &["--set novalue", "expected key=value"]),
        (&one_region, "region[5].x_min_m=1", &["--set region[5].x_min_m=1", "region", "index 5 is out of range"]),
        (&one_region, "region.5.x_min_m=1", &["index 5 is out of range"]),
        (&slab, "region[water].particles=1", &["no `region` entry is named `water`; the names are `TNT`"]),
        (&slab, "region[TNT]=1", &["a whole table cannot be replaced"]),
        (&one_region, "=1", &["empty key"]),
        (&one_region, "region[0]=1", &["a whole table cannot be replaced"]),
        (&one_region, "case.name.x=1", &["`name` is a value"]),
        (&one_region, "gauge[0].name=x", &["the case has no `gauge` array"]),
        (&one_region, "region[0].densty_kg_m3=1", &["unknown field `densty_kg_m3`", "modified by --set"]),
        (&one_region, "time.end_s=-1", &["time.end_s", "must be > 0"]),
        (&one_region, "time.end_s=nan", &["time.end_s", "finite"]),
        (&one_region, "time.end_s=\"soon\"", &["time.end_s"]),
        (&slab, "detonation.model=fake", &["unknown variant `fake`", "modified by --set"]),
        // keys that split into no key at all
        (&one_region, ".=1", &["--set .=1"]),
        (&one_region, "[]=1", &["--set []=1"]),
        (&one_region, "..=1", &["--set ..=1"]),
    ];
    let mut failures = Vec::new();
    for (file, set, expects) in cases {
        let out = undex(&["check".as_ref(), file.as_os_str(), "--set".as_ref(), set.as_ref()]);
        let expects: Vec<String> = expects.iter().map(|s| s.to_string()).collect();
        let problems = refusal_problems(&out, &file.display().to_string(), &expects, 10.0);
        if !problems.is_empty() {
            failures.push(format!("--set {set}: {}\n    got: {}", problems.join("; "), out.describe()));
        }
    }
    assert!(failures.is_empty(), "--set errors not refused as they should be:\n\n{}\n", failures.join("\n\n"));
}

#[test]
fn unreadable_paths_are_refused() {
    let dir = temp_dir("unreadable");
    let missing = dir.join("no_such_case.toml");
    let mut failures = Vec::new();
    for (path, what) in [(&missing, "a missing file"), (&dir, "a directory")] {
        let out = undex(&["check".as_ref(), path.as_os_str()]);
        let problems =
            refusal_problems(&out, &path.display().to_string(), &["cannot read the case file".to_string()], 10.0);
        if !problems.is_empty() {
            failures.push(format!("{what}: {}\n    got: {}", problems.join("; "), out.describe()));
        }
    }
    // no case at all: a usage error, also status 2
    let out = undex(&["check"]);
    if out.code != Some(EXIT_BAD_INPUT) || out.panicked() {
        failures.push(format!("`undex check` without a file: {}", out.describe()));
    }
    fs::remove_dir_all(&dir).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// Names of the entries of a directory, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn run_on_bad_input_creates_no_output() {
    let tmp = temp_dir("run-bad");
    let bad = inputs("bad");
    let mut failures = Vec::new();
    // fixtures refused since the first version (so no simulation can start here)
    let fixtures = [
        "toml_unclosed_table.toml",
        "unknown_key_region.toml",
        "nan_end_time.toml",
        "regions_overlap.toml",
        "explosive_without_detonation.toml",
        "particles_too_many.toml",
        "dimension_2.toml",
    ];
    for (i, name) in fixtures.iter().enumerate() {
        let case = bad.join(name);
        // with --out
        let out_dir = tmp.join(format!("out_{i}"));
        let o = undex_in(
            Some(&tmp),
            &[
                "run".as_ref(),
                case.as_os_str(),
                "--out".as_ref(),
                out_dir.as_os_str(),
                "-q".as_ref(),
                "--no-figures".as_ref(),
            ],
            Duration::from_secs(30),
            Some(2 << 20),
        );
        let problems = refusal_problems(&o, &case.display().to_string(), &[], 10.0);
        if !problems.is_empty() {
            failures.push(format!("run {name} --out: {}; got: {}", problems.join("; "), o.describe()));
        }
        if out_dir.exists() {
            failures.push(format!("run {name} --out created {}", out_dir.display()));
        }
        // without --out: the default is runs/<name> below the working directory
        let o = undex_in(
            Some(&tmp),
            &["run".as_ref(), case.as_os_str(), "-q".as_ref(), "--no-figures".as_ref()],
            Duration::from_secs(30),
            Some(2 << 20),
        );
        if o.code != Some(EXIT_BAD_INPUT) || o.panicked() {
            failures.push(format!("run {name}: {}", o.describe()));
        }
    }
    // a --set error on a good case: nothing is written either
    let out_dir = tmp.join("out_set");
    let good = inputs("good").join("minimal.toml");
    let o = undex_in(
        Some(&tmp),
        &[
            "run".as_ref(),
            good.as_os_str(),
            "--set".as_ref(),
            "novalue".as_ref(),
            "--out".as_ref(),
            out_dir.as_os_str(),
            "-q".as_ref(),
        ],
        Duration::from_secs(30),
        None,
    );
    if o.code != Some(EXIT_BAD_INPUT) || o.panicked() || out_dir.exists() {
        failures.push(format!("run --set novalue: {} (output directory exists: {})", o.describe(), out_dir.exists()));
    }
    let left = listing(&tmp);
    if !left.is_empty() {
        failures.push(format!("runs on bad input left {left:?} in {}", tmp.display()));
    }
    fs::remove_dir_all(&tmp).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn run_refuses_a_non_empty_output_directory() {
    let tmp = temp_dir("run-nonempty");
    let out_dir = tmp.join("out");
    fs::create_dir_all(out_dir.join("sub")).unwrap();
    fs::write(out_dir.join("keep.txt"), b"precious results\n").unwrap();
    fs::write(out_dir.join("sub/deep.csv"), b"t,p\n0,1\n").unwrap();
    let good = inputs("good").join("minimal.toml");
    let o = undex(&[
        "run".as_ref(),
        good.as_os_str(),
        "--out".as_ref(),
        out_dir.as_os_str(),
        "-q".as_ref(),
        "--no-figures".as_ref(),
    ]);
    let mut failures = Vec::new();
    if o.code != Some(EXIT_BAD_INPUT) || o.panicked() {
        failures.push(format!("run into a non-empty directory: {}", o.describe()));
    }
    if !o.stderr.contains(&out_dir.display().to_string()) || !o.stderr.contains("--force") {
        failures.push(format!(
            "the message should name {} and suggest --force; got: {}",
            out_dir.display(),
            o.stderr.trim()
        ));
    }
    if listing(&out_dir) != ["keep.txt", "sub"] || listing(&out_dir.join("sub")) != ["deep.csv"] {
        failures.push(format!("the directory was changed: {:?}", listing(&out_dir)));
    }
    if fs::read(out_dir.join("keep.txt")).unwrap() != b"precious results\n"
        || fs::read(out_dir.join("sub/deep.csv")).unwrap() != b"t,p\n0,1\n"
    {
        failures.push("the files in the directory were changed".to_string());
    }
    // --out naming an existing file: refused, the file untouched
    let file = tmp.join("a_file");
    fs::write(&file, b"not a directory\n").unwrap();
    let o = undex(&[
        "run".as_ref(),
        good.as_os_str(),
        "--out".as_ref(),
        file.as_os_str(),
        "-q".as_ref(),
        "--no-figures".as_ref(),
    ]);
    if o.code != Some(EXIT_BAD_INPUT) || o.panicked() || fs::read(&file).unwrap() != b"not a directory\n" {
        failures.push(format!("run --out <existing file>: {}", o.describe()));
    }
    fs::remove_dir_all(&tmp).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------- fuzzing

/// SplitMix64: small, deterministic, good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

/// Numbers that stress the checks. Magnitudes between 1e-12 and 1e-4 are left out on
/// purpose: as spacings they would give legal but huge particle sets (slow, not bugs).
const NUMBERS: &[&str] = &[
    "nan",
    "+nan",
    "-nan",
    "inf",
    "+inf",
    "-inf",
    "0",
    "0.0",
    "-0.0",
    "-1",
    "1",
    "2",
    "-1.5",
    "0.5",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "1e-308",
    "5e-324",
    "2.5e-320",
    "9223372036854775807",
    "-9223372036854775808",
    "9223372036854775808",
    "18446744073709551616",
    "100000000000",
    "4294967296",
    "1e20",
    "-1e20",
    "1e-15",
    "1e-300",
    "1_000",
    "0x10",
    "0o7",
    "0b1",
    "1e",
    ".5",
    "5.",
    "01",
    "1__0",
    "true",
    "\"1.0\"",
    "[]",
    "{}",
    "1979-05-27",
];

const STRINGS: &[&str] = &[
    "",
    " ",
    "cylindrical",
    "spherical",
    "planar",
    "fake",
    "real",
    "artificial",
    "slow",
    "ramp_beta",
    "wall",
    "free",
    "symmetry",
    "min",
    "max",
    "left",
    "point",
    "plane",
    "summation",
    "constant",
    "price2008",
    "jwl",
    "ideal_gas",
    "water_polynomial",
    "tnt_liu2003",
    "water_liu2003",
    "ideal_gas_gamma_1.4",
    "my_tnt",
    "my_water",
    "granite",
    "é",
    "../../x",
    "a\\\"b",
    "sod",
    "noh",
    "profiles",
    "contours",
];

const JUNK_LINES: &[&str] = &[
    "[[region]]",
    "[region]",
    "[case]",
    "[time]",
    "[[boundary]]",
    "[[gauge]]",
    "[detonation]",
    "[[detonation.initiation]]",
    "[materials.x]",
    "[materials.x.parameters]",
    "[region.grading]",
    "[scheme.viscosity]",
    "[domain]",
    "[output]",
    "[analysis]",
    "x = 1",
    "= 1",
    "x =",
    "\"",
    "'",
    "[",
    "]]",
    "[[",
    "a.b.c = 1",
    "region = 5",
    "case = \"x\"",
    "name = \"dup\"",
    "particles = 0",
    "material = \"tnt_liu2003\"",
    "kind = \"symmetry\"",
    "side = \"min\"",
    "position_m = 0.0",
    "x_min_m = 0.0",
    "x_max_m = 0.0",
    "é = 1",
    "\u{0}",
    "\t\t",
    "\r",
    "#",
    "[[]]",
    "[.]",
    "x = [1, 2",
    "x = { a = 1",
    "x = \"\"\"",
    "x = '''",
    "geometry = \"spherical\"",
    "dimension = 2",
];

const SPECIAL: &[&str] = &[
    "é", "µ", "→", "\u{0}", "\u{feff}", "\t", "\r", "\n", "\"", "'", "[", "]", "=", "#", "\\", "{", "}", ",", ".", "-",
    "+", " ",
];

/// A random number, avoiding the slow middle range of spacings (see NUMBERS).
fn random_number(rng: &mut Rng) -> String {
    match rng.below(4) {
        0 => rng.pick(NUMBERS).to_string(),
        1 => rng.below(1001).to_string(),
        _ => {
            let sign = if rng.below(3) == 0 { "-" } else { "" };
            let mantissa = 1.0 + rng.below(9000) as f64 / 1000.0;
            let exp = *rng.pick(&[-300i32, -30, -20, -15, 0, 0, 1, 2, 3, 20, 100, 300]);
            format!("{sign}{mantissa}e{exp}")
        }
    }
}

/// Byte ranges of the numbers in `text` (a digit run after `=`, `[`, `,` or a space).
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = (text[i].is_ascii_digit() || text[i] == b'-' || text[i] == b'+')
            && i > 0
            && matches!(text[i - 1], b' ' | b'=' | b'[' | b',');
        if starts {
            let mut j = i;
            while j < text.len() && (text[j].is_ascii_alphanumeric() || matches!(text[j], b'.' | b'-' | b'+' | b'_')) {
                j += 1;
            }
            if text[i..j].iter().any(|b| b.is_ascii_digit()) {
                spans.push((i, j));
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    spans
}

/// Byte ranges of the contents of the basic strings in `text`.
fn string_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut open = None;
    for (i, &b) in text.iter().enumerate() {
        if b == b'\n' {
            open = None;
        } else if b == b'"' {
            match open {
                None => open = Some(i + 1),
                Some(s) => {
                    spans.push((s, i));
                    open = None;
                }
            }
        }
    }
    spans
}

fn lines_of(text: &[u8]) -> Vec<Vec<u8>> {
    text.split(|&b| b == b'\n').map(|l| l.to_vec()).collect()
}

fn join_lines(lines: &[Vec<u8>]) -> Vec<u8> {
    lines.join(&b'\n')
}

/// One random mutation of `text`; returns its description.
fn mutate(rng: &mut Rng, text: &mut Vec<u8>) -> String {
    let n = text.len().max(1);
    match rng.below(12) {
        0 => {
            let i = rng.below(n).min(text.len().saturating_sub(1));
            let bit = 1u8 << rng.below(8);
            if let Some(b) = text.get_mut(i) {
                *b ^= bit;
            }
            format!("flip bit {bit:#04x} of byte {i}")
        }
        1 => {
            let i = rng.below(n).min(text.len().saturating_sub(1));
            let c = *rng.pick(b"=[]{}\"'#.,\\-+0123456789eE \t\nxz_");
            if let Some(b) = text.get_mut(i) {
                *b = c;
            }
            format!("byte {i} := {:?}", c as char)
        }
        2 => {
            let mut lines = lines_of(text);
            let i = rng.below(lines.len());
            lines.remove(i);
            *text = join_lines(&lines);
            format!("delete line {}", i + 1)
        }
        3 => {
            let mut lines = lines_of(text);
            let i = rng.below(lines.len());
            let l = lines[i].clone();
            lines.insert(i, l);
            *text = join_lines(&lines);
            format!("duplicate line {}", i + 1)
        }
        4 => {
            let mut lines = lines_of(text);
            let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
            lines.swap(i, j);
            *text = join_lines(&lines);
            format!("swap lines {} and {}", i + 1, j + 1)
        }
        5..=7 => {
            let spans = number_spans(text);
            if spans.is_empty() {
                return "no number to replace".to_string();
            }
            let (a, b) = *rng.pick(&spans);
            let v = random_number(rng);
            let old = String::from_utf8_lossy(&text[a..b]).into_owned();
            text.splice(a..b, v.bytes());
            format!("number {old} at byte {a} := {v}")
        }
        8 => {
            let i = rng.below(n + 1).min(text.len());
            text.truncate(i);
            format!("truncate at byte {i}")
        }
        9 => {
            let mut lines = lines_of(text);
            let i = rng.below(lines.len() + 1);
            let junk = *rng.pick(JUNK_LINES);
            lines.insert(i, junk.as_bytes().to_vec());
            *text = join_lines(&lines);
            format!("insert line {:?} before line {}", junk, i + 1)
        }
        10 => {
            let spans = string_spans(text);
            if spans.is_empty() {
                return "no string to replace".to_string();
            }
            let (a, b) = *rng.pick(&spans);
            let v = *rng.pick(STRINGS);
            text.splice(a..b, v.bytes());
            format!("string at byte {a} := {v:?}")
        }
        _ => {
            let i = rng.below(n + 1).min(text.len());
            let s = *rng.pick(SPECIAL);
            text.splice(i..i, s.bytes());
            format!("insert {s:?} at byte {i}")
        }
    }
}

/// A random `--set` argument: mostly real keys, sometimes odd ones.
fn random_set(rng: &mut Rng) -> String {
    const KEYS: &[&str] = &[
        "time.end_s",
        "case.name",
        "case.dimension",
        "case.geometry",
        "region[0].particles",
        "region[1].x_min_m",
        "region.0.x_max_m",
        "region[0].material",
        "region[0].grading.growth",
        "detonation.model",
        "detonation.burn",
        "scheme.cfl",
        "scheme.viscosity.alpha",
        "materials.my_tnt.parameters.r1",
        "boundary[0].kind",
        "gauge[0].position_m",
        "output.figures",
        "time.output_times_s",
        "region[9].x_min_m",
        "region",
        "case",
        "x.y.z",
        "region[0]",
        "region[].x",
        "region.-1.x",
        "[0]",
        "a..b",
        ".",
        "[]",
        "..",
        "",
        " ",
        "region[0].x[0]",
        "time.end_s.x",
    ];
    let key = *rng.pick(KEYS);
    let value = match rng.below(3) {
        0 => random_number(rng),
        1 => rng.pick(STRINGS).to_string(),
        _ => rng.pick(&["[1, 2]", "{ a = 1 }", "\"x\"", "", "=", "[[", "true", "1979-05-27T07:32:00Z"]).to_string(),
    };
    match rng.below(10) {
        0 => key.to_string(), // no `=` at all
        _ => format!("{key}={value}"),
    }
}

#[test]
fn the_case_parser_never_panics_on_mutated_input() {
    // UNDEX_FUZZ_CASES (mutants per good file) and UNDEX_FUZZ_SEED run a longer or
    // different campaign: UNDEX_FUZZ_CASES=5000 cargo test --release --test bad_inputs fuzz
    let per_file: usize = std::env::var("UNDEX_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(120);
    let seed: u64 = std::env::var("UNDEX_FUZZ_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(0x756e_6465_7800_0001);
    let seeds = toml_files(&inputs("good"));
    assert!(!seeds.is_empty());
    let dir = temp_dir("fuzz");

    // (file, --set args, description)
    let mut jobs: Vec<(PathBuf, Vec<String>, String)> = Vec::new();
    let mut rng = Rng(seed);
    for seed in &seeds {
        let original = fs::read(seed).unwrap();
        let stem = seed.file_stem().unwrap().to_string_lossy().into_owned();
        for k in 0..per_file {
            let mut text = original.clone();
            let mut what = Vec::new();
            for _ in 0..1 + rng.below(3) {
                what.push(mutate(&mut rng, &mut text));
            }
            let mut sets = Vec::new();
            if rng.below(5) == 0 {
                for _ in 0..1 + rng.below(2) {
                    sets.push(random_set(&mut rng));
                }
            }
            let path = dir.join(format!("{stem}_{k:05}.toml"));
            fs::write(&path, &text).unwrap();
            let desc = format!("{} from {}: {}", path.display(), seed.display(), what.join("; "));
            jobs.push((path, sets, desc));
        }
    }

    let next = AtomicUsize::new(0);
    let accepted = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(2).clamp(2, 8);
    let start = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some((path, sets, desc)) = jobs.get(i) else {
                    break;
                };
                let mut args: Vec<&std::ffi::OsStr> = vec!["check".as_ref(), path.as_os_str()];
                for s in sets {
                    args.push("--set".as_ref());
                    args.push(s.as_ref());
                }
                let out = undex_in(None, &args, Duration::from_secs(20), None);
                let mut problems = Vec::new();
                match out.code {
                    Some(0) => {
                        accepted.fetch_add(1, Ordering::Relaxed);
                    }
                    Some(EXIT_BAD_INPUT) => {
                        if !out.stderr.contains(&path.display().to_string()) {
                            problems.push("the message does not name the file");
                        }
                    }
                    _ => problems.push("exit status is neither 0 nor 2"),
                }
                if out.panicked() {
                    problems.push("it panicked");
                }
                if !problems.is_empty() {
                    let sets: Vec<String> = sets.iter().map(|s| format!("--set '{s}'")).collect();
                    failures.lock().unwrap().push(format!(
                        "{desc} {}\n    {}\n    got: {}",
                        sets.join(" "),
                        problems.join("; "),
                        out.describe()
                    ));
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    eprintln!(
        "fuzz: {} mutated cases checked in {elapsed:.1} s on {threads} threads; {} accepted, the rest refused",
        jobs.len(),
        accepted.into_inner()
    );
    if failures.is_empty() {
        fs::remove_dir_all(&dir).unwrap();
    } else {
        let _ = fs::write(dir.join("failures.txt"), failures.join("\n\n"));
    }
    assert!(
        failures.is_empty(),
        "{} of {} mutated case files broke `undex check` (inputs and failures.txt kept in {}; the first 20):\n\n{}\n",
        failures.len(),
        jobs.len(),
        dir.display(),
        failures.iter().take(20).cloned().collect::<Vec<_>>().join("\n\n")
    );
}

/// Contract: command-line values that are out of range are refused with exit status 2,
/// naming the option, in well under a second (under a 2 GiB address-space limit, so
/// that an allocation before the check would abort instead); an output directory that
/// the system will not create is exit status 1 (README: 2 is bad input, 1 what the
/// system refuses).
#[test]
fn command_line_values_are_refused_at_once() {
    let good = inputs("good").join("minimal.toml");
    let g = good.to_str().unwrap();
    let deep_key = format!("{}b=1", "a.".repeat(10_000));
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (vec!["reference", "taylor", "--time", "14e-6", "--points", "1000000000000"], &["--points", "1000000"]),
        (vec!["reference", "taylor", "--time", "14e-6", "--points", "-5"], &["--points"]),
        (vec!["reference", "taylor", "--time", "14e-6", "--x-max", "nan"], &["--x-max", "positive"]),
        (vec!["reference", "taylor", "--time", "-1"], &["--time", "positive"]),
        (vec!["reference", "taylor", "--time", "1e308"], &["--time"]),
        (vec!["check", g, "--set", &deep_key], &["--set", "at most"]),
        (vec!["run", g, "--threads", "-1"], &["--threads", "1 to 1024"]),
        (vec!["run", g, "--threads", "0"], &["--threads", "1 to 1024"]),
        (vec!["run", g, "--threads", "100000"], &["--threads", "1 to 1024"]),
        (vec!["run", g, "--stop-after", "-1"], &["--stop-after"]),
        (vec!["run", g, "--checkpoint-every", "0"], &["--checkpoint-every", "at least 1 step"]),
        (vec!["run", g, "--checkpoint-every", "-1s"], &["--checkpoint-every", "positive time"]),
        (vec!["run", g, "--out", ""], &["--out"]),
        (vec!["reproduce", "--jobs", "0"], &["--jobs", "1 to 1024"]),
        (vec!["bench", "sod", "--steps", "0"], &["--steps", "at least 1"]),
        (vec!["bench", "sod", "--threads", "-2"], &["--threads"]),
        (vec!["check", "/dev/zero"], &["/dev/zero", "not a regular file"]),
    ];
    let mut failures = Vec::new();
    for (args, words) in &cases {
        let a: Vec<&std::ffi::OsStr> = args.iter().map(|s| s.as_ref()).collect();
        let o = undex_in(None, &a, Duration::from_secs(20), Some(2 << 20));
        let shown: Vec<String> =
            args.iter().map(|s| if s.len() > 40 { format!("{}…", &s[..40]) } else { s.to_string() }).collect();
        let mut problems = Vec::new();
        if o.code != Some(EXIT_BAD_INPUT) {
            problems.push(format!("exit status is not {EXIT_BAD_INPUT}"));
        }
        if o.panicked() {
            problems.push("it panicked".to_string());
        }
        for w in words.iter() {
            if !o.stderr.contains(w) {
                problems.push(format!("the message lacks `{w}`"));
            }
        }
        if o.elapsed > Duration::from_secs(1) {
            problems.push(format!("took {:.2} s", o.elapsed.as_secs_f64()));
        }
        if !problems.is_empty() {
            failures.push(format!("undex {}: {}\n    got: {}", shown.join(" "), problems.join("; "), o.describe()));
        }
    }
    // an output directory below a file: the system refuses to create it
    let o = undex(&["run", g, "--out", "/dev/null/out", "-q"]);
    if o.code != Some(1) || !o.stderr.contains("/dev/null/out") || o.panicked() {
        failures.push(format!("--out /dev/null/out: expected exit 1 naming it; got: {}", o.describe()));
    }
    assert!(failures.is_empty(), "command-line values not refused as they should be:\n\n{}\n", failures.join("\n\n"));
}

/// Contract: a programmed detonation velocity more than 0.5 % from the CJ speed of the
/// explosive's own JWL set and E0 passes `check` with a warning that names both speeds
/// and what follows (reference: HMX of the LLNL handbook, D = 9110 m/s against its JWL
/// set's D_CJ = 8995 m/s, +1.27 %); `detonation.use_cj_velocity = true` removes it.
#[test]
fn a_detonation_velocity_off_the_cj_speed_is_a_warning() {
    let f = inputs("good").join("hmx_handbook_velocity.toml");
    let o = undex(&["check".as_ref(), f.as_os_str()]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    for w in ["warning", "9110 m/s", "+1.27 %", "8995", "weak detonation", "use_cj_velocity"] {
        assert!(o.stderr.contains(w), "the warning lacks `{w}`: {}", o.stderr);
    }
    let o = undex(&["check".as_ref(), f.as_os_str(), "--set".as_ref(), "detonation.use_cj_velocity=true".as_ref()]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(!o.stderr.contains("warning"), "{}", o.stderr);
}

/// Contract: a programmed detonation velocity more than 0.5 % below the CJ speed of the
/// explosive's JWL set and E0 warns too, and says the other thing that follows (reference:
/// the handbook's HMX set with E0 rounded to 5.553e6 J/kg, D_CJ = 8995.5 m/s; 8900 m/s is
/// −1.06 %); within 0.5 % (8960 m/s, −0.39 %) there is no warning.
#[test]
fn a_detonation_velocity_below_the_cj_speed_is_a_warning() {
    let f = inputs("good").join("hmx_handbook_velocity.toml");
    let slow = undex(&["check".as_ref(), f.as_os_str(), "--set".as_ref(), "detonation.velocity_m_s=8900".as_ref()]);
    assert_eq!(slow.code, Some(0), "{}", slow.describe());
    for w in ["warning", "8900 m/s", "-1.06 %", "8995.5", "held back", "above p_CJ", "use_cj_velocity"] {
        assert!(slow.stderr.contains(w), "the warning lacks `{w}`: {}", slow.stderr);
    }
    let near = undex(&["check".as_ref(), f.as_os_str(), "--set".as_ref(), "detonation.velocity_m_s=8960".as_ref()]);
    assert_eq!(near.code, Some(0), "{}", near.describe());
    assert!(!near.stderr.contains("warning"), "{}", near.stderr);
}
