//! The `fracnet` command: parse, dispatch, print the error as one sentence.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    // Behave like other Unix tools when the reader of stdout goes away
    // (`fracnet ... | head`): end quietly instead of panicking on the write.
    // SAFETY: resetting a signal disposition at startup, before any thread exists.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match cli::main() {
        Ok(code) => code,
        Err(err) => {
            eprintln!("fracnet: error: {err:#}");
            ExitCode::from(1)
        }
    }
}
