//! The command line, as clap derive types. DESIGN.md's contract: other tools and scripts
//! rely on these names.

use crate::error::Failure;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "rltutor",
    version,
    about = "A terminal tutor for reinforcement learning",
    long_about = "A terminal tutor for reinforcement learning. Run with no command to open the \
                  tutor's lesson menu; the commands below run the same environments and agents \
                  headless."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<CliCommand>,

    /// Load lessons from this folder too (they add to or override the built-in ones;
    /// default: $RLTUTOR_LESSONS_DIR).
    #[arg(long, global = true, value_name = "DIR", allow_hyphen_values = true)]
    pub lessons_dir: Option<PathBuf>,

    /// Draw with ASCII characters only.
    #[arg(long, global = true)]
    pub ascii: bool,

    /// Show only these lessons (comma-separated ids; default: $RLTUTOR_ONLY, else all).
    #[arg(long, global = true, value_name = "ID,…", allow_hyphen_values = true)]
    pub only: Option<String>,
}

impl Cli {
    /// The lessons this run shows: `--lessons-dir` (else $RLTUTOR_LESSONS_DIR) and `--only`.
    pub fn course(&self) -> crate::lesson::course::Course {
        crate::lesson::course::Course::from_flags(self.lessons_dir.clone(), self.only.as_deref())
    }
}

#[derive(Debug, Subcommand)]
pub enum CliCommand {
    /// Open the tutor at one lesson.
    Learn {
        /// A lesson id, as `rltutor lessons` lists them.
        lesson: String,
    },
    /// List the lessons, or check lesson files.
    Lessons(LessonsArgs),
    /// Inspect the environments: list, trace, render, table.
    #[command(subcommand)]
    Env(EnvCommand),
    /// Solve a tabular environment by dynamic programming.
    Solve(SolveArgs),
    /// Train an agent headless and report per-episode metrics and a greedy evaluation.
    Run(RunArgs),
    /// Play an environment yourself with the keyboard.
    Play {
        /// An environment id, as `rltutor env list` shows them.
        env: String,
        #[command(flatten)]
        env_args: EnvArgs,
    },
    /// Run a scripted headless session of the tutor.
    Script(ScriptArgs),
    /// Show, reset, export or import your saved progress.
    Progress(ProgressArgs),
    /// Train two to four settings (or agents) over many seeds and compare them.
    Compare(CompareArgs),
    /// Train a grid of two hyperparameters over many seeds: rows × columns of solved k/n.
    Sweep(SweepArgs),
    /// For teachers: a report over the students' exported progress.
    #[command(subcommand)]
    Class(ClassCommand),
}

#[derive(Debug, Subcommand)]
pub enum ClassCommand {
    /// One row per student's export, one column per lesson challenge, with totals.
    Report(ClassReportArgs),
}

#[derive(Debug, Args)]
pub struct ClassReportArgs {
    /// Files written by `rltutor progress export`, or folders of them (*.json).
    #[arg(required = true, num_args = 1.., allow_negative_numbers = true)]
    pub files: Vec<PathBuf>,
    /// Also write the report as CSV to this file.
    #[arg(long, value_name = "FILE", value_parser = output_file, allow_hyphen_values = true)]
    pub csv: Option<PathBuf>,
    /// Re-run every recorded pass (as `progress verify`) and report which reproduce.
    #[arg(long)]
    pub verify: bool,
    /// Threads to re-run passes on (default: the machine's cores).
    #[arg(long, value_parser = jobs, allow_hyphen_values = true)]
    pub threads: Option<usize>,
}

/// `--env-arg K=V`, shared by every command that makes an environment.
#[derive(Debug, Default, Args)]
pub struct EnvArgs {
    /// An environment argument `K=V` (repeatable).
    #[arg(long = "env-arg", value_name = "K=V", allow_hyphen_values = true)]
    pub env_arg: Vec<String>,
}

