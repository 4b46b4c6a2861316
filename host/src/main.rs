//! `reyes`: see `cli.rs` for the commands and exit codes.

use clap::Parser;
use reyes::cli::{self, Cli};
use std::process::ExitCode;

fn main() -> ExitCode {
    cli::run(&Cli::parse())
}
