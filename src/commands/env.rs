//! `rltutor env list|trace|render|table`: the environments, headless. The JSON forms are the
//! contract DESIGN.md describes; tests compare them with Gymnasium's own output.

use crate::cli::{ColorChoice, EnvArgs, EnvCommand};
use crate::error::Failure;
use crate::rl::env::{Env, Frame, Obs, check_action, strip_ansi};
use crate::rl::envs;
use crate::rl::envs::taxi::LOC_NAMES;
use std::io::Write;

pub fn run(command: EnvCommand) -> Result<(), Failure> {
    match command {
        EnvCommand::List => list(),
        EnvCommand::Trace {
            env,
            env_args,
            seed,
            state,
            actions,
            json,
        } => trace(&env, &env_args, seed, state.as_deref(), &actions, json),
        EnvCommand::Render {
            env,
            env_args,
            state,
            last_action,
            color,
            plain,
        } => {
            let colour = !plain
                && match color {
                    ColorChoice::Always => true,
                    ColorChoice::Never => false,
                    ColorChoice::Auto => crate::plain::colour_on_stdout(),
                };
            render(&env, &env_args, &state, last_action.as_deref(), colour)
        }
        EnvCommand::Table { env, env_args, .. } => table(&env, &env_args),
    }
}

fn make(id: &str, env_args: &EnvArgs) -> Result<Box<dyn Env>, Failure> {
    Ok(envs::make(id, &env_args.pairs()?)?)
}

/// Writes to stdout, treating a closed pipe (`| head`) as the end rather than an error.
fn emit(text: &str) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::Failed(format!("could not write the output: {e}"))),
    }
}

fn list() -> Result<(), Failure> {
    let mut text = String::new();
    for entry in envs::entries() {
        text.push_str(entry.id);
        if !entry.aliases.is_empty() {
            text.push_str(&format!(" (also: {})", entry.aliases.join(", ")));
        }
        text.push('\n');
        text.push_str(&format!("    {}\n", entry.summary));
        for arg in entry.args() {
            text.push_str(&format!(
                "    --env-arg {}=…   {} (default {})\n",
                arg.name, arg.meaning, arg.default
            ));
        }
    }
    emit(&text)
}

/// An action as written on the command line: its index or its name (`Left`, `pickup`).
fn parse_action(env: &dyn Env, text: &str) -> Result<usize, Failure> {
    let text = text.trim();
    let action = match text.parse::<usize>() {
        Ok(a) => a,
        Err(_) => match env
            .action_names()
            .iter()
            .position(|n| n.eq_ignore_ascii_case(text))
        {
            Some(a) => a,
            None => {
                let names: Vec<String> = env
                    .action_names()
                    .iter()
                    .enumerate()
                    .map(|(i, n)| format!("{i} {n}"))
                    .collect();
                return Err(Failure::bad(format!(
                    "bad action `{text}` for `{}`: expected an action number in 0..{} or its name ({})",
                    env.id(),
                    env.n_actions(),
                    names.join(", ")
                )));
            }
        },
    };
    check_action(env, action)?;
    Ok(action)
}

fn trace(
    id: &str,
    env_args: &EnvArgs,
    seed: Option<u64>,
    state: Option<&str>,
    actions: &[String],
    json: bool,
) -> Result<(), Failure> {
    let mut env = make(id, env_args)?;
    // Check everything before printing anything, so that bad input prints nothing.
    let actions: Vec<usize> = actions
        .iter()
        .map(|a| parse_action(env.as_ref(), a))
        .collect::<Result<_, _>>()?;
    let start = state.map(|s| env.parse_state(s)).transpose()?;
    let mut obs = env.reset(seed);
    if let Some(start) = start {
        env.set_state(start)?;
        obs = env.state();
    }
    let names = env.action_names();
    let board = board_shape(env.as_ref());
    let mut text = String::new();
    if json {
        text.push_str(&format!("{{\"t\":0,\"obs\":{}}}", obs_json(&obs, board.as_ref())));
    } else {
        text.push_str(&format!(
            "{:>4}  {:<12} {:>10}  {:<10} {:<9}  obs\n",
            "t", "action", "reward", "terminated", "truncated"
        ));
        text.push_str(&format!(
            "{:>4}  {:<12} {:>10}  {:<10} {:<9}  {}",
            0,
            "",
            "",
            "",
            "",
            show_obs(&obs, board.as_ref())
        ));
    }
    text.push('\n');
    for (k, &action) in actions.iter().enumerate() {
        let step = env.step(action)?;
        if json {
            // Written by hand to keep DESIGN.md's key order; serde_json writes each float
            // so that it reads back as the same f64.
            text.push_str(&format!(
                "{{\"t\":{},\"action\":{action},\"obs\":{},\"reward\":{},\"terminated\":{},\"truncated\":{}}}",
                k + 1,
                obs_json(&step.obs, board.as_ref()),
                serde_json::json!(step.reward),
                step.terminated,
                step.truncated
            ));
        } else {
            text.push_str(&format!(
                "{:>4}  {:<12} {:>10}  {:<10} {:<9}  {}",
                k + 1,
                format!("{action} {}", names[action]),
                step.reward,
                step.terminated,
                step.truncated,
                show_obs(&step.obs, board.as_ref())
            ));
        }
        text.push('\n');
        if step.done() {
            break;
        }
    }
    emit(&text)
}

