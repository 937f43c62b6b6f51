//! Grading the open challenge on many seeds: the app starts a [`SeedGrader`] with the
//! student's settings and takes its verdict once every seed is in.

use super::grading::SeedGrader;
use super::state::App;
use crate::lesson::SeedGrading;
use crate::lesson::passes::Evidence;
use crate::plain::format_number;
use crate::train::runner::{Command, RunSpec};

impl App {
    /// Starts grading the challenge on its seeds with the student's current settings.
    pub(super) fn grade_on_seeds(&mut self, g: SeedGrading<'_>) {
        let driver = self.driver;
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let RunSpec::Agent(config) = lesson.spec.clone() else {
            return;
        };
        lesson.send(Command::Pause);
        let grader = SeedGrader::start(config, &g, driver);
        lesson.challenge.message = Some(grader.progress_line());
        lesson.challenge.grading = Some(grader);
        self.poll_grading();
    }

    /// Takes the seeds graded since the last frame; when all are in, the verdict.
    pub fn poll_grading(&mut self) {
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let Some(grader) = lesson.challenge.grading.as_mut() else {
            return;
        };
        grader.receive();
        if !grader.done() {
            lesson.challenge.message = Some(grader.progress_line());
            lesson.message = lesson.challenge.message.clone();
            return;
        }
        let Some(grader) = lesson.challenge.grading.take() else {
            return;
        };
        let passed = grader.passed_count();
        let scores: Vec<String> = grader
            .results
            .iter()
            .map(|r| match &r.score {
                Ok(s) => format!(
                    "seed {}: {}{}",
                    r.seed,
                    format_number(*s),
                    if r.passed { " ✓" } else { "" }
                ),
                Err(why) => format!("seed {}: {why}", r.seed),
            })
            .collect();
        let best = grader
            .results
            .iter()
            .filter_map(|r| r.score.as_ref().ok().copied())
            .fold(f64::NEG_INFINITY, f64::max);
        let (metric, threshold, required, seeds) = (
            grader.metric.clone(),
            grader.threshold,
            grader.required,
            grader.seeds,
        );
        let (id, index) = (lesson.lesson.id.clone(), lesson.challenge.index);
        if best.is_finite() {
            self.progress.score(&id, index, best);
        }
        let Some(lesson) = self.lesson.as_mut() else {
            return;
        };
        let summary = format!(
            "{passed} of {seeds} seeds reached {metric} ≥ {} (needed {required})",
            format_number(threshold)
        );
        lesson.challenge.seed_lines = scores;
        if passed >= required {
            let end = lesson.solution_and_next();
            lesson.challenge.message = Some(format!("passed! {summary}. {end}"));
            lesson.message = Some(format!("challenge passed! {summary} (c shows the solution)"));
            if !lesson.challenge.passed {
                lesson.challenge.passed = true;
                let evidence = Evidence::Seeds {
                    env_args: grader.env_args.clone(),
                    settings: grader.settings.clone(),
                };
                self.record_pass(index, passed as f64, Some(evidence));
            }
        } else {
            lesson.challenge.message = Some(format!(
                "not yet: {summary}. Change a setting (H for a hint) and grade again."
            ));
            lesson.message = lesson.challenge.message.clone();
        }
    }
}
