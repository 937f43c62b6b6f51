//! The printed reports of `compare` and `sweep`, and their CSV files.

use crate::train::compare::summary::{ArmSummary, Spread, Summary};
use crate::train::compare::{Budget, Plan, RunResult, Varied};
use crate::train::{Session, solved};

/// A whole count as such, anything else with one decimal (a median of an even count).
fn num(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

/// `median [q1–q3]`, each through `show`.
fn spread(s: Option<Spread>, show: fn(f64) -> String) -> String {
    s.map_or_else(
        || "—".to_string(),
        |s| format!("{} [{}–{}]", show(s.median), show(s.q1), show(s.q3)),
    )
}

/// Steps are many: to the nearest whole step.
fn whole(x: f64) -> String {
    format!("{x:.0}")
}

fn of_runs(k: Option<usize>, n: usize) -> String {
    k.map_or_else(|| "—".to_string(), |k| format!("{k}/{n}"))
}

fn greedy(a: &ArmSummary) -> String {
    a.greedy
        .map_or_else(|| "—".to_string(), |g| format!("{:.2} ± {:.2}", g.mean, g.std))
}

/// What the plan is about, for titles: "dqn on CartPole-v1, loss = huber | mse".
pub fn title(plan: &Plan) -> String {
    let agent = &plan.arms[0].agent;
    match &plan.varied {
        Varied::Param { name, values } => format!("{agent} on {}, {name} = {}", plan.env, values.join(" | ")),
        Varied::Agent { agents } => format!("{} on {}", agents.join(" | "), plan.env),
        Varied::Grid { rows, columns, .. } => {
            format!("{agent} on {}, {rows} (rows) × {columns} (columns)", plan.env)
        }
    }
}

/// "10 seeds (0–9)".
pub fn seeds(plan: &Plan) -> String {
    let (first, last) = (plan.seeds[0], plan.seeds[plan.seeds.len() - 1]);
    match plan.seeds.len() {
        1 => format!("1 seed ({first})"),
        n => format!("{n} seeds ({first}–{last})"),
    }
}

/// Whether the arm's runs have a solved check (and so a stop to report).
fn checks(plan: &Plan, arm: usize) -> bool {
    Session::new(plan.config(arm)).is_ok_and(|s| s.solved_check().every().is_some())
}

/// Left-aligned first column, the others right-aligned, two spaces apart.
fn columns(rows: &[Vec<String>]) -> String {
    let width = |c: usize| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0);
    let widths: Vec<usize> = (0..rows[0].len()).map(width).collect();
    let mut out = String::new();
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(i, (cell, w))| {
                let pad = " ".repeat(w - cell.chars().count());
                if i == 0 {
                    format!("{cell}{pad}")
                } else {
                    format!("{pad}{cell}")
                }
            })
            .collect();
        out.push_str(cells.join("  ").trim_end());
        out.push('\n');
    }
    out
}

/// The report: a header, the per-arm table (a sweep: the rows × columns tables), what
/// each column means.
pub fn text(plan: &Plan, summary: &Summary) -> String {
    let mut out = header(plan);
    let any_checks = (0..plan.arms.len()).any(|a| checks(plan, a));
    match &plan.varied {
        Varied::Grid {
            rows,
            row_values,
            columns: cols,
            column_values,
        } => out.push_str(&grid_tables(
            summary,
            any_checks,
            (rows, row_values),
            (cols, column_values),
        )),
        _ => out.push_str(&arm_table(plan, summary)),
    }
    out.push('\n');
    out.push_str(&legend(plan, summary, any_checks));
    out
}

/// What was compared, on which seeds, and how each run was trained and evaluated.
fn header(plan: &Plan) -> String {
    let budget = match plan.budget {
        None => "each agent's default budget".to_string(),
        Some(Budget::Episodes(n)) => format!("{n} episodes"),
        Some(Budget::Steps(n)) => format!("{n} env steps"),
    };
    format!(
        "{}: {} per arm, the same seeds in every arm.\nEach run is `rltutor run` with that seed: {budget}, then {} greedy evaluation episodes.\n\n",
        title(plan),
        seeds(plan),
        plan.eval_episodes
    )
}

/// A sweep's tables: one cell per (row value, column value) arm, for solved and for the
/// greedy return. `rows` and `cols` are each a setting's name and its values.
fn grid_tables(
    summary: &Summary,
    any_checks: bool,
    (rows, row_values): (&String, &[String]),
    (cols, column_values): (&String, &[String]),
) -> String {
    let mut out = String::new();
    let grid = |cell: &dyn Fn(&ArmSummary) -> String| {
        let mut table = vec![
            std::iter::once(format!("{rows} \\ {cols}"))
                .chain(column_values.iter().cloned())
                .collect::<Vec<_>>(),
        ];
        for (r, value) in row_values.iter().enumerate() {
            let mut row = vec![value.clone()];
            for c in 0..column_values.len() {
                row.push(cell(&summary.arms[r * column_values.len() + c]));
            }
            table.push(row);
        }
        columns(&table)
    };
    if any_checks {
        out.push_str("Solved k/n, median episodes when the solved check stopped:\n");
        out.push_str(&grid(&|a| {
            let median = a
                .episodes_to_stop
                .map_or_else(|| "—".to_string(), |s| num(s.median));
            format!("{} {median}", of_runs(a.solved, a.runs))
        }));
    } else {
        out.push_str("Solved k/n:\n");
        out.push_str(&grid(&|a| of_runs(a.solved, a.runs)));
    }
    out.push_str("\nGreedy return, mean ± std over seeds:\n");
    out.push_str(&grid(&greedy));
    out
}

