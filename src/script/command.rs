//! What a script says: its commands, their limits and the comparisons `expect metric` makes.
//! [`super::parse`] reads a script's text into these.

use crate::app::Key;

/// Every command with its arguments, as the error message for an unknown command lists them.
pub const COMMANDS: &[&str] = &[
    "size WxH",
    "menu",
    "lesson ID",
    "key K [K...]",
    "type TEXT",
    "seed S",
    "set PARAM VALUE",
    "train N steps|episodes",
    "sweep N",
    "wait N frames (or tick N)",
    "eval N",
    "expect screen \"TEXT\"",
    "expect no screen \"TEXT\"",
    "expect metric NAME OP VALUE",
    "expect refused set PARAM VALUE",
    "save progress FILE",
    "snapshot NAME",
    "print metrics",
];

/// The first words of the commands, for "did you mean".
pub(super) const COMMAND_WORDS: &[&str] = &[
    "size", "menu", "lesson", "key", "type", "seed", "set", "train", "sweep", "wait", "tick", "eval",
    "expect", "snapshot", "print", "save",
];

/// The largest screen a script may ask for.
pub const MAX_SIDE: u16 = 1000;

/// The most one `train` runs: a million episodes or a billion steps (hours of training; a
/// larger count is a typo, and would otherwise run for ever).
pub const MAX_TRAIN_EPISODES: u64 = 1_000_000;
pub const MAX_TRAIN_STEPS: u64 = 1_000_000_000;

/// The most one `wait` lasts: a million frames (over nine hours of the live tutor).
pub const MAX_WAIT_FRAMES: u64 = 1_000_000;

/// The longest value `set` and `type` accept (the tutor's input box holds 40 characters).
pub const MAX_VALUE_LEN: usize = 40;

/// How much one `train` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Amount {
    Steps(u64),
    Episodes(usize),
}

/// A comparison in `expect metric`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Ge,
    Le,
    Gt,
    Lt,
    Eq,
    Ne,
}

impl Op {
    pub const ALL: &[(&'static str, Op)] = &[
        (">=", Op::Ge),
        ("<=", Op::Le),
        (">", Op::Gt),
        ("<", Op::Lt),
        ("==", Op::Eq),
        ("!=", Op::Ne),
    ];

    /// The comparisons as a script writes them, for messages.
    pub(super) fn symbols() -> String {
        Op::ALL.iter().map(|(s, _)| *s).collect::<Vec<_>>().join(" ")
    }

    pub fn symbol(self) -> &'static str {
        Op::ALL
            .iter()
            .find(|(_, op)| *op == self)
            .map(|(s, _)| *s)
            .expect("every op has a symbol")
    }

    pub fn holds(self, actual: f64, wanted: f64) -> bool {
        match self {
            Op::Ge => actual >= wanted,
            Op::Le => actual <= wanted,
            Op::Gt => actual > wanted,
            Op::Lt => actual < wanted,
            Op::Eq => actual == wanted,
            Op::Ne => actual != wanted,
        }
    }
}

/// One command of a script.
#[derive(Clone, Debug, PartialEq)]
pub enum ScriptCommand {
    Size {
        width: u16,
        height: u16,
    },
    Menu,
    Lesson(String),
    /// One or more keys, pressed in order.
    Keys(Vec<Key>),
    Type(String),
    Seed(u64),
    Set {
        name: String,
        value: String,
    },
    Train(Amount),
    Sweep(usize),
    /// Virtual frames of the live tutor (what runs while training is on after `key space`).
    Wait(u32),
    Eval(usize),
    ExpectScreen {
        text: String,
        present: bool,
    },
    ExpectMetric {
        name: String,
        op: Op,
        value: f64,
    },
    Snapshot(String),
    PrintMetrics,
    /// `expect refused set NAME VALUE`: the panel must refuse it.
    ExpectRefused {
        name: String,
        value: String,
    },
    /// Write the run's progress, as `progress export` does, to a file.
    SaveProgress(std::path::PathBuf),
}

/// A command with the (1-based) line it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub number: usize,
    pub text: String,
    pub command: ScriptCommand,
}
