//! The script language: one command per line, blank lines and `#` comments ignored.
//! Parsing checks every line before anything runs, so a typo on line 40 is reported
//! before 39 lines of training have been spent on it.

use crate::app::Key;
use crate::rl::params::did_you_mean;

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
    "snapshot NAME",
    "print metrics",
];

/// The first words of the commands, for "did you mean".
const COMMAND_WORDS: &[&str] = &[
    "size", "menu", "lesson", "key", "type", "seed", "set", "train", "sweep", "wait", "tick", "eval",
    "expect", "snapshot", "print",
];

/// The largest screen a script may ask for.
pub const MAX_SIDE: u16 = 1000;

/// The most episodes one `eval` runs.
pub const MAX_EVAL_EPISODES: usize = 100_000;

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
}

/// A command with the (1-based) line it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub number: usize,
    pub text: String,
    pub command: ScriptCommand,
}

/// A line that is not a command, with why.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    pub line: usize,
    pub message: String,
}

/// Parses a whole script; the first bad line is the error.
pub fn parse(text: &str) -> Result<Vec<Line>, ParseError> {
    let mut lines = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let number = i + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let command = parse_line(trimmed).map_err(|message| ParseError {
            line: number,
            message,
        })?;
        lines.push(Line {
            number,
            text: trimmed.to_string(),
            command,
        });
    }
    Ok(lines)
}

/// Parses `WxH` (also `W×H`), e.g. `100x30`.
pub fn parse_size(text: &str) -> Result<(u16, u16), String> {
    let bad = || {
        format!("bad size `{text}`: expected WIDTHxHEIGHT with each side from 1 to {MAX_SIDE}, e.g. 100x30")
    };
    let (w, h) = text.trim().split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let side = |s: &str| {
        s.trim()
            .parse::<u16>()
            .ok()
            .filter(|v| (1..=MAX_SIDE).contains(v))
    };
    match (side(w), side(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(bad()),
    }
}

/// Splits off the first word.
fn first_word(text: &str) -> (&str, &str) {
    match text.split_once(char::is_whitespace) {
        Some((word, rest)) => (word, rest.trim()),
        None => (text, ""),
    }
}

fn no_arguments(command: &str, rest: &str) -> Result<(), String> {
    if rest.is_empty() {
        Ok(())
    } else {
        Err(format!("`{command}` takes no arguments, got `{rest}`"))
    }
}

fn one_argument<'a>(usage: &str, rest: &'a str) -> Result<&'a str, String> {
    let (word, more) = first_word(rest);
    if word.is_empty() {
        return Err(format!("missing argument: the command is `{usage}`"));
    }
    if !more.is_empty() {
        return Err(format!("too many arguments (`{more}`): the command is `{usage}`"));
    }
    Ok(word)
}

fn count<T: std::str::FromStr + PartialOrd + From<u8>>(what: &str, text: &str) -> Result<T, String> {
    match text.parse::<T>() {
        Ok(n) if n >= T::from(1) => Ok(n),
        _ => Err(format!("{what} must be a whole number ≥ 1, got `{text}`")),
    }
}

/// A `"quoted"` string (with `\"` and `\\` escapes), or the rest of the line as it is.
fn text_argument(usage: &str, rest: &str) -> Result<String, String> {
    if rest.is_empty() {
        return Err(format!("missing text: the command is `{usage}`"));
    }
    let Some(inner) = rest.strip_prefix('"') else {
        return Ok(rest.to_string());
    };
    let mut out = String::new();
    let mut chars = inner.chars();
    loop {
        match chars.next() {
            None => return Err(format!("the text `{rest}` has no closing `\"`")),
            Some('"') => break,
            Some('\\') => match chars.next() {
                Some(c @ ('"' | '\\')) => out.push(c),
                Some('n') => out.push('\n'),
                Some(c) => return Err(format!("unknown escape `\\{c}` in `{rest}`: use \\\" or \\\\")),
                None => return Err(format!("the text `{rest}` has no closing `\"`")),
            },
            Some(c) => out.push(c),
        }
    }
    let after: String = chars.collect();
    if !after.trim().is_empty() {
        return Err(format!("unexpected `{}` after the closing `\"`", after.trim()));
    }
    if out.is_empty() {
        return Err(format!("the text is empty: the command is `{usage}`"));
    }
    Ok(out)
}