impl EnvArgs {
    /// The arguments as `(key, value)` pairs for [`crate::rl::envs::make`].
    pub fn pairs(&self) -> Result<Vec<(String, String)>, Failure> {
        parse_pairs("--env-arg", &self.env_arg)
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

#[derive(Debug, Args)]
pub struct LessonsArgs {
    #[command(subcommand)]
    pub command: Option<LessonsCommand>,
    /// Print the list as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Subcommand)]
pub enum LessonsCommand {
    /// Validate lesson files (the built-in ones, or those in DIR) and report every mistake.
    Check {
        /// A folder of lesson files, or one lesson file.
        dir: Option<PathBuf>,
    },
    /// Run every claim the lessons' pages make about an outcome and report those that do
    /// not hold as FILE:LINE: claim: expected …, measured … (exit 1 if any fails).
    Verify {
        /// Only this lesson (an id, as `rltutor lessons` lists them).
        id: Option<String>,
        /// Skip the claims marked `slow = true` (neural training).
        #[arg(long)]
        quick: bool,
        /// Threads to run claims on (default: the machine's cores).
        #[arg(long, value_parser = jobs, allow_hyphen_values = true)]
        jobs: Option<usize>,
    },
}

#[derive(Debug, Subcommand)]
pub enum EnvCommand {
    /// List the environments with their arguments.
    List,
    /// Step an environment through given actions and print what happened.
    Trace {
        env: String,
        #[command(flatten)]
        env_args: EnvArgs,
        /// Seed for the reset.
        #[arg(long, value_parser = seed, allow_hyphen_values = true)]
        seed: Option<u64>,
        /// Start from this state instead of a reset (a state index; CartPole: x,x_dot,theta,theta_dot).
        #[arg(long, allow_hyphen_values = true)]
        state: Option<String>,
        /// Comma-separated actions.
        #[arg(long, value_delimiter = ',', required = true, allow_hyphen_values = true)]
        actions: Vec<String>,
        /// One JSON object per line.
        #[arg(long)]
        json: bool,
    },
    /// Print an environment's text rendering (Gymnasium's ansi where it has one).
    Render {
        env: String,
        #[command(flatten)]
        env_args: EnvArgs,
        /// The state to draw.
        #[arg(long, allow_hyphen_values = true)]
        state: String,
        /// The last action taken, as Gymnasium shows it.
        #[arg(long, allow_hyphen_values = true)]
        last_action: Option<String>,
        /// When to colour: `auto` (only on a terminal, and never when NO_COLOR is set),
        /// `always` or `never`. Without colour, what colour marks (the agent, the taxi, the
        /// passenger, the destination) is also said in words on a last line.
        #[arg(long, value_enum, default_value_t = ColorChoice::Auto, allow_hyphen_values = true)]
        color: ColorChoice,
        /// The same as --color never.
        #[arg(long)]
        plain: bool,
    },
    /// Print the transition table P[s][a] of a tabular environment.
    Table {
        env: String,
        #[command(flatten)]
        env_args: EnvArgs,
        /// As JSON (the only format).
        #[arg(long)]
        json: bool,
    },
}

/// `env render --color`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ColorChoice {
    Auto,
    Always,
    Never,
}

#[derive(Debug, Args)]
pub struct SolveArgs {
    pub env: String,
    /// value-iteration, policy-iteration or policy-evaluation.
    #[arg(long, allow_hyphen_values = true)]
    pub method: String,
    /// The policy to evaluate with policy-evaluation (`uniform`).
    #[arg(long, allow_hyphen_values = true)]
    pub policy: Option<String>,
    /// The discount factor, in [0, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: String,
    /// Stop when the largest change of a sweep is below this.
    #[arg(long, allow_hyphen_values = true)]
    pub theta: Option<String>,
    #[command(flatten)]
    pub env_args: EnvArgs,
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Train a lesson's environment and agent with its settings.
    #[arg(long, conflicts_with_all = ["env", "agent"], allow_hyphen_values = true)]
    pub lesson: Option<String>,
    #[arg(long, allow_hyphen_values = true)]
    pub env: Option<String>,
    #[arg(long, help = agent_kinds_help(), allow_hyphen_values = true)]
    pub agent: Option<String>,
    /// Train for this many episodes. Without --episodes or --steps the agent's default
    /// budget for the environment is used: q-learning trains Taxi-v3 10000 episodes (sarsa
    /// 15000), FrozenLake-v1 30000 (sarsa, and 8x8 maps: 60000), CartPole 300, others 1000; agents without a
    /// default train 500 episodes. `--load FILE --episodes 0` only evaluates.
    #[arg(long, conflicts_with = "steps", allow_hyphen_values = true)]
    pub episodes: Option<String>,
    /// Train for this many environment steps.
    #[arg(long, allow_hyphen_values = true)]
    pub steps: Option<String>,
    /// The seed of every random stream (default 0; with --lesson, the lesson's own).
    #[arg(long, value_parser = seed, allow_hyphen_values = true)]
    pub seed: Option<u64>,
    /// A hyperparameter `K=V` (repeatable); `--set help` lists them.
    #[arg(long = "set", value_name = "K=V", allow_hyphen_values = true)]
    pub settings: Vec<String>,
    #[command(flatten)]
    pub env_args: EnvArgs,
    /// Greedy evaluation episodes after training (at most 100000).
    #[arg(long, default_value_t = 100, value_parser = eval_episodes, allow_hyphen_values = true)]
    pub eval_episodes: usize,
    /// One JSON object per episode, then a summary.
    #[arg(long)]
    pub json: bool,
    /// Also write the per-episode metrics to this CSV file.
    #[arg(long, value_name = "FILE", value_parser = output_file, allow_hyphen_values = true)]
    pub csv: Option<PathBuf>,
    /// Save the trained agent to this file.
    #[arg(long, value_name = "FILE", value_parser = output_file, allow_hyphen_values = true)]
    pub save: Option<PathBuf>,
    /// Train the whole budget (the same as --set stop_when_solved=false). By default DQN,
    /// REINFORCE, A2C and PPO are checked every few thousand steps with greedy episodes on
    /// fresh seeds and stop once two checks in a row clear the environment's threshold by
    /// four standard errors of their mean;
    /// either way the best network a check saw is the one evaluated and saved.
    #[arg(long)]
    pub no_early_stop: bool,
    /// Load an agent saved with --save and continue from it.
    #[arg(long, value_name = "FILE", value_parser = saved_agent_file, allow_hyphen_values = true)]
    pub load: Option<PathBuf>,
}

/// `--seed`: any 64-bit seed. A value parser of our own so that `-1` gets this message,
/// not clap's "unexpected argument".
fn seed(text: &str) -> Result<u64, String> {
    text.trim()
        .parse::<u64>()
        .map_err(|_| format!("expected a whole number from 0 to {}", u64::MAX))
}

/// `lessons verify --jobs`: at least one thread, and not absurdly many.
fn jobs(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n),
        _ => Err("expected a whole number of threads from 1 to 1024".to_string()),
    }
}

