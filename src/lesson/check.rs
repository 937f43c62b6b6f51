//! The checks a lesson file must pass beyond its types: the environment, agent and planner
//! exist, every setting is in range, editable settings name real ones, challenge thresholds
//! make sense, placeholders are known. Each problem names its field; [`super::parse`] adds
//! the file and line.

use super::locate::{FieldPath, Seg};
use super::model::{Challenge, Goal, Lesson, Setup};
use super::{Problem, text};
use crate::rl::agents::{self, EnvInfo, MakeAgentError};
use crate::rl::envs;
use crate::rl::params::{self, ParamKind, ParamSpec};
use crate::rl::planning;
use toml::de::{DeTable, DeValue};

/// The planner methods a setup may name (the planner's own list).
pub const PLANNER_METHODS: &[&str] = planning::Method::NAMES;
/// The policies policy evaluation can evaluate.
pub const EVALUATED_POLICIES: &[&str] = planning::Policy::NAMES;
/// The metrics an `evaluate` challenge can grade.
pub const METRICS: &[&str] = &["mean_return", "success_rate", "mean_minus_std"];

/// Checks a lesson. An empty list means it is valid.
pub fn validate(lesson: &Lesson) -> Vec<Problem> {
    let root = FieldPath::root();
    let mut problems = Vec::new();
    let mut push = |field: FieldPath, message: String| problems.push(Problem::new(field, message));

    if lesson.id.is_empty()
        || !lesson
            .id
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
    {
        push(
            root.key("id"),
            format!(
                "`{}` is not a lesson id: use lowercase letters, digits and `-` (e.g. `frozen-lake`)",
                lesson.id
            ),
        );
    }
    for (name, value) in [("title", &lesson.title), ("summary", &lesson.summary)] {
        if value.trim().is_empty() {
            push(root.key(name), "must not be empty".to_string());
        }
    }
    if lesson.pages.is_empty() {
        push(
            root.key("page"),
            "a lesson needs at least one page (`[[page]]` with `title` and `text`)".to_string(),
        );
    }

    let mut facts = vec![check_setup(&lesson.setup, &root.key("setup"), &mut problems)];
    for (i, page) in lesson.pages.iter().enumerate() {
        let path = root.key("page").index(i);
        if page.title.trim().is_empty() {
            problems.push(Problem::new(path.key("title"), "must not be empty"));
        }
        if page.text.trim().is_empty() {
            problems.push(Problem::new(path.key("text"), "must not be empty"));
        }
        if let Some(setup) = &page.setup {
            facts.push(check_setup(setup, &path.key("setup"), &mut problems));
        }
    }

    // Placeholders: the live numbers, plus the hyperparameters and environment arguments
    // (`env.NAME`) of the setup in force on that page — what the screen can show there.
    let mut in_force = 0;
    for (i, page) in lesson.pages.iter().enumerate() {
        if page.setup.is_some() {
            in_force += 1;
        }
        let mut settings: Vec<String> = Vec::new();
        let page_facts = facts.get(in_force).and_then(Option::as_ref);
        if page_facts.is_none_or(|f| f.agent_failed) {
            // The setup's environment or agent is already reported as wrong.
            continue;
        }
        if let Some(f) = page_facts {
            settings.extend(f.params.iter().map(|s| s.name.to_string()));
            settings.extend(f.env_args.iter().map(|a| format!("env.{a}")));
        }
        settings.retain(|s| !text::PLACEHOLDERS.contains(&s.as_str()));
        for name in text::placeholders(&page.text) {
            let known = text::PLACEHOLDERS.contains(&name) || settings.iter().any(|k| k == name);
            if !known && !text::is_state_value(name) {
                let mut refs: Vec<&str> = text::PLACEHOLDERS.to_vec();
                refs.extend(settings.iter().map(String::as_str));
                problems.push(Problem::new(
                    root.key("page").index(i).key("text"),
                    format!(
                        "unknown placeholder `{{{name}}}`{}; a page can show {}, V(STATE){}{} (write `{{{{` for a literal brace)",
                        params::did_you_mean(name, &refs),
                        text::PLACEHOLDERS.join(", "),
                        if settings.is_empty() { "" } else { ", and this page's settings: " },
                        settings.join(", ")
                    ),
                ));
            }
        }
    }

    if let Some(challenge) = &lesson.challenge {
        let setup_facts = check_setup(lesson.challenge_setup(), &FieldPath::root(), &mut Vec::new());
        check_challenge(lesson, challenge, setup_facts.as_ref(), &mut problems);
    }
    problems
}

