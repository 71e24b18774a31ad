//! `undex`: SPH simulation of high-explosive detonation and underwater explosion.
//!
//! Exit status: 0 success; 1 the system refused an operation (a file or directory that
//! cannot be created or written, threads that cannot start) or a completed run's
//! analysis or figures failed; 2 undex refused to start (bad command line or case file,
//! an output directory it will not use, a damaged checkpoint, a completed run to
//! resume); 3 the simulation failed (see summary.json "failure"); 4 stopped by
//! --stop-after; 130 interrupted by SIGINT, 143 by SIGTERM (a checkpoint was written;
//! `undex resume <dir>` continues).

mod analyse_cmd;
mod analysis;
mod bench;
mod bubble_cmd;
mod case;
mod checkpoint;
mod cli;
mod exit_code;
mod field_map;
mod figure_units;
mod figures;
mod hydrocode_cmd;
mod machine;
mod materials;
mod output;
mod plot;
mod progress;
mod provenance;
mod reference_cmd;
mod reproduce;
mod run;
mod summary;

fn main() {
    // Rust ignores SIGPIPE, so a print into a closed pipe (`undex materials | head`)
    // panics; a command-line tool should end quietly there, as cat and grep do.
    // SAFETY: called before any thread starts; SIG_DFL is a valid disposition.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    std::process::exit(cli::main());
}