/// One row per arm: solved, stopped, episodes and steps to stop, greedy return.
fn arm_table(plan: &Plan, summary: &Summary) -> String {
    let mut table = vec![vec![
        "arm".to_string(),
        "solved".to_string(),
        "stopped".to_string(),
        "episodes to stop".to_string(),
        "steps to stop".to_string(),
        "greedy return".to_string(),
    ]];
    for (i, a) in summary.arms.iter().enumerate() {
        let checked = checks(plan, i);
        table.push(vec![
            a.label.clone(),
            of_runs(a.solved, a.runs),
            of_runs(checked.then_some(a.stopped), a.runs),
            spread(a.episodes_to_stop, num),
            spread(a.steps_to_stop, whole),
            greedy(a),
        ]);
    }
    columns(&table)
}

/// What each column means, which agents have no solved check, and how many runs diverged.
fn legend(plan: &Plan, summary: &Summary, any_checks: bool) -> String {
    let mut out = String::new();
    if let Some(t) = crate::rl::envs::make(&plan.env, &plan.env_args)
        .ok()
        .and_then(|e| e.reward_threshold())
    {
        out.push_str(&format!(
            "solved: the greedy evaluation's mean return reached {}'s threshold {t} (as `run` says).\n",
            plan.env
        ));
    }
    if any_checks {
        out.push_str(&format!(
            "stopped: the solved check ended training (greedy checks on fresh episodes cleared the threshold by {} standard errors {} times in a row); episodes and steps: median [inter-quartile range] over the runs it stopped.\n",
            solved::STANDARD_ERRORS,
            solved::PASSES_IN_ROW
        ));
    }
    let mut unchecked: Vec<&str> = (0..plan.arms.len())
        .filter(|a| !checks(plan, *a))
        .map(|a| plan.arms[a].agent.as_str())
        .collect();
    unchecked.dedup();
    if !unchecked.is_empty() {
        out.push_str(&format!(
            "{} {} no solved check here: {} runs train their whole budget.\n",
            unchecked.join(", "),
            if unchecked.len() == 1 { "has" } else { "have" },
            if unchecked.len() == 1 { "its" } else { "their" }
        ));
    }
    out.push_str(
        "greedy return: each run's evaluation mean; mean ± standard deviation over the arm's runs.\n",
    );
    let diverged: usize = summary.arms.iter().map(|a| a.diverged).sum();
    if diverged > 0 {
        out.push_str(&format!(
            "{diverged} runs diverged: they are not evaluated and count as not solved.\n"
        ));
    }
    out
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
pub(crate) fn field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

fn opt<T: ToString>(x: Option<T>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

/// `compare --csv`: one row per run. `sweep --csv`: one row per cell of the grid.
pub fn csv(plan: &Plan, runs: &[RunResult], summary: &Summary) -> String {
    if let Varied::Grid {
        rows,
        row_values,
        columns,
        column_values,
    } = &plan.varied
    {
        let mut out = format!(
            "{},{},runs,solved,stopped,median_episodes_to_stop,q1_episodes_to_stop,q3_episodes_to_stop,greedy_mean,greedy_std\n",
            field(rows),
            field(columns)
        );
        for (i, a) in summary.arms.iter().enumerate() {
            let (r, c) = (i / column_values.len(), i % column_values.len());
            let e = a.episodes_to_stop;
            out.push_str(&format!(
                "{},{},{},{},{},{},{},{},{},{}\n",
                field(&row_values[r]),
                field(&column_values[c]),
                a.runs,
                opt(a.solved),
                a.stopped,
                opt(e.map(|s| s.median)),
                opt(e.map(|s| s.q1)),
                opt(e.map(|s| s.q3)),
                opt(a.greedy.map(|g| g.mean)),
                opt(a.greedy.map(|g| g.std)),
            ));
        }
        return out;
    }
    let mut out = String::from(
        "arm,seed,episodes,env_steps,stopped_episode,stopped_env_steps,greedy_mean,greedy_std,success_rate,solved,diverged\n",
    );
    for r in runs {
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{}\n",
            field(&plan.arms[r.arm].label),
            r.seed,
            r.episodes,
            r.env_steps,
            opt(r.stopped_at.map(|s| s.episode)),
            opt(r.stopped_at.map(|s| s.env_steps)),
            opt(r.eval.map(|e| e.mean_return)),
            opt(r.eval.map(|e| e.std_return)),
            opt(r.eval.map(|e| e.success_rate)),
            opt(r.solved),
            field(r.diverged.as_deref().unwrap_or("")),
        ));
    }
    out
}