/// What a valid setup's environment and agent turned out to be.
struct Facts {
    env_args: Vec<&'static str>,
    params: Vec<ParamSpec>,
    n_states: Option<usize>,
    n_actions: usize,
    has_agent: bool,
    has_planner: bool,
    /// The agent could not be made (already reported): its settings are unknown, so names
    /// that might be its hyperparameters are not reported again.
    agent_failed: bool,
    /// The most an episode can return: step limit × the largest |reward| (when both are known).
    max_return: Option<f64>,
}

fn check_setup(setup: &Setup, path: &FieldPath, problems: &mut Vec<Problem>) -> Option<Facts> {
    let env_args = setup.env_arg_pairs();
    for (name, value) in &setup.env_args {
        if super::value_text(value).is_none() {
            problems.push(Problem::new(
                path.key("env_args").key(name),
                "must be a number, a word, true/false or a list".to_string(),
            ));
        }
    }
    let env = match envs::make(&setup.env, &env_args) {
        Ok(env) => env,
        Err(e) => {
            let field = match &e {
                crate::rl::env::EnvError::UnknownArg { key, .. }
                | crate::rl::env::EnvError::BadArg { key, .. } => path.key("env_args").key(key),
                _ => path.key("env"),
            };
            problems.push(Problem::new(field, e.to_string()));
            return None;
        }
    };
    let entry_args: Vec<&'static str> = envs::entries()
        .iter()
        .find(|e| {
            e.id.eq_ignore_ascii_case(&setup.env)
                || e.aliases.iter().any(|a| a.eq_ignore_ascii_case(&setup.env))
        })
        .map(|e| e.args().iter().map(|a| a.name).collect())
        .unwrap_or_default();
    let info = EnvInfo::of(env.as_ref());
    let mut facts = Facts {
        env_args: entry_args,
        params: Vec::new(),
        n_states: info.observation_space.n_states(),
        n_actions: info.n_actions,
        has_agent: setup.agent.is_some(),
        has_planner: setup.planner.is_some(),
        agent_failed: false,
        max_return: env
            .max_episode_steps()
            .zip(info.max_abs_reward)
            .map(|(steps, r)| steps as f64 * r),
    };

    if setup.agent.is_some() && setup.planner.is_some() {
        problems.push(Problem::new(
            path.key("planner"),
            "a setup has an agent that trains or a planner that sweeps, not both".to_string(),
        ));
    }

    if let Some(agent) = &setup.agent {
        let apath = path.key("agent");
        for (name, value) in &agent.settings {
            if super::value_text(value).is_none() {
                problems.push(Problem::new(
                    apath.key("settings").key(name),
                    "must be a number, a word, true/false or a list".to_string(),
                ));
            }
        }
        let settings = agent.setting_pairs();
        match agents::make(&agent.kind, &info, &settings, 0) {
            Ok(made) => facts.params = made.param_specs(),
            Err(err) => match agents::make(&agent.kind, &info, &[], 0) {
                // The kind is fine: find every bad setting, one at a time.
                Ok(bare) => {
                    let specs = bare.param_specs();
                    let before = problems.len();
                    for (name, value) in &settings {
                        let checked =
                            params::find(bare.kind(), &specs, name).and_then(|spec| spec.parse(value));
                        if let Err(e) = checked {
                            problems.push(Problem::new(apath.key("settings").key(name), e.to_string()));
                        }
                    }
                    if problems.len() == before {
                        problems.push(Problem::new(apath.key("settings"), err.to_string()));
                    }
                    facts.params = specs;
                }
                Err(_) => {
                    let field = match &err {
                        MakeAgentError::Param(params::ParamError::Unknown { name, .. })
                        | MakeAgentError::Param(params::ParamError::Invalid { name, .. }) => {
                            apath.key("settings").key(name)
                        }
                        _ => apath.key("kind"),
                    };
                    problems.push(Problem::new(field, err.to_string()));
                    facts.agent_failed = true;
                }
            },
        }
    }

    if let Some(planner) = &setup.planner {
        let ppath = path.key("planner");
        if planning::Method::parse(&planner.method).is_none() {
            problems.push(Problem::new(
                ppath.key("method"),
                format!(
                    "unknown planner method `{}`{}; methods are: {}",
                    planner.method,
                    params::did_you_mean(&planner.method, PLANNER_METHODS),
                    PLANNER_METHODS.join(", ")
                ),
            ));
        }
        if !(0.0..=1.0).contains(&planner.gamma) {
            problems.push(Problem::new(
                ppath.key("gamma"),
                format!("gamma must be a number in [0, 1], got `{}`", planner.gamma),
            ));
        }
        if let Some(theta) = planner.theta
            && !(theta.is_finite() && theta > 0.0)
        {
            problems.push(Problem::new(
                ppath.key("theta"),
                format!("theta must be a positive number (e.g. 1e-10), got `{theta}`"),
            ));
        }
        if let Some(policy) = &planner.policy {
            if planning::Method::parse(&planner.method) != Some(planning::Method::PolicyEvaluation) {
                problems.push(Problem::new(
                    ppath.key("policy"),
                    format!(
                        "`policy` is only for method = \"policy-evaluation\", not `{}`",
                        planner.method
                    ),
                ));
            } else if planning::Policy::parse(policy).is_none() {
                problems.push(Problem::new(
                    ppath.key("policy"),
                    format!(
                        "unknown policy `{policy}`; accepted: {}",
                        EVALUATED_POLICIES.join(", ")
                    ),
                ));
            }
        }
        if env.tabular().is_none() {
            problems.push(Problem::new(
                path.key("env"),
                format!(
                    "a planner needs a transition table, and `{}` has none; use an agent instead",
                    setup.env
                ),
            ));
        }
    }

    check_editable(setup, path, &facts, problems);
    Some(facts)
}

