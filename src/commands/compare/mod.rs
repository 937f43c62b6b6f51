//! `rltutor compare` and `rltutor sweep`: many `rltutor run`s of one environment, arms ×
//! seeds on common seeds ([`crate::train::compare`]), summarised per arm as a table, JSON,
//! a CSV of the runs and an SVG of the curves.
//!
//! `--shard I/N` trains every N-th run from run I−1 and prints JSON lines — first
//! `{"type":"plan","shard":[I,N],"plan":{…}}`, then one `{"type":"run",…}` per run — and
//! `compare --merge FILES…` checks that the files hold one plan's runs, each once, and
//! reports them exactly as the unsharded command would.

mod plot;
pub(crate) mod table;

use crate::cli::{CompareArgs, CompareOutput, ManyRunsArgs, SweepArgs, parse_pairs};
use crate::error::Failure;
use crate::rl::params;
use crate::train::compare::summary::Summary;
use crate::train::compare::{
    self as engine, Arm, Control, MAX_ARMS, MAX_RUNS, MAX_SEEDS, Plan, RunResult, Varied,
};
use crate::train::{Session, SessionConfig};
use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// `rltutor compare`.
pub fn compare(args: CompareArgs) -> Result<(), Failure> {
    if !args.merge.is_empty() {
        let (plan, runs) = read_shards(&args.merge)?;
        return report(&plan, &runs, &args.out);
    }
    let base = Base::of(&args.runs)?;
    let (varied, arms) = match (&args.vary, &args.vary_agent) {
        (Some(vary), None) => {
            let (name, values) = values_of("--vary", vary)?;
            base.distinct(&base.agent, &name, &values, "--vary")?;
            let arms = values
                .iter()
                .map(|v| base.arm(&base.agent, &format!("{name}={v}"), &[(&name, v)]))
                .collect();
            (Varied::Param { name, values }, arms)
        }
        (None, Some(others)) => {
            let mut agents = vec![base.agent.clone()];
            agents.extend(others.split(',').map(|a| a.trim().to_string()));
            count_ok("--agent with --vary-agent", agents.len(), "agent")?;
            if let Some(twice) = repeated(&agents) {
                return Err(Failure::bad(format!(
                    "--vary-agent: agent `{twice}` is given twice; compare different agents"
                )));
            }
            let arms = agents.iter().map(|a| base.arm(a, a, &[])).collect();
            (Varied::Agent { agents }, arms)
        }
        _ => {
            return Err(Failure::bad(
                "say what to compare: --vary NAME=V1,V2 (one hyperparameter, 2 to 4 values) or --vary-agent A2[,A3] (agents beside --agent)",
            ));
        }
    };
    execute(base.plan(varied, arms)?, &args.runs, &args.out)
}

/// `rltutor sweep`.
pub fn sweep(args: SweepArgs) -> Result<(), Failure> {
    let base = Base::of(&args.runs)?;
    let [rows, columns] = args.grid.as_slice() else {
        return Err(Failure::bad(format!(
            "give --grid twice, NAME=V1,V2 for the rows and NAME2=W1,W2 for the columns (got {} --grid); to vary one hyperparameter use `rltutor compare --vary`",
            args.grid.len()
        )));
    };
    let (rows, row_values) = values_of("--grid", rows)?;
    let (columns, column_values) = values_of("--grid", columns)?;
    if rows == columns {
        return Err(Failure::bad(format!(
            "--grid names `{rows}` twice: give two different hyperparameters"
        )));
    }
    base.distinct(&base.agent, &rows, &row_values, "--grid")?;
    base.distinct(&base.agent, &columns, &column_values, "--grid")?;
    let mut arms = Vec::new();
    for r in &row_values {
        for c in &column_values {
            let label = format!("{rows}={r} {columns}={c}");
            arms.push(base.arm(&base.agent, &label, &[(&rows, r), (&columns, c)]));
        }
    }
    let varied = Varied::Grid {
        rows,
        row_values,
        columns,
        column_values,
    };
    execute(base.plan(varied, arms)?, &args.runs, &args.out)
}

