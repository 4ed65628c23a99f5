//! The `tearpath` binary: parse the command line, run, map errors to an exit code.

use clap::Parser;

mod cli;

fn main() {
    let args = cli::Cli::parse();
    if let Err(e) = cli::run(args) {
        eprintln!("tearpath: error: {e}");
        std::process::exit(e.exit_code());
    }
}