fn check_editable(setup: &Setup, path: &FieldPath, facts: &Facts, problems: &mut Vec<Problem>) {
    for (i, editable) in setup.editable.iter().enumerate() {
        let epath = path.key("editable").index(i);
        let name = editable.name.as_str();
        if setup.editable[..i].iter().any(|e| e.name == name) {
            problems.push(Problem::new(
                epath.key("name"),
                format!("`{name}` is listed twice"),
            ));
        }
        let (min, max) = (editable.min, editable.max);
        for (key, bound) in [("min", min), ("max", max)] {
            if let Some(x) = bound
                && !x.is_finite()
            {
                problems.push(Problem::new(
                    epath.key(key),
                    format!("must be a finite number, got `{x}`"),
                ));
            }
        }
        if let (Some(lo), Some(hi)) = (min, max)
            && lo > hi
        {
            problems.push(Problem::new(
                epath.key("min"),
                format!("min ({lo}) is above max ({hi})"),
            ));
        }

        // What the name refers to, and the range it allows.
        let range: Option<(f64, f64)> = if let Some(arg) = name.strip_prefix("env.") {
            if !facts.env_args.contains(&arg) {
                problems.push(Problem::new(
                    epath.key("name"),
                    format!(
                        "`{}` has no argument `{arg}`{}; its arguments are: {}",
                        setup.env,
                        params::did_you_mean(arg, &facts.env_args),
                        facts.env_args.join(", ")
                    ),
                ));
                continue;
            }
            // The environment itself says which values it takes: make it with each bound.
            for (key, bound) in [("min", min), ("max", max)] {
                if let Some(x) = bound {
                    let mut args = setup.env_arg_pairs();
                    args.retain(|(k, _)| k != arg);
                    args.push((arg.to_string(), x.to_string()));
                    if let Err(e) = envs::make(&setup.env, &args) {
                        problems.push(Problem::new(epath.key(key), e.to_string()));
                    }
                }
            }
            None
        } else if let Some(spec) = facts.params.iter().find(|s| s.name == name) {
            match spec.kind {
                ParamKind::Float { min, max, .. } => Some((min, max)),
                ParamKind::Int { min, max } => Some((min as f64, max as f64)),
                _ => {
                    if min.is_some() || max.is_some() {
                        problems.push(Problem::new(
                            epath.key("min"),
                            format!("`{name}` is {}, so it takes no min/max", spec.accepted()),
                        ));
                    }
                    None
                }
            }
        } else if facts.has_planner && name == "gamma" {
            Some((0.0, 1.0))
        } else if facts.has_planner && name == "theta" {
            Some((f64::MIN_POSITIVE, 1.0))
        } else if facts.agent_failed {
            continue;
        } else {
            let mut names: Vec<&str> = facts.params.iter().map(|s| s.name).collect();
            if facts.has_planner {
                names.extend(["gamma", "theta"]);
            }
            let env_names: Vec<String> = facts.env_args.iter().map(|a| format!("env.{a}")).collect();
            names.extend(env_names.iter().map(String::as_str));
            let what = if facts.has_agent || facts.has_planner {
                ""
            } else {
                " (this setup has neither an agent nor a planner)"
            };
            problems.push(Problem::new(
                epath.key("name"),
                format!(
                    "`{name}` is not a setting of this setup{}{what}; editable here: {}",
                    params::did_you_mean(name, &names),
                    if names.is_empty() {
                        "nothing".to_string()
                    } else {
                        names.join(", ")
                    }
                ),
            ));
            continue;
        };
        if let Some((lo, hi)) = range {
            for (key, bound) in [("min", min), ("max", max)] {
                if let Some(x) = bound
                    && !(lo..=hi).contains(&x)
                {
                    problems.push(Problem::new(
                        epath.key(key),
                        format!("{key} of `{name}` must be in [{lo}, {hi}], got `{x}`"),
                    ));
                }
            }
        }
    }
}

