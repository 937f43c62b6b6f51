//! Grading a challenge on many seeds: a fresh agent with the student's settings on each
//! of the seeds 1..=n, trained for exactly the budget, then evaluated greedily. On the
//! thread driver it runs on a thread of its own (the tutor shows a progress line); on the
//! inline driver (scripts, tests) it runs at once, in virtual time.

use super::driver::Driver;
use crate::lesson::SeedGrading;
use crate::train::metrics::EvalResult;
use crate::train::{Session, SessionConfig};
use std::sync::mpsc::{self, Receiver, TryRecvError};

/// One seed's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct SeedResult {
    pub seed: u64,
    /// The metric's value, or why the seed could not be trained.
    pub score: Result<f64, String>,
    pub passed: bool,
}

/// A many-seed grading under way (or done).
pub struct SeedGrader {
    pub metric: String,
    pub threshold: f64,
    pub seeds: usize,
    pub required: usize,
    pub budget: usize,
    pub results: Vec<SeedResult>,
    /// The settings graded (a pass records them).
    pub env_args: Vec<(String, String)>,
    pub settings: Vec<(String, String)>,
    rx: Option<Receiver<SeedResult>>,
}

impl std::fmt::Debug for SeedGrader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SeedGrader")
            .field("results", &self.results)
            .finish_non_exhaustive()
    }
}

impl SeedGrader {
    pub fn done(&self) -> bool {
        self.results.len() >= self.seeds
    }

    pub fn passed_count(&self) -> usize {
        self.results.iter().filter(|r| r.passed).count()
    }

    /// "grading: 3 of 10 seeds trained, 2 passed so far…"
    pub fn progress_line(&self) -> String {
        format!(
            "grading: {} of {} seeds trained ({} episodes each), {} passed so far…",
            self.results.len(),
            self.seeds,
            self.budget,
            self.passed_count()
        )
    }

    /// Starts grading `config` on the goal's seeds: at once on the inline driver, on a
    /// thread of its own on the thread driver (see [`SeedGrader::receive`]).
    pub(super) fn start(config: SessionConfig, g: &SeedGrading<'_>, driver: Driver) -> Self {
        let spec = GradingSpec::of(g);
        let seeds: Vec<u64> = (1..=g.seeds as u64).collect();
        let mut grader = SeedGrader {
            metric: spec.metric.clone(),
            threshold: g.threshold,
            seeds: g.seeds,
            required: g.required,
            budget: g.budget,
            results: Vec::new(),
            env_args: config.env_args.clone(),
            settings: config.settings.clone(),
            rx: None,
        };
        match driver {
            Driver::Inline => {
                grader.results = seeds.iter().map(|&s| grade_seed(&config, s, &spec)).collect();
            }
            Driver::Thread => {
                let (tx, rx) = mpsc::channel();
                std::thread::spawn(move || {
                    for s in seeds {
                        if tx.send(grade_seed(&config, s, &spec)).is_err() {
                            return; // the student left the lesson: stop
                        }
                    }
                });
                grader.rx = Some(rx);
            }
        }
        grader
    }

    /// Takes the seeds graded on the thread since the last call.
    pub(super) fn receive(&mut self) {
        if let Some(rx) = self.rx.as_ref() {
            loop {
                match rx.try_recv() {
                    Ok(r) => self.results.push(r),
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => {
                        self.rx = None;
                        break;
                    }
                }
            }
        }
    }
}

/// The score a metric gives an evaluation.
pub fn score(metric: &str, r: &EvalResult) -> f64 {
    match metric {
        "success_rate" => r.success_rate,
        "mean_minus_std" => r.mean_return - r.std_return,
        _ => r.mean_return,
    }
}

/// Trains one seed for the budget and grades it.
fn grade_seed(config: &SessionConfig, seed: u64, g: &GradingSpec) -> SeedResult {
    let run = || -> Result<f64, String> {
        let mut session = Session::new(SessionConfig {
            seed,
            ..config.clone()
        })
        .map_err(|e| e.to_string())?;
        session
            .run_episodes(g.budget)
            .map_err(|d| format!("training diverged: {d}"))?;
        Ok(score(&g.metric, &session.evaluate(g.eval_episodes)))
    };
    let score = run();
    let passed = score.as_ref().is_ok_and(|s| *s >= g.threshold);
    SeedResult { seed, score, passed }
}

/// Grades `config` on each of the goal's seeds 1..=n in turn (`progress verify` re-grades a
/// pass with it).
pub fn grade_seeds(config: &SessionConfig, g: &SeedGrading<'_>) -> Vec<SeedResult> {
    let spec = GradingSpec::of(g);
    (1..=g.seeds as u64)
        .map(|s| grade_seed(config, s, &spec))
        .collect()
}

/// An owned copy of a goal's [`SeedGrading`] (it travels to the grading thread).
#[derive(Clone, Debug)]
struct GradingSpec {
    metric: String,
    threshold: f64,
    eval_episodes: usize,
    budget: usize,
}

impl GradingSpec {
    fn of(g: &SeedGrading<'_>) -> Self {
        Self {
            metric: g.metric.to_string(),
            threshold: g.threshold,
            eval_episodes: g.eval_episodes,
            budget: g.budget,
        }
    }
}
