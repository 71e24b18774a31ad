//! `undex`: SPH simulation of high-explosive detonation and underwater explosion.
//!
//! Exit status: 0 success; 1 an error that is not the input's (a file that cannot be
//! written); 2 bad input (command line or case file); 3 the simulation failed (see
//! summary.json "failure"); 130 interrupted by SIGINT, 143 by SIGTERM (a checkpoint was
//! written; `undex resume <dir>` continues).

mod analysis;
mod bench;
mod case;
mod checkpoint;
mod cli;
mod figures;
mod machine;
mod materials;
mod output;
mod plot;
mod progress;
mod reference_cmd;
mod reproduce;
mod run;

fn main() {
    std::process::exit(cli::main());
}