/// What every arm shares.
struct Base {
    env: String,
    env_args: Vec<(String, String)>,
    agent: String,
    settings: Vec<(String, String)>,
    seeds: Vec<u64>,
    budget: Option<engine::Budget>,
    eval_episodes: usize,
}

impl Base {
    fn of(args: &ManyRunsArgs) -> Result<Self, Failure> {
        let (Some(env), Some(agent)) = (&args.env, &args.agent) else {
            return Err(Failure::bad(
                "say what to train: --env ENV --agent AGENT (`rltutor env list` lists the environments), or --merge FILES",
            ));
        };
        let count = match args.seeds.trim().parse::<u64>() {
            Ok(n) if (1..=MAX_SEEDS).contains(&n) => n,
            _ => {
                return Err(Failure::bad(format!(
                    "--seeds must be a whole number from 1 to {MAX_SEEDS}, got `{}`",
                    args.seeds
                )));
            }
        };
        let last = args.first_seed.checked_add(count - 1).ok_or_else(|| {
            Failure::bad(format!(
                "--first-seed {} with --seeds {count} goes beyond the largest seed, {}",
                args.first_seed,
                u64::MAX
            ))
        })?;
        Ok(Self {
            env: env.clone(),
            env_args: args.env_args.pairs()?,
            agent: agent.clone(),
            settings: parse_pairs("--set", &args.settings)?,
            seeds: (args.first_seed..=last).collect(),
            budget: super::run::parse_budget(args.episodes.as_deref(), args.steps.as_deref())?
                .map(Into::into),
            eval_episodes: args.eval_episodes,
        })
    }

    /// An arm of `agent` with the shared settings and then `extra`.
    fn arm(&self, agent: &str, label: &str, extra: &[(&String, &String)]) -> Arm {
        let mut settings = self.settings.clone();
        settings.extend(extra.iter().map(|(k, v)| (k.to_string(), v.to_string())));
        Arm {
            label: label.to_string(),
            agent: agent.to_string(),
            settings,
        }
    }

    /// Refuses an unknown hyperparameter (naming those there are) and two values that are
    /// the same value (`0.1` and `0.10`): two arms would train the same runs.
    fn distinct(&self, agent: &str, name: &str, values: &[String], flag: &str) -> Result<(), Failure> {
        let session = Session::new(SessionConfig {
            load: None,
            env_id: self.env.clone(),
            env_args: self.env_args.clone(),
            agent: agent.to_string(),
            settings: self.settings.clone(),
            seed: self.seeds[0],
        })?;
        let specs = session.param_specs();
        let spec = params::find(agent, &specs, name).map_err(|e| Failure::bad(format!("{flag}: {e}")))?;
        let parsed = values
            .iter()
            .map(|v| spec.parse(v).map_err(|e| Failure::bad(format!("{flag}: {e}"))))
            .collect::<Result<Vec<_>, _>>()?;
        for (i, a) in parsed.iter().enumerate() {
            if let Some(j) = parsed[..i].iter().position(|b| b == a) {
                return Err(Failure::bad(format!(
                    "{flag} {name}: `{}` and `{}` are the same value; give different ones",
                    values[j], values[i]
                )));
            }
        }
        Ok(())
    }

    fn plan(self, varied: Varied, arms: Vec<Arm>) -> Result<Plan, Failure> {
        let plan = Plan {
            env: self.env,
            env_args: self.env_args,
            varied,
            arms,
            seeds: self.seeds,
            budget: self.budget,
            eval_episodes: self.eval_episodes,
        };
        if plan.total_runs() > MAX_RUNS {
            return Err(Failure::bad(format!(
                "{} arms × {} seeds is {} runs; a comparison has at most {MAX_RUNS} (every run's curve is kept for the summary): give fewer --seeds or values",
                plan.arms.len(),
                plan.seeds.len(),
                plan.total_runs()
            )));
        }
        plan.check().map_err(Failure::bad)?;
        Ok(plan)
    }
}

