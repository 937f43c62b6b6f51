//! The `predict` and `choose` challenges: a question built from the very update the agent
//! (or the planner's next sweep) makes, graded against its number; and a multiple choice.

use super::predict::Question;
use super::state::App;
use super::{Goal, format_number};
use crate::lesson::passes::{Asked, Evidence, Prediction};
use crate::train::runner::Command;

/// How many steps a `predict` question waits for an update (DQN learns only after its
/// `learning_starts` steps, REINFORCE only at the end of an episode).
const MAX_STEPS_TO_UPDATE: u64 = 20_000;

impl App {
    /// The `predict` goal's term, count and tolerance, if the challenge is one.
    fn predict_goal(&self) -> Option<(String, usize, f64)> {
        match self.lesson.as_ref()?.current_challenge().map(|c| &c.goal)? {
            Goal::Predict {
                term,
                count,
                tolerance,
            } => Some((term.clone(), count.unwrap_or(1), *tolerance)),
            _ => None,
        }
    }

    /// Enter in a `predict` challenge: a new question if none is open, else the answer.
    pub(super) fn submit_predict(&mut self) {
        let open = self
            .lesson
            .as_ref()
            .and_then(|l| l.challenge.question.as_ref())
            .is_some_and(|q| q.typed.is_none());
        if open {
            self.answer_prediction();
        } else {
            self.ask_prediction();
        }
    }

    /// Lets the agent (or planner) make its next update unseen, and asks for its number.
    fn ask_prediction(&mut self) {
        let Some((term, ..)) = self.predict_goal() else {
            return;
        };
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        lesson.challenge.answer.clear();
        if lesson.is_planner() {
            // A question after an answer moves on one sweep: the backup after that is new.
            if lesson.challenge.question.is_some() {
                lesson.send(Command::StepOnce);
            }
            let asked = lesson
                .planner_state(lesson.cursor)
                .map(|planner| Asked::Planner { planner });
            lesson.challenge.question = lesson
                .snapshot
                .planner
                .as_ref()
                .and_then(|p| p.backup.as_ref())
                .map(|b| Question {
                    asked,
                    ..Question::from_backup(b)
                });
            lesson.challenge.message = Some(format!(
                "what will the next sweep write to V(s{})? Type it, then Enter.",
                lesson.cursor
            ));
        } else {
            lesson.challenge.awaiting = Some(lesson.snapshot.explanation.clone());
            lesson.challenge.question = None;
            lesson.challenge.message = Some("the agent is taking a step…".to_string());
            lesson.send(Command::StepToUpdate {
                max_steps: MAX_STEPS_TO_UPDATE,
            });
            self.take_question(&term);
        }
    }

    /// When the update asked for has arrived in a snapshot, makes it the question.
    pub(super) fn take_question(&mut self, term: &str) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let Some(before) = lesson.challenge.awaiting.as_ref() else {
            return;
        };
        let now = lesson.snapshot.explanation.as_ref();
        if now.is_none() || now == before.as_ref() {
            return;
        }
        lesson.challenge.awaiting = None;
        let asked = lesson.snapshot.run.clone().map(|run| Asked::Agent { run });
        let question = now
            .and_then(|e| Question::from_update(e, term))
            .map(|q| Question { asked, ..q });
        lesson.challenge.message = Some(match &question {
            Some(q) => format!(
                "the update is made but hidden: what is {}? Type it, then Enter.",
                q.symbol
            ),
            None => format!("this update has no `{term}`: press Enter for another"),
        });
        lesson.challenge.question = question;
    }

    fn answer_prediction(&mut self) {
        let Some((_, count, tolerance)) = self.predict_goal() else {
            return;
        };
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let typed = lesson.challenge.answer.trim().to_string();
        let Ok(x) = typed.parse::<f64>() else {
            lesson.challenge.message = Some(format!("`{typed}` is not a number: type one, e.g. -0.1"));
            return;
        };
        let Some(q) = lesson.challenge.question.as_mut() else {
            return;
        };
        let right = (x - q.value).abs() <= tolerance;
        q.typed = Some((x, right));
        let real = format_number(q.value);
        let asked = q.asked.clone();
        if right {
            lesson.challenge.streak += 1;
            if let Some(asked) = asked {
                lesson.challenge.predictions.push(Prediction { asked, typed: x });
            }
        } else {
            lesson.challenge.streak = 0;
            lesson.challenge.predictions.clear();
        }
        let streak = lesson.challenge.streak;
        let index = lesson.challenge.index;
        lesson.challenge.answer.clear();
        if right && streak >= count {
            let end = lesson.solution_and_next();
            lesson.challenge.message = Some(format!("passed! {count} right in a row. {end}"));
            lesson.message = Some(format!(
                "challenge passed! {count} predictions right (c shows them)"
            ));
            if !lesson.challenge.passed {
                lesson.challenge.passed = true;
                let answers = lesson.challenge.predictions.clone();
                let evidence = (answers.len() == streak).then_some(Evidence::Predictions { answers });
                self.record_pass(index, streak as f64, evidence);
            }
        } else if right {
            lesson.challenge.message = Some(format!(
                "right: {real}. {streak} of {count} in a row; Enter for the next update."
            ));
        } else {
            lesson.challenge.message = Some(format!(
                "not quite: you said {}, the update made {real} (tolerance ±{}). The computation is above; Enter for another.",
                format_number(x),
                format_number(tolerance)
            ));
        }
    }

    /// Enter in a `choose` challenge: the typed option number.
    pub(super) fn submit_choice(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let Some(Goal::Choose { options }) = lesson.current_challenge().map(|c| c.goal.clone()) else {
            return;
        };
        let typed = lesson.challenge.answer.trim().to_string();
        lesson.challenge.answer.clear();
        let n = options.len();
        let Some(i) = typed.parse::<usize>().ok().filter(|i| (1..=n).contains(i)) else {
            lesson.challenge.message =
                Some(format!("`{typed}` is not an option: type a number from 1 to {n}"));
            return;
        };
        let option = &options[i - 1];
        lesson.challenge.chosen = Some(i - 1);
        if option.correct {
            let end = lesson.solution_and_next();
            lesson.challenge.message = Some(format!("passed! {} {end}", option.why));
            let index = lesson.challenge.index;
            if !lesson.challenge.passed {
                lesson.challenge.passed = true;
                self.record_pass(index, 1.0, Some(Evidence::Choice { option: i }));
            }
        } else {
            lesson.challenge.message = Some(format!("not {i}: {} Try another.", option.why));
        }
    }
}
