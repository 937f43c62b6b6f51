//! Reading the script language ([`super::command`]): one command per line, blank lines and
//! `#` comments ignored.
//! Parsing checks every line before anything runs, so a typo on line 40 is reported
//! before 39 lines of training have been spent on it.

use super::command::{
    Amount, COMMAND_WORDS, Line, MAX_SIDE, MAX_TRAIN_EPISODES, MAX_TRAIN_STEPS, MAX_VALUE_LEN,
    MAX_WAIT_FRAMES, Op, ScriptCommand,
};
use crate::app::Key;
use crate::cli::MAX_EVAL_EPISODES;
use crate::rl::params::did_you_mean;

/// A line that is not a command, with why.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    pub line: usize,
    pub error: LineError,
}

/// What is wrong with one line of a script.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LineError {
    #[error("unknown command `{word}`{suggestion}")]
    UnknownCommand { word: String, suggestion: String },
    #[error("`{command}` takes no arguments, got `{rest}`")]
    NoArguments { command: &'static str, rest: String },
    #[error("missing argument: the command is `{usage}`")]
    MissingArgument { usage: &'static str },
    #[error("too many arguments (`{extra}`): the command is `{usage}`")]
    TooManyArguments { usage: &'static str, extra: String },
    /// The arguments do not fit the command's form; `hint` follows the form (an example).
    #[error("the command is `{usage}`{hint}")]
    Usage { usage: &'static str, hint: &'static str },
    #[error("{what} must be a whole number ≥ 1, got `{text}`")]
    NotACount { what: &'static str, text: String },
    #[error("bad size `{0}`: expected WIDTHxHEIGHT with each side from 1 to {MAX_SIDE}, e.g. 100x30")]
    BadSize(String),
    #[error("missing text: the command is `{usage}`")]
    MissingText { usage: &'static str },
    #[error("the text `{0}` has no closing `\"`")]
    Unclosed(String),
    #[error("unknown escape `\\{escape}` in `{text}`: use \\\" or \\\\")]
    UnknownEscape { escape: char, text: String },
    #[error("unexpected `{0}` after the closing `\"`")]
    AfterClosingQuote(String),
    #[error("the text is empty: the command is `{usage}`")]
    EmptyText { usage: &'static str },
    #[error("missing key: the command is `key K [K...]`, e.g. `key space` or `key right right`")]
    MissingKey,
    /// A key name the tutor does not know (the keymap's own message).
    #[error("{0}")]
    UnknownKey(String),
    #[error("`type` takes printable characters; use `key enter`, `key tab`… for the others")]
    NotPrintable,
    #[error("the seed must be a whole number from 0 to {max}, got `{0}`", max = u64::MAX)]
    BadSeed(String),
    #[error("the value `{0}` is longer than the panel's {MAX_VALUE_LEN} characters")]
    ValueTooLong(String),
    #[error("unknown unit `{unit}`: the command is `{usage}`")]
    UnknownUnit { unit: String, usage: &'static str },
    #[error("eval runs at most {MAX_EVAL_EPISODES} episodes, got {0}")]
    TooManyEvalEpisodes(usize),
    #[error("{what} is at most {max}, got {got}")]
    TooMany {
        what: &'static str,
        max: u64,
        got: String,
    },
    #[error("bad snapshot name `{0}`: use letters, digits, `-`, `_` and `.` (it becomes a file name)")]
    BadSnapshotName(String),
    #[error("unknown comparison `{0}`: use one of {symbols}", symbols = Op::symbols())]
    UnknownComparison(String),
    #[error("the value to compare with must be a number, got `{0}`")]
    NotANumber(String),
    #[error(
        "`expect` is followed by `screen \"TEXT\"`, `no screen \"TEXT\"`, `metric NAME OP VALUE` or `refused set PARAM VALUE`"
    )]
    BadExpect,
}

/// Parses a whole script; the first bad line is the error.
pub fn parse(text: &str) -> Result<Vec<Line>, ParseError> {
    let mut lines = Vec::new();
    // Some editors start UTF-8 files with a byte-order mark; it is not part of line 1.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (i, raw) in text.lines().enumerate() {
        let number = i + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let command = parse_line(trimmed).map_err(|error| ParseError { line: number, error })?;
        lines.push(Line {
            number,
            text: trimmed.to_string(),
            command,
        });
    }
    Ok(lines)
}

/// Parses `WxH` (also `W×H`), e.g. `100x30`.
pub fn parse_size(text: &str) -> Result<(u16, u16), LineError> {
    let bad = || LineError::BadSize(text.to_string());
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

fn no_arguments(command: &'static str, rest: &str) -> Result<(), LineError> {
    if rest.is_empty() {
        Ok(())
    } else {
        Err(LineError::NoArguments {
            command,
            rest: rest.to_string(),
        })
    }
}

fn one_argument<'a>(usage: &'static str, rest: &'a str) -> Result<&'a str, LineError> {
    let (word, more) = first_word(rest);
    if word.is_empty() {
        return Err(LineError::MissingArgument { usage });
    }
    if !more.is_empty() {
        return Err(LineError::TooManyArguments {
            usage,
            extra: more.to_string(),
        });
    }
    Ok(word)
}

/// A count from 1 to `max` (a larger one names the cap, not "a whole number").
fn capped<T: TryFrom<u64>>(what: &'static str, text: &str, max: u64) -> Result<T, LineError> {
    let n: u64 = count(what, text).or_else(|e| {
        // Digits too many for u64 are still "too many", not "not a number".
        if !text.is_empty()
            && text.chars().all(|c| c.is_ascii_digit())
            && !text.trim_start_matches('0').is_empty()
        {
            Ok(u64::MAX)
        } else {
            Err(e)
        }
    })?;
    if n > max {
        return Err(LineError::TooMany {
            what,
            max,
            got: text.to_string(),
        });
    }
    T::try_from(n).map_err(|_| LineError::TooMany {
        what,
        max,
        got: text.to_string(),
    })
}

fn count<T: std::str::FromStr + PartialOrd + From<u8>>(
    what: &'static str,
    text: &str,
) -> Result<T, LineError> {
    match text.parse::<T>() {
        Ok(n) if n >= T::from(1) => Ok(n),
        _ => Err(LineError::NotACount {
            what,
            text: text.to_string(),
        }),
    }
}

/// A `"quoted"` string (with `\"` and `\\` escapes), or the rest of the line as it is.
fn text_argument(usage: &'static str, rest: &str) -> Result<String, LineError> {
    if rest.is_empty() {
        return Err(LineError::MissingText { usage });
    }
    let Some(inner) = rest.strip_prefix('"') else {
        return Ok(rest.to_string());
    };
    let unclosed = || LineError::Unclosed(rest.to_string());
    let mut out = String::new();
    let mut chars = inner.chars();
    loop {
        match chars.next().ok_or_else(unclosed)? {
            '"' => break,
            '\\' => match chars.next().ok_or_else(unclosed)? {
                c @ ('"' | '\\') => out.push(c),
                'n' => out.push('\n'),
                escape => {
                    return Err(LineError::UnknownEscape {
                        escape,
                        text: rest.to_string(),
                    });
                }
            },
            c => out.push(c),
        }
    }
    let after: String = chars.collect();
    if !after.trim().is_empty() {
        return Err(LineError::AfterClosingQuote(after.trim().to_string()));
    }
    if out.is_empty() {
        return Err(LineError::EmptyText { usage });
    }
    Ok(out)
}

fn parse_line(line: &str) -> Result<ScriptCommand, LineError> {
    let (word, rest) = first_word(line);
    match word {
        "size" => {
            let (width, height) = parse_size(one_argument("size WxH", rest)?)?;
            Ok(ScriptCommand::Size { width, height })
        }
        "menu" => no_arguments("menu", rest).map(|()| ScriptCommand::Menu),
        "lesson" => one_argument("lesson ID", rest).map(|id| ScriptCommand::Lesson(id.to_string())),
        "key" => parse_keys(rest),
        "type" => {
            let text = text_argument("type TEXT", rest)?;
            if text.chars().any(char::is_control) {
                return Err(LineError::NotPrintable);
            }
            Ok(ScriptCommand::Type(text))
        }
        "seed" => {
            let arg = one_argument("seed S", rest)?;
            arg.parse::<u64>()
                .map(ScriptCommand::Seed)
                .map_err(|_| LineError::BadSeed(arg.to_string()))
        }
        "set" => parse_set(rest),
        "train" => parse_train(rest),
        "sweep" => capped(
            "the number of sweeps",
            one_argument("sweep N", rest)?,
            crate::rl::planning::MAX_SWEEPS as u64,
        )
        .map(ScriptCommand::Sweep),
        "wait" => {
            let (n, unit) = first_word(rest);
            match one_argument("wait N frames", unit) {
                Ok("frames" | "frame") => {
                    capped("the number of frames", n, MAX_WAIT_FRAMES).map(ScriptCommand::Wait)
                }
                _ => Err(LineError::Usage {
                    usage: "wait N frames",
                    hint: ", e.g. `wait 30 frames` (one frame is 1/30 s of the live tutor)",
                }),
            }
        }
        "tick" => capped(
            "the number of frames",
            one_argument("tick N", rest)?,
            MAX_WAIT_FRAMES,
        )
        .map(ScriptCommand::Wait),
        "eval" => {
            let n = count("the number of evaluation episodes", one_argument("eval N", rest)?)?;
            if n > MAX_EVAL_EPISODES {
                return Err(LineError::TooManyEvalEpisodes(n));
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
                Err(LineError::BadSnapshotName(name.to_string()))
            }
        }
        "save" => parse_save(rest),
        "print" => match rest {
            "metrics" => Ok(ScriptCommand::PrintMetrics),
            _ => Err(LineError::Usage {
                usage: "print metrics",
                hint: "",
            }),
        },
        other => Err(LineError::UnknownCommand {
            word: other.to_string(),
            suggestion: did_you_mean(other, COMMAND_WORDS),
        }),
    }
}

fn parse_keys(rest: &str) -> Result<ScriptCommand, LineError> {
    if rest.is_empty() {
        return Err(LineError::MissingKey);
    }
    rest.split_whitespace()
        .map(|name| Key::parse(name).map_err(|e| LineError::UnknownKey(e.to_string())))
        .collect::<Result<Vec<_>, _>>()
        .map(ScriptCommand::Keys)
}

pub(super) fn parse_set(rest: &str) -> Result<ScriptCommand, LineError> {
    let (name, value) = first_word(rest);
    if name.is_empty() || value.is_empty() {
        return Err(LineError::Usage {
            usage: "set PARAM VALUE",
            hint: ", e.g. `set alpha 0.5`",
        });
    }
    if value.chars().count() > MAX_VALUE_LEN {
        return Err(LineError::ValueTooLong(value.to_string()));
    }
    Ok(ScriptCommand::Set {
        name: name.to_string(),
        value: value.to_string(),
    })
}

fn parse_train(rest: &str) -> Result<ScriptCommand, LineError> {
    let usage = "train N steps|episodes";
    let (n, unit) = first_word(rest);
    let unit = one_argument(usage, unit).map_err(|_| LineError::Usage {
        usage,
        hint: ", e.g. `train 500 episodes`",
    })?;
    match unit {
        "steps" | "step" => {
            capped("the number of steps", n, MAX_TRAIN_STEPS).map(|n| ScriptCommand::Train(Amount::Steps(n)))
        }
        "episodes" | "episode" => capped("the number of episodes", n, MAX_TRAIN_EPISODES)
            .map(|n| ScriptCommand::Train(Amount::Episodes(n))),
        other => Err(LineError::UnknownUnit {
            unit: other.to_string(),
            usage,
        }),
    }
}

fn parse_expect(rest: &str) -> Result<ScriptCommand, LineError> {
    let (what, args) = first_word(rest);
    match what {
        "screen" => Ok(ScriptCommand::ExpectScreen {
            text: text_argument("expect screen \"TEXT\"", args)?,
            present: true,
        }),
        "no" => {
            let usage = "expect no screen \"TEXT\"";
            let (screen, text) = first_word(args);
            if screen != "screen" {
                return Err(LineError::Usage { usage, hint: "" });
            }
            Ok(ScriptCommand::ExpectScreen {
                text: text_argument(usage, text)?,
                present: false,
            })
        }
        "metric" => parse_expect_metric(args),
        "refused" => parse_refused(args),
        _ => Err(LineError::BadExpect),
    }
}

fn parse_expect_metric(args: &str) -> Result<ScriptCommand, LineError> {
    let parts: Vec<&str> = args.split_whitespace().collect();
    let [name, op, value] = parts[..] else {
        return Err(LineError::Usage {
            usage: "expect metric NAME OP VALUE",
            hint: ", e.g. `expect metric mean_return_100 >= 7`",
        });
    };
    let op = Op::ALL
        .iter()
        .find(|(s, _)| *s == op)
        .map(|(_, o)| *o)
        .ok_or_else(|| LineError::UnknownComparison(op.to_string()))?;
    let value = value
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| LineError::NotANumber(value.to_string()))?;
    Ok(ScriptCommand::ExpectMetric {
        name: name.to_string(),
        op,
        value,
    })
}

/// `expect refused set PARAM VALUE`.
fn parse_refused(args: &str) -> Result<ScriptCommand, LineError> {
    let usage = LineError::Usage {
        usage: "expect refused set PARAM VALUE",
        hint: ", e.g. `expect refused set alpha 2`",
    };
    let Some(rest) = args.strip_prefix("set ") else {
        return Err(usage);
    };
    match parse_set(rest.trim()) {
        Ok(ScriptCommand::Set { name, value }) => Ok(ScriptCommand::ExpectRefused { name, value }),
        Ok(_) | Err(LineError::Usage { .. }) => Err(usage),
        Err(other) => Err(other),
    }
}

/// `save progress FILE`.
fn parse_save(rest: &str) -> Result<ScriptCommand, LineError> {
    let usage = LineError::Usage {
        usage: "save progress FILE",
        hint: ", e.g. `save progress pass.json`",
    };
    match rest.strip_prefix("progress ").map(str::trim) {
        Some(file) if !file.is_empty() => Ok(ScriptCommand::SaveProgress(file.into())),
        _ => Err(usage),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(line: &str) -> Result<ScriptCommand, String> {
        parse(line)
            .map(|mut l| l.remove(0).command)
            .map_err(|e| e.error.to_string())
    }

    #[test]
    fn every_count_is_capped_and_the_cap_is_named() {
        for (line, cap) in [
            ("train 18446744073709551615 episodes", "1000000"),
            ("train 99999999999999999999999 steps", "1000000000"),
            ("train 1000001 episodes", "1000000"),
            ("sweep 18446744073709551616", "1000000"),
            ("wait 4294967296 frames", "1000000"),
            ("tick 1000001", "1000000"),
        ] {
            let e = one(line).unwrap_err();
            assert!(e.contains(&format!("at most {cap}")), "{line}: {e}");
        }
        assert_eq!(
            one("train 1000000 episodes"),
            Ok(ScriptCommand::Train(Amount::Episodes(1_000_000)))
        );
        assert!(one("train 0 episodes").unwrap_err().contains("≥ 1"));
    }

    #[test]
    fn a_byte_order_mark_is_not_a_command() {
        assert_eq!(one("\u{feff}menu"), Ok(ScriptCommand::Menu));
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
            matches!(&err.error, LineError::UnknownCommand { word, suggestion } if word == "trian" && suggestion.contains("`train`")),
            "{}",
            err.error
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
