//! A claim's runs: the page's setup with the claim's settings, once per seed and range end.

use crate::lesson::model::{Claim, Setup};
use crate::lesson::value_text;
use crate::train::runner::RunSpec;

/// One run of a claim: the spec to run, the seed, and the end of the `across` range it is
/// at (if any).
#[derive(Clone, Debug)]
pub(super) struct Job {
    pub(super) spec: RunSpec,
    pub(super) label: String,
}

/// The runs a claim stands for, or why it cannot be run. `setup` is the one in force on
/// the claim's page.
pub(super) fn jobs(setup: &Setup, claim: &Claim) -> Result<Vec<Job>, String> {
    let base = with_overrides(setup, claim, &claim.set)?;
    let ends: Vec<(String, Option<toml::Value>)> = match &claim.across {
        None => vec![(String::new(), None)],
        Some(name) => {
            let editable =
                setup.editable.iter().find(|e| &e.name == name).ok_or_else(|| {
                    format!("`across = \"{name}\"` is not an editable setting of this page")
                })?;
            let (Some(min), Some(max)) = (editable.min, editable.max) else {
                return Err(format!(
                    "`across = \"{name}\"` needs the editable range to have both min and max"
                ));
            };
            [min, max]
                .into_iter()
                .map(|x| (format!("{name}={x}"), Some(toml::Value::Float(x))))
                .collect()
        }
    };
    let first = claim.seed.unwrap_or(setup.seed);
    let count = claim.seeds.unwrap_or(1).max(1);
    let mut out = Vec::new();
    for (end_label, value) in &ends {
        let spec = match (value, &claim.across) {
            (Some(v), Some(name)) => {
                let mut set = claim.set.clone();
                set.insert(name.clone(), integral(v, setup, name));
                with_overrides(setup, claim, &set)?
            }
            _ => base.clone(),
        };
        for seed in first..first + count {
            let mut spec = spec.clone();
            match &mut spec {
                RunSpec::Agent(c) => c.seed = seed,
                RunSpec::Planner(c) => c.seed = seed,
            }
            let label = match (end_label.is_empty(), count) {
                (true, 1) => String::new(),
                (true, _) => format!("seed {seed}"),
                (false, 1) => end_label.clone(),
                (false, _) => format!("{end_label} seed {seed}"),
            };
            out.push(Job { spec, label });
        }
    }
    Ok(out)
}

/// An `across` end for an integer setting is written as an integer (`n_steps=5`, not `5.0`).
fn integral(value: &toml::Value, setup: &Setup, name: &str) -> toml::Value {
    let whole = setup
        .agent
        .as_ref()
        .and_then(|a| a.settings.get(name))
        .is_some_and(toml::Value::is_integer)
        || value
            .as_float()
            .is_some_and(|x| x.fract() == 0.0 && !matches!(name, "gamma" | "theta"));
    match value.as_float() {
        Some(x) if whole && !name.starts_with("env.") => toml::Value::Integer(x as i64),
        _ => value.clone(),
    }
}

/// The page's setup with the claim's planner and settings applied.
fn with_overrides(
    setup: &Setup,
    claim: &Claim,
    set: &std::collections::BTreeMap<String, toml::Value>,
) -> Result<RunSpec, String> {
    let mut setup = setup.clone();
    if let Some(planner) = &claim.planner {
        setup.planner = Some(planner.clone());
        setup.agent = None;
    }
    if let Some(kind) = &claim.agent {
        setup.planner = None;
        setup.agent = Some(crate::lesson::model::AgentSetup {
            kind: kind.clone(),
            settings: Default::default(),
            load: None,
        });
    }
    let mut spec = setup.run_spec();
    for (name, value) in set {
        let text = value_text(value).ok_or_else(|| format!("set.{name}: not a plain value"))?;
        if let Some(arg) = name.strip_prefix("env.") {
            let args = match &mut spec {
                RunSpec::Agent(c) => &mut c.env_args,
                RunSpec::Planner(c) => &mut c.env_args,
            };
            args.retain(|(k, _)| k != arg);
            args.push((arg.to_string(), text));
            continue;
        }
        match &mut spec {
            RunSpec::Agent(c) => c.settings.push((name.clone(), text)),
            RunSpec::Planner(c) => {
                let x = value
                    .as_float()
                    .or_else(|| value.as_integer().map(|i| i as f64))
                    .ok_or_else(|| format!("set.{name}: expected a number"))?;
                match name.as_str() {
                    "gamma" => c.gamma = x,
                    "theta" => c.theta = x,
                    _ => return Err(format!("set.{name}: a planner's settings are gamma and theta")),
                }
            }
        }
    }
    Ok(spec)
}