/// The most episodes one evaluation runs (`--eval-episodes`, a script's `eval`): it keeps
/// every episode's return, so a huge count would allocate before the first episode runs.
pub const MAX_EVAL_EPISODES: usize = 100_000;

/// `--eval-episodes`, from 0 to [`MAX_EVAL_EPISODES`].
fn eval_episodes(text: &str) -> Result<usize, String> {
    let max = MAX_EVAL_EPISODES;
    match text.trim().parse::<u64>() {
        Ok(n) if n <= max as u64 => Ok(n as usize),
        Ok(_) => Err(format!(
            "at most {max} evaluation episodes are run; give 0 to {max}"
        )),
        Err(_) => Err(format!("expected a whole number from 0 to {max}")),
    }
}

/// `--save`, `--csv`: checked before training, so a mistyped folder costs nothing.
fn output_file(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    crate::files::check_writable(&path).map_err(|e| format!("cannot write there: {e}"))?;
    Ok(path)
}

/// `--load`: an existing file that is a regular one and no larger than a saved agent can be
/// (a device such as /dev/zero would be read for ever). A missing file is reported by `run`.
fn saved_agent_file(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    if let Ok(meta) = std::fs::metadata(&path) {
        let max = crate::files::MAX_SAVE_BYTES;
        if !meta.is_file() {
            return Err("not a regular file: give a file written by `rltutor run --save`".to_string());
        }
        if meta.len() > max {
            return Err(format!(
                "the file is larger than {}, the most a saved agent may be",
                crate::files::mib(max)
            ));
        }
    }
    Ok(path)
}

