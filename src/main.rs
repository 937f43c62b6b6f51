use clap::Parser;
use rltutor::cli::Cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    end_quietly_when_stdout_closes();
    let cli = Cli::parse();
    match rltutor::commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            // Messages quote what the user gave (ids, file names, values) as it was given.
            eprintln!("rltutor: {}", rltutor::plain::message(&failure.to_string()));
            failure.exit_code()
        }
    }
}

/// `rltutor lessons | head -1`: Rust ignores SIGPIPE, so once the reader has gone every
/// `println!` panics with "failed printing to stdout: Broken pipe". A reader that has seen
/// enough is the end of the output, not a failure, so every command ends there quietly with
/// exit 0, as `run --json` does (files a command writes are written before its report is
/// printed). Handled here once, for every command and every `print!`; any other panic goes
/// on to the usual hook.
fn end_quietly_when_stdout_closes() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to stdout") && is_broken_pipe(message) {
            std::process::exit(0);
        }
        previous(info);
    }));
}

/// The io error's text ends with its OS code: EPIPE is 32 on Linux and the BSDs/macOS.
fn is_broken_pipe(message: &str) -> bool {
    message.ends_with("(os error 32)")
}