fn check_challenge(
    lesson: &Lesson,
    challenge: &Challenge,
    facts: Option<&Facts>,
    problems: &mut Vec<Problem>,
) {
    let path = FieldPath::root().key("challenge");
    let gpath = path.key("goal");
    for (name, value) in [
        ("description", &challenge.description),
        ("solution", &challenge.solution),
    ] {
        if value.trim().is_empty() {
            problems.push(Problem::new(path.key(name), "must not be empty"));
        }
    }
    for (i, hint) in challenge.hints.iter().enumerate() {
        if hint.trim().is_empty() {
            problems.push(Problem::new(path.key("hints").index(i), "an empty hint"));
        }
    }
    let last_page = FieldPath::root()
        .key("page")
        .index(lesson.pages.len().saturating_sub(1));
    match &challenge.goal {
        Goal::Evaluate {
            metric,
            threshold,
            eval_episodes,
            max_train_episodes,
        } => {
            if !METRICS.contains(&metric.as_str()) {
                problems.push(Problem::new(
                    gpath.key("metric"),
                    format!(
                        "unknown metric `{metric}`{}; metrics are: {}",
                        params::did_you_mean(metric, METRICS),
                        METRICS.join(", ")
                    ),
                ));
            }
            if !threshold.is_finite() || (metric == "success_rate" && !(0.0..=1.0).contains(threshold)) {
                let accepted = if metric == "success_rate" {
                    "a fraction in [0, 1]"
                } else {
                    "a finite number"
                };
                problems.push(Problem::new(
                    gpath.key("threshold"),
                    format!("threshold must be {accepted}, got `{threshold}`"),
                ));
            }
            if metric != "success_rate"
                && let Some(most) = facts.and_then(|f| f.max_return)
                && *threshold > most
            {
                problems.push(Problem::new(
                    gpath.key("threshold"),
                    format!(
                        "threshold {threshold} cannot be reached: an episode of `{}` returns at most {most}",
                        lesson.challenge_setup().env
                    ),
                ));
            }
            if let Some(n) = eval_episodes
                && !(1..=100_000).contains(n)
            {
                problems.push(Problem::new(
                    gpath.key("eval_episodes"),
                    format!("eval_episodes must be a whole number in [1, 100000], got `{n}`"),
                ));
            }
            if let Some(n) = max_train_episodes
                && *n == 0
            {
                problems.push(Problem::new(
                    gpath.key("max_train_episodes"),
                    "max_train_episodes must be at least 1".to_string(),
                ));
            }
            if facts.is_some_and(|f| !f.has_agent) {
                problems.push(Problem::new(
                    last_page.key("setup"),
                    "an `evaluate` challenge grades an agent, but the last page's setup has none".to_string(),
                ));
            }
        }
        Goal::Answer { answer, tolerance } => {
            if !answer.is_finite() {
                problems.push(Problem::new(
                    gpath.key("answer"),
                    format!("must be a finite number, got `{answer}`"),
                ));
            }
            if !(tolerance.is_finite() && *tolerance >= 0.0) {
                problems.push(Problem::new(
                    gpath.key("tolerance"),
                    format!("must be a number ≥ 0, got `{tolerance}`"),
                ));
            }
        }
        Goal::Policy { parts } => {
            if parts.is_empty() {
                problems.push(Problem::new(
                    gpath.key("parts"),
                    "a policy challenge needs at least one part",
                ));
            }
            if let Some(f) = facts {
                if !f.has_planner {
                    problems.push(Problem::new(
                        last_page.key("setup"),
                        "a `policy` challenge checks a planner's policy, but the last page's setup has none"
                            .to_string(),
                    ));
                }
                for (i, part) in parts.iter().enumerate() {
                    let ppath = gpath.key("parts").index(i);
                    if let Some(n) = f.n_states
                        && part.state >= n
                    {
                        problems.push(Problem::new(
                            ppath.key("state"),
                            format!(
                                "state {} is out of range: the environment has states 0..{n}",
                                part.state
                            ),
                        ));
                    }
                    if part.action >= f.n_actions {
                        problems.push(Problem::new(
                            ppath.key("action"),
                            format!(
                                "action {} is out of range: the environment has actions 0..{}",
                                part.action, f.n_actions
                            ),
                        ));
                    }
                }
            }
        }
    }
}

