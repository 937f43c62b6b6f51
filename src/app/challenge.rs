//! The lesson's challenges: moving between them (the current one's state is a
//! [`ChallengeState`]), grading an evaluation or a policy as snapshots arrive, checking a
//! typed answer, and the hints.
//!
//! A lesson's challenges are graded one after another: the tutor opens at the first one
//! not yet passed, Enter after a pass moves on to the next, and ←/→ in the challenge
//! window go back to an earlier one (or skip ahead).

use super::challenge_state::ChallengeState;
use super::grading::score;
use super::screen::Overlay;
use super::state::{App, LessonState};
use super::{Goal, format_number};
use crate::lesson::Challenge;
use crate::lesson::passes::Evidence;
use crate::train::runner::Command;

impl LessonState {
    /// The challenge on screen, if the lesson has any.
    pub fn current_challenge(&self) -> Option<&Challenge> {
        self.lesson.challenge(self.challenge.index)
    }

    /// "challenge 2 of 3" (empty for a lesson with one challenge).
    pub fn challenge_position(&self) -> String {
        match self.lesson.challenges.len() {
            0 | 1 => String::new(),
            n => format!("challenge {} of {n}", self.challenge.index + 1),
        }
    }

    /// The end of a pass message: the challenge's solution, then how to go on to the next
    /// challenge, if there is one.
    pub(super) fn solution_and_next(&self) -> String {
        let solution = self
            .current_challenge()
            .map(|c| c.solution.clone())
            .unwrap_or_default();
        format!("{solution}{}", self.next_after_pass())
    }

    /// What a pass message adds: how to go on to the next challenge, if there is one.
    pub(super) fn next_after_pass(&self) -> String {
        let n = self.lesson.challenges.len();
        let next = self.challenge.index + 1;
        if next < n {
            format!(" Enter: challenge {} of {n}.", next + 1)
        } else {
            String::new()
        }
    }

    /// The current challenge's training budget in episodes, on the challenge's page (the last).
    pub fn challenge_budget(&self) -> Option<usize> {
        if self.page + 1 != self.lesson.pages.len() {
            return None;
        }
        self.current_challenge()?.goal.budget()
    }
}

