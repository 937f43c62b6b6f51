//! `rltutor solve ENV --method M --gamma G [--theta T] [--policy uniform] [--json]`:
//! dynamic programming on a tabular environment's transition table.
//!
//! `--json` prints `{"values":[…],"policy":[…],"sweeps":k}`; without it, a value grid
//! with policy arrows for grid worlds and a table of states otherwise.

use crate::cli::SolveArgs;
use crate::error::Failure;
use crate::rl::env::{Cell, Env, Frame};
use crate::rl::envs;
use crate::rl::planning::{MAX_SWEEPS, Method, PlanError, Planner, Policy, SweepReport};
use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// The default stopping threshold (as planning_optimal.json uses).
pub const DEFAULT_THETA: f64 = 1e-10;

fn parse_gamma(text: &str) -> Result<f64, Failure> {
    match text.trim().parse::<f64>() {
        Ok(g) if (0.0..=1.0).contains(&g) => Ok(g),
        _ => Err(Failure::bad(format!(
            "gamma must be a number in [0, 1], got `{text}`"
        ))),
    }
}

fn parse_theta(text: &str) -> Result<f64, Failure> {
    match text.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        _ => Err(Failure::bad(format!(
            "theta must be a number above 0 (e.g. 1e-10), got `{text}`"
        ))),
    }
}

/// Runs the planner to convergence: the final report.
pub fn solve(
    env: &dyn Env,
    method: Method,
    gamma: f64,
    theta: f64,
    policy: Policy,
) -> Result<SweepReport, Failure> {
    let model = super::tabular::transition_table(
        env,
        ", so it cannot be solved by dynamic programming; solve works on",
    )?;
    policy.check(model).map_err(Failure::bad)?;
    let mut planner = Planner::new(method, gamma, theta, policy);
    let progress = Progress::new(std::io::stderr().is_terminal());
    // In batches of sweeps, so that a long solve (a 300x300 lake) shows that it is working;
    // a batch grows until it takes about a tenth of a second.
    let mut batch = 1;
    let result = loop {
        let cap = planner.sweeps().saturating_add(batch).min(MAX_SWEEPS);
        let started = Instant::now();
        match planner.run(model, cap) {
            Err(PlanError::NotConverged { sweeps, delta }) if cap < MAX_SWEEPS => {
                if started.elapsed() < Duration::from_millis(100) {
                    batch = batch.saturating_mul(2);
                }
                progress.show(sweeps, delta);
            }
            other => break other,
        }
    };
    progress.clear();
    result.map_err(|e| Failure::Failed(format!("{method} on `{}` with γ = {gamma}: {e}", env.id())))
}

/// "solving: sweep 1200 (of at most 1000000), last change 3.2e-4" on stderr, once a solve
/// has taken a second, when stderr is a terminal; cleared when it ends.
struct Progress {
    terminal: bool,
    started: Instant,
    shown: std::cell::Cell<bool>,
}

impl Progress {
    fn new(terminal: bool) -> Self {
        Self {
            terminal,
            started: Instant::now(),
            shown: std::cell::Cell::new(false),
        }
    }

    /// A second, or `RLTUTOR_PROGRESS_AFTER_MS` milliseconds: how fast a solve finishes
    /// depends on the machine, so a test that must see the line sets it to 0.
    fn delay() -> Duration {
        let ms = std::env::var("RLTUTOR_PROGRESS_AFTER_MS")
            .ok()
            .and_then(|v| v.parse().ok());
        Duration::from_millis(ms.unwrap_or(1000))
    }

    fn show(&self, sweeps: usize, delta: f64) {
        if self.terminal && self.started.elapsed() >= Self::delay() {
            eprint!("\r\x1b[Ksolving: sweep {sweeps} (of at most {MAX_SWEEPS}), last change {delta:.1e}");
            self.shown.set(true);
        }
    }

    fn clear(&self) {
        if self.shown.get() {
            eprint!("\r\x1b[K");
        }
    }
}