/// The keys each table of a lesson file accepts; `None` for free-form tables (env_args,
/// settings).
fn allowed_keys(path: &[Seg]) -> Option<&'static [&'static str]> {
    let keys: Vec<&str> = path
        .iter()
        .filter_map(|s| match s {
            Seg::Key(k) => Some(k.as_str()),
            Seg::Index(_) => None,
        })
        .collect();
    const SETUP: &[&str] = &["env", "env_args", "agent", "planner", "editable", "seed"];
    Some(match keys.as_slice() {
        [] => &["id", "title", "summary", "order", "setup", "page", "challenge"],
        ["setup"] | ["page", "setup"] => SETUP,
        [.., "agent"] => &["kind", "settings"],
        [.., "planner"] => &["method", "gamma", "theta", "policy"],
        [.., "editable"] => &["name", "min", "max"],
        ["page"] => &["title", "text", "setup"],
        ["challenge"] => &["description", "goal", "hints", "solution"],
        ["challenge", "goal"] => &[
            "kind",
            "metric",
            "threshold",
            "eval_episodes",
            "max_train_episodes",
            "answer",
            "tolerance",
            "parts",
        ],
        ["challenge", "goal", "parts"] => &["description", "state", "action"],
        _ => return None,
    })
}

/// Every key the lesson format does not know, each with the nearest known key, so that a
/// file with several typos gets them all reported at once (serde stops at the first).
pub fn unknown_keys(text: &str) -> Vec<Problem> {
    let Ok(root) = DeTable::parse(text) else {
        return Vec::new();
    };
    let mut problems = Vec::new();
    walk(root.get_ref(), &FieldPath::root(), &mut problems);
    problems
}