/// `NAME=V1,V2[,…]` → the name and 2 to 4 values (split on `;` when there is one, for
/// values that are lists).
fn values_of(flag: &str, text: &str) -> Result<(String, Vec<String>), Failure> {
    let (name, values) = parse_pairs(flag, &[text.to_string()])?
        .pop()
        .expect("one pair for one item");
    let sep = if values.contains(';') { ';' } else { ',' };
    let values: Vec<String> = values.split(sep).map(|v| v.trim().to_string()).collect();
    if values.iter().any(String::is_empty) {
        return Err(Failure::bad(format!(
            "{flag} `{text}`: a value is empty; give NAME=V1,V2 with 2 to {MAX_ARMS} values"
        )));
    }
    count_ok(&format!("{flag} {name}"), values.len(), "value")?;
    Ok((name, values))
}

/// 2 to [`MAX_ARMS`] values (`of`: "value" or "agent").
fn count_ok(what: &str, n: usize, of: &str) -> Result<(), Failure> {
    if (2..=MAX_ARMS).contains(&n) {
        Ok(())
    } else {
        let s = if n == 1 { "" } else { "s" };
        Err(Failure::bad(format!(
            "{what}: {n} {of}{s} given; compare 2 to {MAX_ARMS}"
        )))
    }
}

/// The first item that comes twice (case-insensitively).
fn repeated(items: &[String]) -> Option<&String> {
    items
        .iter()
        .enumerate()
        .find(|(i, a)| items[..*i].iter().any(|b| b.eq_ignore_ascii_case(a)))
        .map(|(_, a)| a)
}

/// `--threads N`, 1 to 256; the machine's cores when not given.
fn threads(text: Option<&str>) -> Result<usize, Failure> {
    match text {
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
        Some(t) => match t.trim().parse::<usize>() {
            Ok(n) if (1..=256).contains(&n) => Ok(n),
            _ => Err(Failure::bad(format!(
                "--threads must be a whole number from 1 to 256, got `{t}`"
            ))),
        },
    }
}

/// `--shard I/N`: 1 ≤ I ≤ N ≤ the number of runs.
fn shard_of(text: &str, total: usize) -> Result<(usize, usize), Failure> {
    let bad = || {
        Failure::bad(format!(
            "--shard must be I/N with 1 ≤ I ≤ N ≤ {total} (the plan's runs), e.g. 2/4; got `{text}`"
        ))
    };
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n) = (
        i.trim().parse::<usize>().map_err(|_| bad())?,
        n.trim().parse::<usize>().map_err(|_| bad())?,
    );
    if i == 0 || i > n || n > total {
        return Err(bad());
    }
    Ok((i, n))
}

/// Trains the plan (or its shard) on all threads and reports.
fn execute(plan: Plan, args: &ManyRunsArgs, out: &CompareOutput) -> Result<(), Failure> {
    let threads = threads(args.threads.as_deref())?;
    let shard = args
        .shard
        .as_deref()
        .map(|s| shard_of(s, plan.total_runs()))
        .transpose()?;
    match shard {
        // Checked before hours of training, not after.
        None => {
            out_checked(out)?;
        }
        Some(_) if out.json || out.csv.is_some() || out.plot.is_some() => {
            return Err(Failure::bad(
                "--shard prints its runs as JSON lines for --merge; give --json, --csv and --plot to `compare --merge`",
            ));
        }
        Some(_) => {}
    }
    let indices = match shard {
        Some((i, n)) => engine::shard(plan.total_runs(), i, n),
        None => (0..plan.total_runs()).collect(),
    };
    let start = Instant::now();
    let runs = train_with_progress(&plan, &indices, threads)?;
    eprintln!(
        "{} runs on {} threads in {:.1} s",
        runs.len(),
        threads.min(runs.len().max(1)),
        start.elapsed().as_secs_f64()
    );
    match shard {
        Some((i, n)) => {
            let plan_line = serde_json::json!({"type": "plan", "shard": [i, n], "plan": plan});
            let mut text = plan_line.to_string() + "\n";
            for run in &runs {
                let mut line = serde_json::to_value(run).expect("runs are plain numbers and strings");
                line["type"] = "run".into();
                text.push_str(&line.to_string());
                text.push('\n');
            }
            print!("{text}");
            Ok(())
        }
        None => report(&plan, &runs, out),
    }
}