/// The `rltutor solve` command that solves what a lesson's first planner page plans: its
/// environment, method, γ (and θ and policy when the page gives them).
pub fn command_for(lesson: &crate::lesson::Lesson) -> String {
    let setups = std::iter::once(&lesson.setup).chain(lesson.pages.iter().filter_map(|p| p.setup.as_ref()));
    let Some((setup, planner)) = setups.filter_map(|s| s.planner.as_ref().map(|p| (s, p))).next() else {
        return format!(
            "rltutor solve {} --method value-iteration --gamma 0.9",
            lesson.setup.env
        );
    };
    let mut command = format!(
        "rltutor solve {} --method {} --gamma {}",
        setup.env, planner.method, planner.gamma
    );
    for (key, value) in &setup.env_args {
        let value = match value {
            toml::Value::String(text) => text.clone(),
            other => other.to_string(),
        };
        command.push_str(&format!(" --env-arg {key}={value}"));
    }
    if let Some(theta) = planner.theta {
        command.push_str(&format!(" --theta {theta}"));
    }
    if let Some(policy) = &planner.policy {
        command.push_str(&format!(" --policy {policy}"));
    }
    command
}

pub fn run(args: SolveArgs, ascii: bool) -> Result<(), Failure> {
    let method = Method::parse(&args.method).ok_or_else(|| {
        Failure::bad(format!(
            "unknown method `{}`{}; methods are: {}",
            args.method,
            crate::rl::params::did_you_mean(&args.method, Method::NAMES),
            Method::NAMES.join(", ")
        ))
    })?;
    let gamma = parse_gamma(&args.gamma)?;
    let theta = args.theta.as_deref().map_or(Ok(DEFAULT_THETA), parse_theta)?;
    let policy = match (&args.policy, method) {
        (None, _) => Policy::Uniform,
        (Some(_), Method::ValueIteration) => {
            return Err(Failure::bad(
                "--policy applies to policy-evaluation (the policy evaluated) and policy-iteration (the first policy), not to value-iteration",
            ));
        }
        (Some(name), _) => Policy::parse(name).ok_or_else(|| {
            Failure::bad(format!(
                "unknown policy `{name}`; policies are: {}",
                Policy::NAMES.join(", ")
            ))
        })?,
    };
    let env_args = args.env_args.pairs()?;
    let env = envs::make(&args.env, &env_args)?;
    let report = solve(env.as_ref(), method, gamma, theta, policy)?;
    let text = if args.json {
        serde_json::json!({
            "values": report.values,
            "policy": report.policy,
            "sweeps": report.sweep,
        })
        .to_string()
            + "\n"
    } else {
        human(env.as_ref(), method, gamma, &report, ascii)
    };
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Failure::Failed(format!("cannot write: {e}")))
        }
        _ => Ok(()),
    }
}

fn arrow(action: usize, names: &[&str], ascii: bool) -> String {
    let glyphs: &[&str] = if ascii {
        &["<", "v", ">", "^"]
    } else {
        &["←", "↓", "→", "↑"]
    };
    glyphs
        .get(action)
        .map(|g| g.to_string())
        .or_else(|| names.get(action).map(|n| n.to_string()))
        .unwrap_or_else(|| action.to_string())
}

/// A readable result: the value grid with arrows for grid worlds, a table otherwise.
pub fn human(env: &dyn Env, method: Method, gamma: f64, report: &SweepReport, ascii: bool) -> String {
    let mut out = format!(
        "{method} on {} with γ = {gamma}: converged after {} (last change {:.1e})\n\n",
        env.id(),
        crate::plain::count(report.sweep, "sweep"),
        report.delta
    );
    let names = env.action_names();
    if let Frame::Grid(grid) = env.frame()
        && grid.cells.len() == report.values.len()
    {
        for row in 0..grid.nrow {
            let mut values = String::new();
            let mut arrows = String::new();
            for col in 0..grid.ncol {
                let s = row * grid.ncol + col;
                let (v, a) = match grid.cells[s] {
                    Cell::Wall => ("wall".to_string(), " ".to_string()),
                    Cell::Hole => ("hole".to_string(), " ".to_string()),
                    Cell::Goal => ("goal".to_string(), " ".to_string()),
                    Cell::Terminal(r) => (format!("{r:+}"), " ".to_string()),
                    _ => (
                        format!("{:.3}", report.values[s]),
                        arrow(report.policy[s], names, ascii),
                    ),
                };
                values.push_str(&format!("{v:>9}"));
                arrows.push_str(&format!("{a:>9}"));
            }
            out.push_str(values.trim_end());
            out.push('\n');
            out.push_str(arrows.trim_end());
            out.push_str("\n\n");
        }
    } else {
        out.push_str("state      value  action\n");
        for (s, (v, &a)) in report.values.iter().zip(&report.policy).enumerate() {
            let name = names.get(a).copied().unwrap_or("?");
            out.push_str(&format!("{s:>5} {v:>10.4}  {a} {name}\n"));
        }
    }
    out
}