/// `--agent`'s help, "random, q-learning, ... or imitation": the agents table's kinds.
fn agent_kinds_help() -> String {
    match crate::rl::agents::AGENT_KINDS.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => crate::rl::agents::AGENT_KINDS.join(""),
    }
}

/// What `compare` and `sweep` both take: the environment and agent, the seeds and how
/// each run trains (each run is `rltutor run` with one seed).
#[derive(Debug, Args)]
pub struct ManyRunsArgs {
    /// The environment, as `rltutor env list` shows it.
    #[arg(long, allow_hyphen_values = true)]
    pub env: Option<String>,
    #[arg(long, help = agent_kinds_help(), allow_hyphen_values = true)]
    pub agent: Option<String>,
    /// Seeds per arm, 1 to 1000 (every arm trains on the same seeds).
    #[arg(long, default_value = "10", allow_hyphen_values = true)]
    pub seeds: String,
    /// The first seed; the seeds are S, S+1, …
    #[arg(long, default_value_t = 0, value_parser = seed, allow_hyphen_values = true)]
    pub first_seed: u64,
    /// A hyperparameter `K=V` for every arm (repeatable).
    #[arg(long = "set", value_name = "K=V", allow_hyphen_values = true)]
    pub settings: Vec<String>,
    #[command(flatten)]
    pub env_args: EnvArgs,
    /// Train each run this many episodes (default: the agent's budget, as `run`).
    #[arg(long, conflicts_with = "steps", allow_hyphen_values = true)]
    pub episodes: Option<String>,
    /// Train each run this many environment steps.
    #[arg(long, allow_hyphen_values = true)]
    pub steps: Option<String>,
    /// Greedy evaluation episodes after each run (at most 100000).
    #[arg(long, default_value_t = 100, value_parser = eval_episodes, allow_hyphen_values = true)]
    pub eval_episodes: usize,
    /// Threads to train on (default: the machine's cores). The numbers do not depend on it.
    #[arg(long, allow_hyphen_values = true)]
    pub threads: Option<String>,
    /// Train only shard I of N (e.g. 2/4) and print its runs as JSON lines, for
    /// `compare --merge`.
    #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub runs: ManyRunsArgs,
    /// The hyperparameter to vary and its 2 to 4 values, NAME=V1,V2[,V3,V4]; values that
    /// are lists themselves are separated by `;` (hidden=64;128,128).
    #[arg(long, value_name = "NAME=V1,V2", allow_hyphen_values = true)]
    pub vary: Option<String>,
    /// Compare --agent with these agents (1 to 3 more, comma-separated).
    #[arg(
        long,
        value_name = "A2,A3",
        conflicts_with = "vary",
        allow_hyphen_values = true
    )]
    pub vary_agent: Option<String>,
    /// Combine the JSON lines of `--shard` runs into the table (and plot) of the whole.
    #[arg(
        long,
        num_args = 1..,
        value_name = "FILES",
        conflicts_with_all = ["vary", "vary_agent", "env", "agent", "shard"],
        // Not allow_hyphen_values: the files are followed by flags (`--merge a b --json`).
        allow_negative_numbers = true
    )]
    pub merge: Vec<PathBuf>,
    #[command(flatten)]
    pub out: CompareOutput,
}

/// How `compare` and `sweep` report.
#[derive(Debug, Args)]
pub struct CompareOutput {
    /// Print the summary as one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also write a CSV file: compare, one row per run; sweep, one row per cell.
    #[arg(long, value_name = "FILE", value_parser = output_file, allow_hyphen_values = true)]
    pub csv: Option<PathBuf>,
    /// Also draw the mean curves with their bands to this SVG file.
    #[arg(long, value_name = "FILE.svg", value_parser = output_file, allow_hyphen_values = true)]
    pub plot: Option<PathBuf>,
    /// The plot's band: iqr (inter-quartile range, the default) or range (min to max).
    #[arg(long, default_value = "iqr", allow_hyphen_values = true)]
    pub band: String,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub runs: ManyRunsArgs,
    /// A hyperparameter and its values, NAME=V1,V2,…: give it twice, the first for the
    /// rows, the second for the columns (2 to 4 values each).
    #[arg(long, value_name = "NAME=V1,V2", allow_hyphen_values = true)]
    pub grid: Vec<String>,
    #[command(flatten)]
    pub out: CompareOutput,
}