fn walk(table: &DeTable<'_>, path: &FieldPath, problems: &mut Vec<Problem>) {
    let Some(allowed) = allowed_keys(&path.0) else {
        return;
    };
    for (key, value) in table.iter() {
        let key = key.get_ref().as_ref();
        let here = path.key(key);
        if !allowed.contains(&key) {
            problems.push(Problem::new(
                here,
                format!(
                    "unknown key `{key}`{}; accepted here: {}",
                    params::did_you_mean(key, allowed),
                    allowed.join(", ")
                ),
            ));
            continue;
        }
        match value.get_ref() {
            DeValue::Table(t) => walk(t, &here, problems),
            DeValue::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    if let DeValue::Table(t) = item.get_ref() {
                        walk(t, &here.index(i), problems);
                    }
                }
            }
            _ => {}
        }
    }
}

/// toml's own error messages, with the nearest accepted word suggested for an unknown
/// variant (`evalute` → `evaluate`).
pub fn explain_toml_error(message: &str) -> String {
    let mut message = message.trim().trim_end_matches('.').to_string();
    // serde names Rust types; a teacher reads words.
    for (rust, words) in [
        ("expected u32", "expected a whole number ≥ 0"),
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected f64", "expected a number"),
        ("expected a sequence", "expected a list [...]"),
        ("expected a map", "expected a table"),
    ] {
        message = message.replace(rust, words);
    }
    let quoted: Vec<&str> = message.split('`').skip(1).step_by(2).collect();
    if message.starts_with("unknown variant") && quoted.len() > 1 {
        let suggestion = params::did_you_mean(quoted[0], &quoted[1..]);
        if !suggestion.is_empty() {
            return format!("{message}{suggestion}");
        }
    }
    message
}

/// The file's text with the keys at `paths` removed (re-serialized), or `None` if it does
/// not parse as TOML at all.
pub fn without_keys<'a>(text: &str, paths: impl Iterator<Item = &'a FieldPath>) -> Option<String> {
    let mut root = toml::Value::Table(toml::from_str(text).ok()?);
    for path in paths {
        let Some((Seg::Key(last), parents)) = path.0.split_last() else {
            continue;
        };
        let mut cursor = Some(&mut root);
        for seg in parents {
            cursor = match (cursor, seg) {
                (Some(toml::Value::Table(t)), Seg::Key(k)) => t.get_mut(k),
                (Some(toml::Value::Array(items)), Seg::Index(i)) => items.get_mut(*i),
                _ => None,
            };
        }
        if let Some(toml::Value::Table(t)) = cursor {
            t.remove(last);
        }
    }
    toml::to_string(&root).ok()
}

#[cfg(test)]
mod tests {
    /// The problems of a lesson made of a header, `body` and one page.
    fn problems(body: &str) -> Vec<String> {
        let text = format!(
            "id = \"t\"\ntitle = \"t\"\nsummary = \"s\"\norder = 1\n{body}\n[[page]]\ntitle = \"p\"\ntext = \"t\"\n"
        );
        match super::super::parse("t.toml", &text) {
            Ok(_) => Vec::new(),
            Err(found) => found.iter().map(|p| p.to_string()).collect(),
        }
    }