fn parse_line(line: &str) -> Result<ScriptCommand, String> {
    let (word, rest) = first_word(line);
    match word {
        "size" => {
            let arg = one_argument("size WxH", rest)?;
            let (width, height) = parse_size(arg)?;
            Ok(ScriptCommand::Size { width, height })
        }
        "menu" => no_arguments("menu", rest).map(|()| ScriptCommand::Menu),
        "lesson" => one_argument("lesson ID", rest).map(|id| ScriptCommand::Lesson(id.to_string())),
        "key" => {
            if rest.is_empty() {
                return Err(
                    "missing key: the command is `key K [K...]`, e.g. `key space` or `key right right`"
                        .to_string(),
                );
            }
            rest.split_whitespace()
                .map(Key::parse)
                .collect::<Result<Vec<_>, _>>()
                .map(ScriptCommand::Keys)
        }
        "type" => {
            let text = text_argument("type TEXT", rest)?;
            if text.chars().any(char::is_control) {
                return Err(
                    "`type` takes printable characters; use `key enter`, `key tab`… for the others"
                        .to_string(),
                );
            }
            Ok(ScriptCommand::Type(text))
        }
        "seed" => {
            let arg = one_argument("seed S", rest)?;
            arg.parse::<u64>().map(ScriptCommand::Seed).map_err(|_| {
                format!(
                    "the seed must be a whole number from 0 to {}, got `{arg}`",
                    u64::MAX
                )
            })
        }
        "set" => {
            let (name, value) = first_word(rest);
            if name.is_empty() || value.is_empty() {
                return Err("the command is `set PARAM VALUE`, e.g. `set alpha 0.5`".to_string());
            }
            if value.chars().count() > MAX_VALUE_LEN {
                return Err(format!(
                    "the value `{value}` is longer than the panel's {MAX_VALUE_LEN} characters"
                ));
            }
            Ok(ScriptCommand::Set {
                name: name.to_string(),
                value: value.to_string(),
            })
        }
        "train" => {
            let usage = "train N steps|episodes";
            let (n, unit) = first_word(rest);
            let unit = one_argument(usage, unit)
                .map_err(|_| format!("the command is `{usage}`, e.g. `train 500 episodes`"))?;
            match unit {
                "steps" | "step" => {
                    count::<u64>("the number of steps", n).map(|n| ScriptCommand::Train(Amount::Steps(n)))
                }
                "episodes" | "episode" => count::<usize>("the number of episodes", n)
                    .map(|n| ScriptCommand::Train(Amount::Episodes(n))),
                other => Err(format!("unknown unit `{other}`: the command is `{usage}`")),
            }
        }
        "sweep" => {
            let n = one_argument("sweep N", rest)?;
            count::<usize>("the number of sweeps", n).map(ScriptCommand::Sweep)
        }
        "wait" => {
            let usage = "wait N frames";
            let (n, unit) = first_word(rest);
            match one_argument(usage, unit) {
                Ok("frames" | "frame") => count::<u32>("the number of frames", n).map(ScriptCommand::Wait),
                _ => Err(format!(
                    "the command is `{usage}`, e.g. `wait 30 frames` (one frame is 1/30 s of the live tutor)"
                )),
            }
        }
        "tick" => {
            let n = one_argument("tick N", rest)?;
            count::<u32>("the number of frames", n).map(ScriptCommand::Wait)
        }
        "eval" => {
            let n = one_argument("eval N", rest)?;
            let n = count::<usize>("the number of evaluation episodes", n)?;
            if n > MAX_EVAL_EPISODES {
                return Err(format!("eval runs at most {MAX_EVAL_EPISODES} episodes, got {n}"));
            }
            Ok(ScriptCommand::Eval(n))
        }
        "expect" => parse_expect(rest),
        "snapshot" => {
            let name = one_argument("snapshot NAME", rest)?;
            let ok = !name.starts_with('.')
                && name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
            if ok {
                Ok(ScriptCommand::Snapshot(name.to_string()))
            } else {
                Err(format!(
                    "bad snapshot name `{name}`: use letters, digits, `-`, `_` and `.` (it becomes a file name)"
                ))
            }
        }
        "print" => match rest {
            "metrics" => Ok(ScriptCommand::PrintMetrics),
            _ => Err("the command is `print metrics`".to_string()),
        },
        other => Err(format!(
            "unknown command `{other}`{}",
            did_you_mean(other, COMMAND_WORDS)
        )),
    }
}

