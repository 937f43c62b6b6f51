//! [`Driver`]: which driver runs training, and the trainer it makes.

use crate::train::drivers::{InlineTrainer, ThreadTrainer, Trainer};
use crate::train::runner::RunSpec;

/// Which driver runs training.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Driver {
    /// A worker thread in real time (the terminal tutor).
    Thread,
    /// The caller's thread in virtual time (scripts, tests).
    Inline,
}

pub(super) fn make_trainer(driver: Driver, spec: RunSpec) -> Box<dyn Trainer> {
    match driver {
        Driver::Thread => Box::new(ThreadTrainer::spawn(spec)),
        Driver::Inline => Box::new(InlineTrainer::new(spec)),
    }
}
