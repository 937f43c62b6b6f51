//! [`ChallengeState`]: where the student is with the lesson's current challenge (its
//! answer, hints, predictions, a grading under way); what moves it is in [`super::challenge`].

use super::grading::SeedGrader;
use super::predict::Question;
use crate::lesson::passes::{PlannerState, Prediction};
use crate::lesson::progress::{ChallengeProgress, LessonProgress};
use crate::lesson::{Challenge, Goal};
use crate::rl::agents::Explanation;

/// The current challenge's state on the lesson screen.
#[derive(Debug, Default)]
pub struct ChallengeState {
    /// Which of the lesson's challenges this is (0-based).
    pub index: usize,
    pub hints_shown: usize,
    pub answer: String,
    pub typing: bool,
    /// The evaluation number whose result grades the challenge.
    pub pending: Option<u64>,
    pub passed: bool,
    pub message: Option<String>,
    /// For policy goals: which parts have held at some point, and the planner then.
    pub parts_held: Vec<bool>,
    pub parts_states: Vec<Option<PlannerState>>,
    /// For predict goals: the question on screen, and the explanation before the update
    /// asked for (to tell the new one when it arrives).
    pub question: Option<Question>,
    pub awaiting: Option<Option<Explanation>>,
    /// Right predictions in a row, and what each was about (a pass records them).
    pub streak: usize,
    pub predictions: Vec<Prediction>,
    /// For choose goals: the option chosen last.
    pub chosen: Option<usize>,
    /// A many-seed grading under way, and the last one's lines per seed.
    pub grading: Option<SeedGrader>,
    pub seed_lines: Vec<String>,
}

impl ChallengeState {
    /// A fresh state for challenge `index`, with what was saved for it.
    pub fn new(index: usize, challenge: Option<&Challenge>, saved: ChallengeProgress) -> Self {
        let parts = match challenge.map(|c| &c.goal) {
            Some(Goal::Policy { parts }) => parts.len(),
            _ => 0,
        };
        Self {
            index,
            parts_held: vec![false; parts],
            parts_states: vec![None; parts],
            passed: saved.passed,
            hints_shown: saved.hints_revealed,
            ..Self::default()
        }
    }

    /// The challenge to start a lesson at: the first one not yet passed (the first if all are).
    pub fn first_open(challenges: &[Challenge], saved: &LessonProgress) -> usize {
        (0..challenges.len())
            .find(|&i| !saved.challenge(i).passed)
            .unwrap_or(0)
    }
}
