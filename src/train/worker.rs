//! The old home of the tutor's training types, kept so `train::worker::X` paths still
//! resolve; the types live in [`super::snapshot`], [`super::runner`],
//! [`super::planner_run`] and [`super::drivers`].

pub use super::drivers::{FRAME, InlineTrainer, THREAD_NAME, ThreadTrainer, Trainer};
pub use super::planner_run::{PlanError, PlannerConfig, PlannerRun, planner_specs};
pub use super::runner::{Budget, BuildError, Command, RunSpec, Runner};
pub use super::snapshot::{
    DemoEpisode, EvalReport, HISTORY, ParamMark, ParamRow, PlannerView, SPEEDS, Snapshot, Speed, Status,
};
