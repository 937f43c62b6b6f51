//! Training: a session (an environment, an agent and the run's seed, stepped
//! deterministically, with per-episode metrics and greedy evaluation on seeds of its own),
//! and what is built on it: the runner the drivers share, comparisons, figures.
//! The tutor's worker thread, the script mode and `rltutor run` all drive [`Session`].

pub mod compare;
pub mod config;
pub mod drivers;
pub mod evaluate;
pub mod figures;
pub mod ground_truth;
pub mod history;
pub mod memory;
pub mod metrics;
pub mod planner_run;
pub mod replay;
pub mod resume;
pub mod runner;
pub mod session;
pub mod snapshot;
pub mod solved;

pub use config::SessionConfig;
pub use evaluate::{EVAL_STEP_CAP, evaluate, evaluate_from, evaluate_on};
pub use metrics::{EpisodeRecord, EvalResult, Metrics};
pub use session::{DEFAULT_EPISODES, Session, SessionError, StepEvent, load_player};
pub use solved::{CheckResult, Checkpoint, SolvedCheck};