fn parse_expect(rest: &str) -> Result<ScriptCommand, String> {
    let (what, args) = first_word(rest);
    match what {
        "screen" => Ok(ScriptCommand::ExpectScreen {
            text: text_argument("expect screen \"TEXT\"", args)?,
            present: true,
        }),
        "no" => {
            let (screen, text) = first_word(args);
            if screen != "screen" {
                return Err("the command is `expect no screen \"TEXT\"`".to_string());
            }
            Ok(ScriptCommand::ExpectScreen {
                text: text_argument("expect no screen \"TEXT\"", text)?,
                present: false,
            })
        }
        "metric" => {
            let usage = "expect metric NAME OP VALUE";
            let parts: Vec<&str> = args.split_whitespace().collect();
            let [name, op, value] = parts[..] else {
                return Err(format!(
                    "the command is `{usage}`, e.g. `expect metric mean_return_100 >= 7`"
                ));
            };
            let op = Op::ALL
                .iter()
                .find(|(s, _)| *s == op)
                .map(|(_, o)| *o)
                .ok_or_else(|| {
                    format!(
                        "unknown comparison `{op}`: use one of {}",
                        Op::ALL.iter().map(|(s, _)| *s).collect::<Vec<_>>().join(" ")
                    )
                })?;
            let value = value
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("the value to compare with must be a number, got `{value}`"))?;
            Ok(ScriptCommand::ExpectMetric {
                name: name.to_string(),
                op,
                value,
            })
        }
        _ => Err(
            "`expect` is followed by `screen \"TEXT\"`, `no screen \"TEXT\"` or `metric NAME OP VALUE`"
                .to_string(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(line: &str) -> Result<ScriptCommand, String> {
        parse(line)
            .map(|mut l| l.remove(0).command)
            .map_err(|e| e.message)
    }

    #[test]
    fn parses_every_command() {
        assert_eq!(
            one("size 80x24"),
            Ok(ScriptCommand::Size {
                width: 80,
                height: 24
            })
        );
        assert_eq!(one("menu"), Ok(ScriptCommand::Menu));
        assert_eq!(one("lesson taxi"), Ok(ScriptCommand::Lesson("taxi".into())));
        assert_eq!(one("key ctrl-c"), Ok(ScriptCommand::Keys(vec![Key::Ctrl('c')])));
        assert_eq!(one("key space"), Ok(ScriptCommand::Keys(vec![Key::Char(' ')])));
        assert_eq!(
            one("key right l enter"),
            Ok(ScriptCommand::Keys(vec![Key::Right, Key::Char('l'), Key::Enter]))
        );
        assert_eq!(one("tick 3"), Ok(ScriptCommand::Wait(3)));
        assert_eq!(one("type 0.5"), Ok(ScriptCommand::Type("0.5".into())));
        assert_eq!(
            one("type \"a \\\"b\\\"\""),
            Ok(ScriptCommand::Type("a \"b\"".into()))
        );
        assert_eq!(one("seed 7"), Ok(ScriptCommand::Seed(7)));
        assert_eq!(
            one("set alpha 0.5"),
            Ok(ScriptCommand::Set {
                name: "alpha".into(),
                value: "0.5".into()
            })
        );
        assert_eq!(
            one("train 500 episodes"),
            Ok(ScriptCommand::Train(Amount::Episodes(500)))
        );
        assert_eq!(one("train 10 steps"), Ok(ScriptCommand::Train(Amount::Steps(10))));
        assert_eq!(one("sweep 3"), Ok(ScriptCommand::Sweep(3)));
        assert_eq!(one("wait 30 frames"), Ok(ScriptCommand::Wait(30)));
        assert_eq!(one("eval 100"), Ok(ScriptCommand::Eval(100)));
        assert_eq!(
            one("expect screen \"TD error\""),
            Ok(ScriptCommand::ExpectScreen {
                text: "TD error".into(),
                present: true
            })
        );
        assert_eq!(
            one("expect no screen \"passed\""),
            Ok(ScriptCommand::ExpectScreen {
                text: "passed".into(),
                present: false
            })
        );
        assert_eq!(
            one("expect metric mean_return_100 >= 7.5"),
            Ok(ScriptCommand::ExpectMetric {
                name: "mean_return_100".into(),
                op: Op::Ge,
                value: 7.5
            })
        );
        assert_eq!(
            one("snapshot after-training"),
            Ok(ScriptCommand::Snapshot("after-training".into()))
        );
        assert_eq!(one("print metrics"), Ok(ScriptCommand::PrintMetrics));
    }

    #[test]
    fn skips_blanks_and_comments_and_keeps_line_numbers() {
        let lines = parse("# a script\n\n  menu\n   # indented comment\nkey down\n").unwrap();
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].number, 3);
        assert_eq!(lines[1].number, 5);
    }

    #[test]
    fn bad_lines_say_what_is_wrong_with_the_line_number() {
        let err = parse("menu\ntrian 5 episodes\n").unwrap_err();
        assert_eq!(err.line, 2);
        assert!(
            err.message.contains("`trian`") && err.message.contains("`train`"),
            "{}",
            err.message
        );
        for (line, needle) in [
            ("train 5 epochs", "`epochs`"),
            ("train x episodes", "`x`"),
            ("train 0 steps", "`0`"),
            ("size 100", "`100`"),
            ("size 0x30", "`0x30`"),
            ("key spce", "`spce`"),
            ("expect metric episodes => 3", "`=>`"),
            ("expect metric episodes >= lots", "`lots`"),
            ("expect screen \"unclosed", "closing"),
            ("snapshot ../etc", "`../etc`"),
            ("menu now", "`now`"),
            ("seed -1", "`-1`"),
            ("eval 1000000", "1000000"),
            ("print everything", "print metrics"),
        ] {
            let err = one(line).unwrap_err();
            assert!(err.contains(needle), "{line}: {err}");
        }
    }

    #[test]
    fn sizes_parse_with_either_x() {
        assert_eq!(parse_size("100x30"), Ok((100, 30)));
        assert_eq!(parse_size("80×24"), Ok((80, 24)));
        assert!(parse_size("1001x30").is_err());
        assert!(parse_size("axb").is_err());
    }

    #[test]
    fn comparisons_hold_as_written() {
        assert!(Op::Ge.holds(1.0, 1.0) && !Op::Gt.holds(1.0, 1.0));
        assert!(Op::Le.holds(1.0, 1.0) && !Op::Lt.holds(1.0, 1.0));
        assert!(Op::Eq.holds(3.0, 3.0) && !Op::Eq.holds(3.0, 3.1));
        assert!(Op::Ne.holds(3.0, 3.1) && !Op::Ne.holds(3.0, 3.0));
        assert_eq!(Op::Ge.symbol(), ">=");
    }
}