#[derive(Debug, Args)]
pub struct ScriptArgs {
    /// A script, or a folder: every `*.script` in it is run, with a summary line (exit 1
    /// if any fails).
    pub file: PathBuf,
    /// Run with every lesson setup's seed set to each of these in turn, and report how many
    /// seeds pass (k/n): a range `0-9` or a list `1,4,7`.
    #[arg(long, value_name = "A-B|A,B,…", allow_hyphen_values = true)]
    pub seeds: Option<String>,
    /// The screen size, e.g. 100x30.
    #[arg(long, allow_hyphen_values = true)]
    pub size: Option<String>,
    /// Write snapshots to DIR/NAME.txt instead of printing them.
    #[arg(long, value_name = "DIR", allow_hyphen_values = true)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct ProgressArgs {
    #[command(subcommand)]
    pub command: Option<ProgressCommand>,
}

#[derive(Debug, Subcommand)]
pub enum ProgressCommand {
    /// Forget progress (of one lesson, or all).
    Reset {
        lesson: Option<String>,
        /// Do not ask for confirmation.
        #[arg(long)]
        yes: bool,
    },
    /// Write your progress to a file.
    Export { file: PathBuf },
    /// Read progress from a file written by export (it replaces what is saved, or with
    /// --merge adds to it; the file before is kept aside as progress.json.replaced-<time>).
    Import {
        file: PathBuf,
        /// Do not ask for confirmation.
        #[arg(long)]
        yes: bool,
        /// Keep what is saved and add the file's progress to it (each mark its furthest).
        #[arg(long)]
        merge: bool,
    },
    /// Re-run every pass recorded in exported progress files and report those that do not
    /// reproduce (exit 1 if any does not, or cannot be checked).
    Verify {
        #[arg(required = true, num_args = 1.., allow_negative_numbers = true)]
        files: Vec<PathBuf>,
        /// Threads to re-run passes on (default: the machine's cores).
        #[arg(long, value_parser = jobs, allow_hyphen_values = true)]
        threads: Option<usize>,
    },
}

/// `run --agent`'s help: the agents of [`crate::rl::agents::AGENTS`], e.g. "random, dqn or ppo".
#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn cli_is_well_formed() {
        Cli::command().debug_assert();
    }

    /// `--flag -1` is always taken as the flag's value, so its own message (naming the flag
    /// and what it accepts) answers, never clap's "unexpected argument '-1'".
    #[test]
    fn every_flag_takes_a_negative_value_to_its_own_check() {
        fn visit(command: &clap::Command, path: &mut Vec<String>, checked: &mut usize) {
            for arg in command.get_arguments() {
                let Some(long) = arg.get_long() else { continue };
                // A list of files (`--merge A B`) has to stop at the next flag, so a value
                // there cannot start with a hyphen.
                let many = arg.get_num_args().is_some_and(|n| n.max_values() > 1);
                if !arg.get_action().takes_values() || many || arg.is_global_set() && path.len() > 1 {
                    continue;
                }
                let mut words: Vec<String> = path.clone();
                words.extend([format!("--{long}"), "-1".to_string()]);
                if let Err(e) = Cli::try_parse_from(&words) {
                    assert_ne!(
                        e.kind(),
                        clap::error::ErrorKind::UnknownArgument,
                        "{words:?}: {e}"
                    );
                }
                *checked += 1;
            }
            for sub in command.get_subcommands() {
                path.push(sub.get_name().to_string());
                visit(sub, path, checked);
                path.pop();
            }
        }
        let mut checked = 0;
        visit(&Cli::command(), &mut vec!["rltutor".to_string()], &mut checked);
        assert!(checked > 20, "{checked} flags checked");
    }

    #[test]
    fn counts_name_their_range() {
        assert_eq!(eval_episodes("100000"), Ok(100_000));
        for bad in ["100001", "18446744073709551615", "1000000000000", "-1", "x"] {
            assert!(eval_episodes(bad).unwrap_err().contains("100000"), "{bad}");
        }
        assert!(seed("-1").unwrap_err().contains("18446744073709551615"));
    }
}
