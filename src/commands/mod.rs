//! The subcommands' implementations. Each returns `Err(Failure)` for a user's mistake
//! (exit 2) or a failed check (exit 1); `main` prints the message and exits.

pub mod class;
pub mod compare;
pub mod env;
pub mod lessons;
pub mod progress;
pub mod run;
pub mod solve;
mod tabular;
pub mod verify;

use crate::cli::{Cli, CliCommand};
use crate::error::Failure;

/// The tutor in the terminal: the start is checked first (exit 2 for an unknown lesson or
/// environment), then a terminal is required (exit 2 without one).
fn tutor(cli: &Cli, start: crate::tui::Start) -> Result<(), Failure> {
    let loaded = cli.course().load()?;
    let lessons = loaded.lessons;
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
    let mut app = crate::tui::build_app(lessons, cli.ascii, &start)?;
    app.notice = menu_notice(loaded.skipped, app.notice.take());
    crate::tui::run(app)
}

/// The menu's notice: each lesson file skipped for its problems, then any other notice
/// (a damaged progress file).
pub fn menu_notice(skipped: Vec<String>, other: Option<String>) -> Option<String> {
    let notices: Vec<String> = skipped.into_iter().chain(other).collect();
    (!notices.is_empty()).then(|| notices.join("\n"))
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<(), Failure> {
    let ascii = cli.ascii;
    let course = cli.course();
    match cli.command {
        None => tutor(&cli, crate::tui::Start::Menu),
        Some(CliCommand::Learn { ref lesson }) => tutor(&cli, crate::tui::Start::Lesson(lesson.clone())),
        Some(CliCommand::Play {
            ref env,
            ref env_args,
        }) => {
            let env_args = env_args.pairs()?;
            tutor(
                &cli,
                crate::tui::Start::Play {
                    env: env.clone(),
                    env_args,
                },
            )
        }
        Some(CliCommand::Script(ref args)) => crate::script::run(args, ascii, &cli.course()),
        Some(CliCommand::Env(command)) => env::run(command),
        Some(CliCommand::Lessons(args)) => lessons::run(&args, &course),
        Some(CliCommand::Progress(args)) => progress::run(&args, &course),
        Some(CliCommand::Solve(args)) => solve::run(args, ascii),
        Some(CliCommand::Run(args)) => run::run(args, &course),
        Some(CliCommand::Compare(args)) => compare::compare(args),
        Some(CliCommand::Sweep(args)) => compare::sweep(args),
        Some(CliCommand::Class(crate::cli::ClassCommand::Report(args))) => class::run(&args, &course),
    }
}