    fn assert_one(body: &str, expected: &str) {
        let found = problems(body);
        assert!(
            found.iter().any(|p| p.contains(expected)),
            "expected {expected:?} in {found:#?}"
        );
    }

    /// The key table that finds every typo must know every field of the model: a lesson
    /// with every optional field set, written out, has no unknown keys.
    #[test]
    fn the_key_table_matches_the_model() {
        use super::super::model::*;
        let setup = Setup {
            env: "GridWorld-4x3".into(),
            env_args: [("noise".to_string(), toml::Value::Float(0.1))].into(),
            agent: Some(AgentSetup {
                kind: "q-learning".into(),
                settings: [("alpha".to_string(), toml::Value::Float(0.5))].into(),
            }),
            planner: Some(PlannerSetup {
                method: "policy-evaluation".into(),
                gamma: 0.9,
                theta: Some(1e-6),
                policy: Some("uniform".into()),
            }),
            editable: vec![Editable {
                name: "alpha".into(),
                min: Some(0.1),
                max: Some(0.9),
            }],
            seed: 3,
        };
        let goals = [
            Goal::Evaluate {
                metric: "mean_return".into(),
                threshold: 1.0,
                eval_episodes: Some(10),
                max_train_episodes: Some(10),
            },
            Goal::Answer {
                answer: 0.6,
                tolerance: 0.01,
            },
            Goal::Policy {
                parts: vec![PolicyPart {
                    description: "d".into(),
                    state: 1,
                    action: 2,
                }],
            },
        ];
        for goal in goals {
            let lesson = Lesson {
                id: "full".into(),
                title: "t".into(),
                summary: "s".into(),
                order: 1,
                setup: setup.clone(),
                pages: vec![Page {
                    title: "p".into(),
                    text: "t".into(),
                    setup: Some(setup.clone()),
                }],
                challenge: Some(Challenge {
                    description: "d".into(),
                    goal,
                    hints: vec!["h".into()],
                    solution: "s".into(),
                }),
            };
            let text = toml::to_string(&lesson).unwrap();
            assert_eq!(super::unknown_keys(&text), Vec::new(), "{text}");
            assert_eq!(toml::from_str::<Lesson>(&text).unwrap(), lesson);
        }
    }

    #[test]
    fn a_valid_setup_has_no_problems() {
        let body = "[setup]\nenv = \"GridWorld-4x3\"\neditable = [{ name = \"env.noise\", min = 0.0, max = 0.5 }, { name = \"gamma\" }]\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 1.0\n";
        assert_eq!(problems(body), Vec::<String>::new());
    }

    #[test]
    fn environments_and_their_arguments_are_checked() {
        assert_one(
            "[setup]\nenv = \"FrozenLak-v1\"\n",
            "t.toml:6: setup.env: unknown environment `FrozenLak-v1`",
        );
        assert_one(
            "[setup]\nenv = \"FrozenLake-v1\"\nenv_args = { slippery = true }\n",
            "t.toml:7: setup.env_args.slippery:",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x3\"\neditable = [{ name = \"env.noise\", min = 0.0, max = 1.5 }]\n",
            "t.toml:7: setup.editable[1].max:",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x3\"\neditable = [{ name = \"env.nois\" }]\n",
            "setup.editable[1].name: `GridWorld-4x3` has no argument `nois` (did you mean `noise`?)",
        );
    }

