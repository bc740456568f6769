//! The `fracnet` command: parse, dispatch, print the error as one sentence.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::main() {
        Ok(code) => code,
        Err(err) => {
            eprintln!("fracnet: error: {err:#}");
            ExitCode::from(1)
        }
    }
}
