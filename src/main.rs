use clap::Parser;
use rltutor::cli::Cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match rltutor::commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("rltutor: {failure}");
            failure.exit_code()
        }
    }
}
