//! Robustness of the script mode. The parser takes any text without panicking; random
//! scripts — keys, typed text, panel edits, training, sweeps, evaluations, page and size
//! changes — run on every lesson at several sizes without a panic. (Random keys alone are
//! covered by `tests/ui_random_keys.rs`; this adds what only scripts do.)

use crate::support::words;
use proptest::prelude::*;
use rand::RngExt;
use rltutor::app::key::KEY_NAMES;
use rltutor::script::command::{self, ScriptCommand};
use rltutor::script::parse;
use rltutor::script::{Executor, Stop};
use std::sync::LazyLock;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn the_parser_takes_any_text(text in any::<String>()) {
        let _ = parse::parse(&text);
    }

    #[test]
    fn the_parser_takes_any_arguments_to_every_command(
        word in prop::sample::select(vec![
            "size", "menu", "lesson", "key", "type", "seed", "set", "train", "sweep", "wait", "tick", "eval",
            "expect", "expect screen", "expect no screen", "expect metric", "snapshot", "print",
        ]),
        args in prop::collection::vec(
            prop_oneof![
                "[a-z_]{0,8}",
                "-?[0-9]{0,25}(\\.[0-9]{0,4})?",
                "[0-9]{1,5}[xX×][0-9]{0,5}",
                prop::sample::select(vec![">=", "<=", ">", "<", "==", "=", "\"", "\"a\\\"", "\\", "steps",
                    "episodes", "frames", "ctrl-", "ctrl-c", "space", "NaN", "inf", "1e400", "#"]).prop_map(String::from),
                any::<String>(),
            ],
            0..5,
        ),
    ) {
        let line = format!("{word} {}", args.join(" "));
        if let Ok(lines) = parse::parse(&line) {
            // What parses is within the limits the executor relies on.
            for l in lines {
                match l.command {
                    ScriptCommand::Size { width, height } => {
                        prop_assert!((1..=command::MAX_SIDE).contains(&width));
                        prop_assert!((1..=command::MAX_SIDE).contains(&height));
                    }
                    ScriptCommand::Eval(n) => prop_assert!((1..=rltutor::cli::MAX_EVAL_EPISODES).contains(&n)),
                    ScriptCommand::ExpectMetric { value, .. } => prop_assert!(value.is_finite()),
                    ScriptCommand::Set { value, .. } => prop_assert!(value.chars().count() <= command::MAX_VALUE_LEN),
                    _ => {}
                }
            }
        }
    }
}

/// The key names scripts accept (`ctrl-X` is a pattern, and `delete` was not in the list
/// this test's seed was chosen with), then the letters and digits the lessons bind.
static KEYS: LazyLock<Vec<&str>> = LazyLock::new(|| {
    let names = KEY_NAMES
        .iter()
        .copied()
        .filter(|n| !matches!(*n, "delete" | "ctrl-X"));
    names
        .chain(words("n f g c H p r ? + - h j k l d s x 0 1 5 e q"))
        .collect()
});
const PARAMS: &[&str] = &[
    "alpha",
    "gamma",
    "epsilon",
    "epsilon_decay",
    "epsilon_min",
    "theta",
    "env.is_slippery",
    "env.map_name",
    "learning_rate",
    "hidden",
    "bogus",
];
const VALUES: &[&str] = &[
    "0.5", "0.99", "1", "0", "-1", "2", "1e-12", "abc", "true", "false", "8x8", "64,64", "1e400",
];
const SIZES: &[(u16, u16)] = &[(80, 24), (100, 30), (40, 12), (200, 60), (1, 1)];

fn pick<'a>(rng: &mut rltutor::rl::seeding::Rng, items: &[&'a str]) -> &'a str {
    items[rng.random_range(0..items.len())]
}

/// One random script line (small amounts, so that every lesson stays quick).
fn random_line(rng: &mut rltutor::rl::seeding::Rng, lesson_ids: &[&str]) -> String {
    match rng.random_range(0..20) {
        0..=8 => format!("key {}", pick(rng, &KEYS)),
        9 => format!("type {}", pick(rng, VALUES)),
        10 => format!("set {} {}", pick(rng, PARAMS), pick(rng, VALUES)),
        11 => format!("train {} steps", rng.random_range(1..200)),
        12 => format!("train {} episodes", rng.random_range(1..4)),
        13 => format!("sweep {}", rng.random_range(1..5)),
        14 => format!("wait {} frames", rng.random_range(1..4)),
        15 => format!("eval {}", rng.random_range(1..4)),
        16 => format!("seed {}", rng.random_range(0..5)),
        17 => format!("lesson {}", pick(rng, lesson_ids)),
        18 => {
            let (w, h) = SIZES[rng.random_range(0..SIZES.len())];
            format!("size {w}x{h}")
        }
        _ => "print metrics".to_string(),
    }
}

#[test]
fn random_scripts_on_every_lesson_never_panic() {
    let lessons = rltutor::lesson::builtin();
    let ids: Vec<&str> = lessons.iter().map(|l| l.id.as_str()).collect();
    let mut rng = rltutor::rl::seeding::stream(11, "script-random");
    let mut sink: Vec<u8> = Vec::new();
    let mut stops = 0usize;
    let mut lines_run = 0usize;
    // About 6000 lines in all, however many lessons there are, so the test stays quick.
    let per_round = (6000 / (ids.len() * SIZES.len())).max(100);
    for (round, id) in ids.iter().cycle().take(ids.len() * SIZES.len()).enumerate() {
        let size = SIZES[round % SIZES.len()];
        let mut executor = Executor::new(lessons.clone(), size, &mut sink);
        let mut text = format!("lesson {id}\n");
        for _ in 0..per_round {
            text.push_str(&random_line(&mut rng, &ids));
            text.push('\n');
        }
        let lines = parse::parse(&text).expect("the generated lines parse");
        for line in &lines {
            if executor.app.quit {
                // The tutor quit (Esc on the menu, q): a new session carries on.
                executor = Executor::new(lessons.clone(), size, &mut sink);
            }
            match executor.execute(line) {
                Ok(()) => {}
                Err(Stop::Bad(why) | Stop::Failed(why)) => {
                    assert!(!why.is_empty(), "line {}: an empty reason", line.number);
                    stops += 1;
                }
            }
            // Every screen is drawn at the size in force.
            let _ = executor.screen();
            lines_run += 1;
        }
        drop(executor);
        sink.clear();
    }
    assert!(lines_run >= per_round * ids.len() * SIZES.len());
    // Some of the random lines were refused (bad values, wrong page kinds) with a reason.
    assert!(stops > 0);
}