    #[test]
    fn planners_are_checked() {
        assert_one(
            "[setup]\nenv = \"GridWorld-4x4\"\n[setup.planner]\nmethod = \"value-iteraton\"\ngamma = 1.0\n",
            "setup.planner.method: unknown planner method `value-iteraton` (did you mean `value-iteration`?)",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x4\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 1.5\n",
            "t.toml:9: setup.planner.gamma: gamma must be a number in [0, 1], got `1.5`",
        );
        assert_one(
            "[setup]\nenv = \"CartPole-v1\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 0.9\n",
            "setup.env: a planner needs a transition table",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x4\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 0.9\npolicy = \"uniform\"\n",
            "setup.planner.policy: `policy` is only for method = \"policy-evaluation\"",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x4\"\n[setup.agent]\nkind = \"random\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 0.9\n",
            "not both",
        );
    }

    #[test]
    fn agents_and_editable_settings_are_checked() {
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"q-lerning\"\n",
            "t.toml:8: setup.agent.kind: unknown agent `q-lerning` (did you mean `q-learning`?)",
        );
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"q-learning\"\nsettings = { epsilon_schedule = \"sometimes\" }\n",
            "setup.agent.settings.epsilon_schedule: epsilon_schedule must be one of: constant",
        );
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\neditable = [{ name = \"alpha\", min = 0.5, max = 0.1 }]\n[setup.agent]\nkind = \"q-learning\"\n",
            "setup.editable[1].min: min (0.5) is above max (0.1)",
        );
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\neditable = [{ name = \"epsilon_schedule\", min = 0.0 }]\n[setup.agent]\nkind = \"q-learning\"\n",
            "so it takes no min/max",
        );
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\neditable = [{ name = \"theta\" }]\n[setup.agent]\nkind = \"q-learning\"\n",
            "setup.editable[1].name: `theta` is not a setting of this setup",
        );
    }

    #[test]
    fn challenges_are_checked() {
        let setup = "[setup]\nenv = \"CartPole-v1\"\n[setup.agent]\nkind = \"random\"\n";
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evaluate\"\nmetric = \"mean_return\"\nthreshold = 600\n"
            ),
            "challenge.goal.threshold: threshold 600 cannot be reached: an episode of `CartPole-v1` returns at most 500",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evaluate\"\nmetric = \"succes_rate\"\nthreshold = 0.5\n"
            ),
            "unknown metric `succes_rate` (did you mean `success_rate`?)",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evaluate\"\nmetric = \"success_rate\"\nthreshold = 70\n"
            ),
            "threshold must be a fraction in [0, 1], got `70`",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"answer\"\nanswer = 0.6\ntolerance = -1\n"
            ),
            "challenge.goal.tolerance: must be a number ≥ 0",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evalute\"\n"
            ),
            "(did you mean `evaluate`?)",
        );
        let grid =
            "[setup]\nenv = \"GridWorld-4x3\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 1.0\n";
        assert_one(
            &format!(
                "{grid}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"policy\"\nparts = [{{ description = \"x\", state = 12, action = 4 }}]\n"
            ),
            "challenge.goal.parts[1].state: state 12 is out of range: the environment has states 0..12",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"policy\"\nparts = [{{ description = \"x\", state = 0, action = 0 }}]\n"
            ),
            "a `policy` challenge checks a planner's policy",
        );
    }

    #[test]
    fn placeholders_must_be_known_on_their_page() {
        let found = problems("[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"random\"\n");
        assert!(found.is_empty(), "{found:?}");
        let text = "id = \"t\"\ntitle = \"t\"\nsummary = \"s\"\norder = 1\n[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"q-learning\"\n[[page]]\ntitle = \"p\"\ntext = \"\"\"\nα = {alpha}, decay {epsilon_decay}\n{env.max_episode_steps} {V(3)}\nbatch {batch_size}\"\"\"\n";
        let found: Vec<String> = super::super::parse("t.toml", text)
            .unwrap_err()
            .iter()
            .map(|p| p.to_string())
            .collect();
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(
            found[0].starts_with("t.toml:14: page[1].text: unknown placeholder `{batch_size}`"),
            "{found:?}"
        );
    }
}