/// A board environment's observation shape: rows, columns and the channels' names.
struct Board {
    nrow: usize,
    ncol: usize,
    channels: &'static [&'static str],
}

fn board_shape(env: &dyn Env) -> Option<Board> {
    match env.frame() {
        Frame::MinAtar(m) => Some(Board {
            nrow: m.nrow,
            ncol: m.ncol,
            channels: m.channels,
        }),
        _ => None,
    }
}

/// The observation as JSON; a board's as nested rows × columns × channels of 0/1 (MinAtar's
/// `env.state()` layout), which `--state` reads back.
fn obs_json(obs: &Obs, board: Option<&Board>) -> serde_json::Value {
    match (obs.as_binary(), board) {
        (Some(bits), Some(b)) => {
            let values: Vec<u8> = bits.iter().map(u8::from).collect();
            let k = b.channels.len();
            let rows: Vec<Vec<&[u8]>> = values
                .chunks(b.ncol * k)
                .map(|row| row.chunks(k).collect())
                .collect();
            serde_json::json!(rows)
        }
        _ => obs.to_json(),
    }
}

/// The observation as text: a number, a list of numbers, or a board's rows one per line,
/// each cell its channels' bits (`0101`: the second and fourth channels set).
fn show_obs(obs: &Obs, board: Option<&Board>) -> String {
    match (obs, board) {
        (Obs::Binary(bits), Some(b)) => {
            let k = b.channels.len();
            let mut text = format!(
                "{} rows × {} columns × {} channels ({})",
                b.nrow,
                b.ncol,
                k,
                b.channels.join(", ")
            );
            let values: Vec<char> = bits.iter().map(|x| if x { '1' } else { '0' }).collect();
            for row in values.chunks(b.ncol * k) {
                text.push_str("\n      ");
                let cells: Vec<String> = row.chunks(k).map(|cell| cell.iter().collect()).collect();
                text.push_str(&cells.join(" "));
            }
            text
        }
        (Obs::Discrete(s), _) => s.to_string(),
        (Obs::Binary(bits), None) => bits
            .iter()
            .map(|x| if x { "1" } else { "0" })
            .collect::<Vec<_>>()
            .join(", "),
        (Obs::Vector(v), _) => v
            .as_slice()
            .iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(", "),
    }
}

fn render(
    id: &str,
    env_args: &EnvArgs,
    state: &str,
    last_action: Option<&str>,
    colour: bool,
) -> Result<(), Failure> {
    let mut env = make(id, env_args)?;
    let last_action = last_action.map(|a| parse_action(env.as_ref(), a)).transpose()?;
    let state = env.parse_state(state)?;
    env.set_state(state)?;
    env.set_last_action(last_action);
    let text = env.ansi();
    if colour {
        return emit(&text);
    }
    emit(&(strip_ansi(&text) + &colour_in_words(&env.frame())))
}

/// What Gymnasium's colours alone mark, as a last line for the uncoloured text: the
/// agent's cell of a grid (a red background), the taxi (yellow, green when it carries the
/// passenger), the waiting passenger (blue) and the destination (magenta). Empty for the
/// drawings whose characters already say everything.
fn colour_in_words(frame: &Frame) -> String {
    match frame {
        Frame::Grid(g) => format!(
            "agent at row {}, col {} (state {})\n",
            g.agent / g.ncol,
            g.agent % g.ncol,
            g.agent
        ),
        Frame::Taxi(t) => {
            let passenger = match LOC_NAMES.get(t.passenger) {
                Some(at) => format!("empty; passenger waiting at {at}"),
                None => "carrying the passenger".to_string(),
            };
            format!(
                "taxi at row {}, col {}, {passenger}; destination {}\n",
                t.taxi_row, t.taxi_col, LOC_NAMES[t.destination]
            )
        }
        Frame::Walk(w) => format!("walker at {} (state {})\n", w.names[w.agent], w.agent),
        Frame::CartPole(_) | Frame::Dice(_) | Frame::MinAtar(_) | Frame::Blackjack(_) | Frame::Text(_) => {
            String::new()
        }
    }
}

fn table(id: &str, env_args: &EnvArgs) -> Result<(), Failure> {
    let env = make(id, env_args)?;
    let model = super::tabular::transition_table(
        env.as_ref(),
        " (its state is continuous); `env table` works for the tabular environments",
    )?;
    let mut text = model.to_json().to_string();
    text.push('\n');
    emit(&text)
}