impl App {
    /// Makes challenge `index` the current one, with its saved progress. A grading under way
    /// for the one left is dropped (its thread stops when it next reports).
    pub(super) fn select_challenge(&mut self, index: usize) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let n = lesson.lesson.challenges.len();
        if n == 0 || index >= n || index == lesson.challenge.index {
            return;
        }
        let saved = self.progress.for_lesson(&lesson.lesson).challenge(index);
        lesson.challenge = ChallengeState::new(index, lesson.lesson.challenge(index), saved);
        lesson.message = Some(format!("now {}", lesson.challenge_position()));
        self.sync_budget();
    }

    /// ←/→ in the challenge window: the previous or next challenge.
    pub(super) fn step_challenge(&mut self, by: i32) {
        let Some(lesson) = self.lesson.as_ref() else {
            return;
        };
        let n = lesson.lesson.challenges.len() as i64;
        let at = (lesson.challenge.index as i64 + i64::from(by)).clamp(0, (n - 1).max(0));
        self.select_challenge(at as usize);
    }

    /// Enter on a passed challenge moves on to the next one; returns whether it did.
    fn move_on_if_passed(&mut self) -> bool {
        let Some(lesson) = self.lesson.as_ref() else {
            return false;
        };
        let next = lesson.challenge.index + 1;
        if lesson.challenge.passed
            && lesson.challenge.grading.is_none()
            && next < lesson.lesson.challenges.len()
        {
            self.select_challenge(next);
            return true;
        }
        false
    }

    /// Grades the challenge against a snapshot that just arrived: an evaluation asked for
    /// by grading, or a converged planner's policy.
    pub(super) fn grade_from_snapshot(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let Some(challenge) = lesson.current_challenge().cloned() else {
            return;
        };
        let index = lesson.challenge.index;
        let next = lesson.next_after_pass();
        match &challenge.goal {
            Goal::Evaluate {
                metric,
                threshold,
                max_train_episodes,
                ..
            } => {
                if let (Some(wanted), Some(report)) =
                    (lesson.challenge.pending, lesson.snapshot.eval.as_ref())
                    && report.number == wanted
                {
                    lesson.challenge.pending = None;
                    let score = score(metric, &report.result);
                    let over_budget = max_train_episodes.is_some_and(|max| report.trained_episodes > max);
                    let shown = format_number(score);
                    self.progress.score(&lesson.lesson.id, index, score);
                    if over_budget {
                        lesson.challenge.message = Some(format!(
                            "{metric} = {shown}, but the agent trained {} episodes, more than the budget of {}: press r and train again",
                            report.trained_episodes,
                            max_train_episodes.unwrap_or(0)
                        ));
                    } else if score >= *threshold {
                        lesson.challenge.message = Some(format!(
                            "passed! {metric} = {shown} ≥ {threshold}. {}{next}",
                            challenge.solution
                        ));
                        lesson.message = Some(format!(
                            "challenge passed! {metric} = {shown} ≥ {threshold} (c shows the solution)"
                        ));
                        if !lesson.challenge.passed {
                            lesson.challenge.passed = true;
                            let run = report.history.clone();
                            self.record_pass(index, score, run.map(|run| Evidence::Trained { run }));
                        }
                    } else {
                        lesson.challenge.message = Some(format!(
                            "not yet: {metric} = {shown}, the goal is ≥ {threshold}. Train more or change a setting."
                        ));
                        lesson.message = lesson.challenge.message.clone();
                    }
                }
            }
            Goal::Policy { parts } => {
                if let Some(planner) = lesson.snapshot.planner.as_ref()
                    && planner.done
                {
                    for (i, part) in parts.iter().enumerate() {
                        if planner.greedy.get(part.state) == Some(&part.action)
                            && let Some(held) = lesson.challenge.parts_held.get_mut(i)
                        {
                            *held = true;
                            let state = lesson.planner_state(part.state);
                            if let Some(slot) = lesson.challenge.parts_states.get_mut(i)
                                && slot.is_none()
                            {
                                *slot = state;
                            }
                        }
                    }
                    if !lesson.challenge.passed
                        && !lesson.challenge.parts_held.is_empty()
                        && lesson.challenge.parts_held.iter().all(|h| *h)
                    {
                        lesson.challenge.passed = true;
                        lesson.challenge.message = Some(format!("passed! {}{next}", challenge.solution));
                        let parts: Option<Vec<_>> = lesson.challenge.parts_states.iter().cloned().collect();
                        self.record_pass(index, 1.0, parts.map(|parts| Evidence::Policy { parts }));
                    }
                }
            }
            Goal::Predict { term, .. } => {
                let term = term.clone();
                self.take_question(&term);
            }
            Goal::Answer { .. } | Goal::Fix { .. } | Goal::Choose { .. } => {}
        }
    }

    pub(super) fn submit_answer(&mut self) {
        if self.move_on_if_passed() {
            return;
        }
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let Some(challenge) = lesson.current_challenge().cloned() else {
            return;
        };
        let (index, next) = (lesson.challenge.index, lesson.next_after_pass());
        match challenge.goal {
            Goal::Answer { answer, tolerance } => {
                let typed = lesson.challenge.answer.trim().to_string();
                match typed.parse::<f64>() {
                    Ok(x) if (x - answer).abs() <= tolerance => {
                        lesson.challenge.message = Some(format!("passed! {}{next}", challenge.solution));
                        if !lesson.challenge.passed {
                            lesson.challenge.passed = true;
                            self.record_pass(index, x, Some(Evidence::Answer { value: x }));
                        }
                    }
                    Ok(x) => {
                        lesson.challenge.message =
                            Some(format!("{} is not it yet. Press H for a hint.", format_number(x)))
                    }
                    Err(_) => {
                        lesson.challenge.message =
                            Some(format!("`{typed}` is not a number: type one, e.g. 0.5"));
                    }
                }
            }
            Goal::Evaluate { .. } | Goal::Fix { .. } => self.grade(),
            Goal::Predict { .. } => self.submit_predict(),
            Goal::Choose { .. } => self.submit_choice(),
            Goal::Policy { .. } => {}
        }
    }

    pub(super) fn grade(&mut self) {
        // Enter in the challenge window after a pass goes on; `g` on the page grades again.
        if self.overlay == Some(Overlay::Challenge) && self.move_on_if_passed() {
            return;
        }
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        if lesson.challenge.grading.is_some() {
            return; // one grading at a time
        }
        let goal = lesson.current_challenge().map(|c| c.goal.clone());
        if let Some(g) = goal.as_ref().and_then(Goal::seed_grading) {
            // The challenge's setup is the last page's (a fix starts from it broken).
            if lesson.page + 1 != lesson.lesson.pages.len() {
                lesson.challenge.message = Some(
                    "this challenge is graded on the lesson's last page: go there (PgDn), then grade"
                        .to_string(),
                );
                return;
            }
            self.grade_on_seeds(g);
            return;
        }
        if let Some(Goal::Evaluate { eval_episodes, .. }) = goal.as_ref() {
            let episodes = eval_episodes.unwrap_or(100);
            lesson.challenge.pending = Some(lesson.snapshot.evaluations + 1);
            lesson.challenge.message = Some(format!("grading: {episodes} greedy episodes on fixed seeds…"));
            lesson.send(Command::Evaluate { episodes });
            self.after_snapshot();
        }
    }

    pub(super) fn evaluate(&mut self) {
        // On the last page (the challenge's setup) with an evaluation goal, `g` grades it.
        let grades = self.lesson.as_ref().is_some_and(|l| {
            matches!(
                l.current_challenge().map(|c| &c.goal),
                Some(Goal::Evaluate { .. } | Goal::Fix { .. })
            ) && l.page + 1 == l.lesson.pages.len()
        });
        if grades {
            self.grade();
            return;
        }
        if let Some(lesson) = self.lesson.as_mut() {
            if lesson.is_planner() {
                lesson.message = Some("a planner has no agent to evaluate: press n to sweep".to_string());
                return;
            }
            lesson.pending_eval = Some(lesson.snapshot.evaluations + 1);
            lesson.message = Some("evaluating greedily…".to_string());
            lesson.send(Command::Evaluate { episodes: 100 });
            self.after_snapshot();
        }
    }

    /// On the challenge's page (the last), the runner pauses training at the goal's budget;
    /// on every other page training is free.
    pub(super) fn sync_budget(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let cap = lesson.challenge_budget();
        lesson.send(Command::Cap(cap));
    }

    pub(super) fn hint(&mut self) {
        if let Some(lesson) = self.lesson.as_mut() {
            let n = lesson.current_challenge().map_or(0, |c| c.hints.len());
            if self.overlay == Some(Overlay::Hints) || lesson.challenge.hints_shown == 0 {
                lesson.challenge.hints_shown = (lesson.challenge.hints_shown + 1).min(n);
                let (id, shown) = (lesson.lesson.id.clone(), lesson.challenge.hints_shown);
                self.progress.hints_revealed(&id, lesson.challenge.index, shown);
            }
            self.overlay = Some(Overlay::Hints);
        }
    }
}