/// The runs, with a progress bar on stderr when a person watches.
fn train_with_progress(plan: &Plan, indices: &[usize], threads: usize) -> Result<Vec<RunResult>, Failure> {
    let control = Control::default();
    let finished = std::sync::atomic::AtomicBool::new(false);
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(indices.len() as u64);
        let style = indicatif::ProgressStyle::with_template("{wide_bar} {pos}/{len} runs  {elapsed}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        bar.set_style(style);
        bar
    });
    let result = std::thread::scope(|scope| {
        if let Some(bar) = &bar {
            scope.spawn(|| {
                while !finished.load(Ordering::SeqCst) {
                    bar.set_position(control.done.load(Ordering::SeqCst) as u64);
                    std::thread::sleep(Duration::from_millis(100));
                }
            });
        }
        let result = engine::train_runs(plan, indices, threads, &control);
        finished.store(true, Ordering::SeqCst);
        result
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    Ok(result?.expect("nothing cancels a command's runs"))
}

/// The checks on the output options that need no training: the band's name, the plot's
/// format.
fn out_checked(out: &CompareOutput) -> Result<plot::BandKind, Failure> {
    let band = plot::BandKind::parse(&out.band)?;
    if let Some(path) = &out.plot {
        plot::check_path(path)?;
    }
    Ok(band)
}

/// The table or JSON on stdout, and the CSV and plot files asked for.
fn report(plan: &Plan, runs: &[RunResult], out: &CompareOutput) -> Result<(), Failure> {
    let band = out_checked(out)?;
    let summary = Summary::of(plan, runs);
    let write = |path: &Path, what: &str, text: &str| {
        crate::files::write_atomically(path, text.as_bytes())
            .map_err(|e| Failure::bad(format!("cannot write {what} file `{}`: {e}", path.display())))
    };
    if let Some(path) = &out.csv {
        write(path, "--csv", &table::csv(plan, runs, &summary))?;
    }
    if let Some(path) = &out.plot {
        write(path, "--plot", &plot::svg(plan, &summary, band)?)?;
    }
    if out.json {
        let json = serde_json::json!({"type": "compare", "plan": plan, "summary": summary});
        println!("{json}");
    } else {
        print!("{}", table::text(plan, &summary));
    }
    Ok(())
}

/// Reads `--shard` outputs: one plan in all of them, each run once.
fn read_shards(files: &[std::path::PathBuf]) -> Result<(Plan, Vec<RunResult>), Failure> {
    let mut plan: Option<(Plan, String)> = None;
    let mut runs = Vec::new();
    for file in files {
        let name = file.display().to_string();
        let text = std::fs::read_to_string(file)
            .map_err(|e| Failure::bad(format!("cannot read --merge file `{name}`: {e}")))?;
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let not_shard = |line: usize, why: String| {
            Failure::bad(format!(
                "{name}:{}: {why}; --merge takes the JSON lines `compare --shard I/N` prints",
                line + 1
            ))
        };
        let (n, first) = lines
            .next()
            .ok_or_else(|| not_shard(0, "the file is empty".to_string()))?;
        let head: serde_json::Value = serde_json::from_str(first).map_err(|e| not_shard(n, e.to_string()))?;
        if head["type"] != "plan" {
            return Err(not_shard(n, "the first line is not a plan line".to_string()));
        }
        let this: Plan =
            serde_json::from_value(head["plan"].clone()).map_err(|e| not_shard(n, e.to_string()))?;
        match &plan {
            None => plan = Some((this, name.clone())),
            Some((p, from)) if *p != this => {
                return Err(Failure::bad(format!(
                    "`{name}` holds another comparison than `{from}` (a different environment, arms, seeds or budget): merge the shards of one command"
                )));
            }
            Some(_) => {}
        }
        for (n, line) in lines {
            let run: RunResult = serde_json::from_str(line).map_err(|e| not_shard(n, e.to_string()))?;
            runs.push(run);
        }
    }
    let (plan, _) = plan.expect("--merge takes one file at least");
    let runs = engine::merge(&plan, runs).map_err(|e| Failure::bad(format!("--merge: {e}")))?;
    Ok((plan, runs))
}
