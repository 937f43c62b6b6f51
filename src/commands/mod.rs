//! The subcommands' implementations. Each returns `Err(Failure)` for a user's mistake
//! (exit 2) or a failed check (exit 1); `main` prints the message and exits.

pub mod env;
pub mod lessons;
pub mod progress;
pub mod run;
pub mod solve;

use crate::cli::{Cli, Command};
use std::process::ExitCode;

/// Why a command did not succeed.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// Bad input: unknown id, malformed value, invalid file. Exit code 2.
    #[error("{0}")]
    BadInput(String),
    /// A check that did not hold (a script's `expect`, training that diverged). Exit code 1.
    #[error("{0}")]
    Failed(String),
}

impl Failure {
    pub fn bad(message: impl Into<String>) -> Self {
        Failure::BadInput(message.into())
    }

    pub fn exit_code(&self) -> ExitCode {
        match self {
            Failure::BadInput(_) => ExitCode::from(2),
            Failure::Failed(_) => ExitCode::from(1),
        }
    }
}

impl From<crate::rl::env::EnvError> for Failure {
    fn from(e: crate::rl::env::EnvError) -> Self {
        Failure::BadInput(e.to_string())
    }
}

impl From<crate::train::SessionError> for Failure {
    fn from(e: crate::train::SessionError) -> Self {
        Failure::BadInput(e.to_string())
    }
}

/// Splits `K=V` arguments, refusing anything without an `=`.
pub fn parse_pairs(flag: &str, items: &[String]) -> Result<Vec<(String, String)>, Failure> {
    items
        .iter()
        .map(|item| match item.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.trim().to_string())),
            _ => Err(Failure::bad(format!(
                "bad {flag} `{item}`: expected KEY=VALUE, e.g. {flag} is_slippery=false"
            ))),
        })
        .collect()
}

/// The tutor in the terminal: the start is checked first (exit 2 for an unknown lesson or
/// environment), then a terminal is required (exit 2 without one).
fn tutor(cli: &Cli, start: crate::tui::Start) -> Result<(), Failure> {
    let lessons = crate::lesson::load_all(cli.lessons_dir.as_deref())?;
    match &start {
        crate::tui::Start::Lesson(id) => {
            crate::lesson::find(&lessons, id)?;
        }
        crate::tui::Start::Play { env, env_args } => {
            crate::rl::envs::make(env, env_args)?;
        }
        crate::tui::Start::Menu => {}
    }
    crate::tui::require_terminal()?;
    let app = crate::tui::build_app(lessons, cli.ascii, &start)?;
    crate::tui::run(app)
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<(), Failure> {
    let ascii = cli.ascii;
    match cli.command {
        None => tutor(&cli, crate::tui::Start::Menu),
        Some(Command::Learn { ref lesson }) => tutor(&cli, crate::tui::Start::Lesson(lesson.clone())),
        Some(Command::Play {
            ref env,
            ref env_args,
        }) => {
            let env_args = parse_pairs("--env-arg", env_args)?;
            tutor(
                &cli,
                crate::tui::Start::Play {
                    env: env.clone(),
                    env_args,
                },
            )
        }
        Some(Command::Script(ref args)) => crate::script::run(args, ascii, cli.lessons_dir.as_deref()),
        Some(Command::Env(command)) => env::run(command),
        Some(Command::Lessons(args)) => lessons::run(&args, cli.lessons_dir.as_deref()),
        Some(Command::Progress(args)) => progress::run(&args, cli.lessons_dir.as_deref()),
        Some(Command::Solve(args)) => solve::run(args, ascii),
        Some(Command::Run(args)) => run::run(args, cli.lessons_dir.as_deref()),
    }
}
