//! A comparison the tutor watches while it trains: the plan's runs on background threads
//! (all cores), each finished run summarised with the ones before it, so the chart and
//! table fill in as runs end. The tutor only swaps in the newest [`Progress`]: no training
//! and no summarising happens on its thread. In virtual time (scripts, tests) the runs
//! train one per [`LiveCompare::tick`] on the caller's thread instead, with the same
//! numbers.

use super::summary::Summary;
use super::{Control, Plan, RunResult, train_run};
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};

/// What the tutor draws of a comparison under way.
#[derive(Clone, Debug, PartialEq)]
pub struct Progress {
    /// Runs finished, and in all.
    pub done: usize,
    pub total: usize,
    pub paused: bool,
    /// Every run finished.
    pub finished: bool,
    pub cancelled: bool,
    /// A run could not be trained; why.
    pub failure: Option<String>,
    /// The runs finished so far, summarised per arm (`None` before the first).
    pub summary: Option<Summary>,
}

/// Where the runs train.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Where {
    /// Background threads, this many.
    Threads(usize),
    /// The caller's thread, one run per tick.
    Inline,
}

/// What the workers share with the tutor.
struct Shared {
    runs: Vec<RunResult>,
    progress: Progress,
    /// A progress the tutor has not taken yet.
    fresh: bool,
}

/// A comparison under way. Dropping it cancels its runs.
pub struct LiveCompare {
    plan: Arc<Plan>,
    control: Arc<Control>,
    shared: Arc<Mutex<Shared>>,
    place: Where,
    /// Inline: the next run to train.
    next: usize,
}

impl LiveCompare {
    /// Starts training `plan`'s runs.
    pub fn start(plan: Plan, place: Where) -> Self {
        let progress = Progress {
            done: 0,
            total: plan.total_runs(),
            paused: false,
            finished: plan.total_runs() == 0,
            cancelled: false,
            failure: None,
            summary: None,
        };
        let live = Self {
            plan: Arc::new(plan),
            control: Arc::new(Control::default()),
            shared: Arc::new(Mutex::new(Shared {
                runs: Vec::new(),
                progress,
                fresh: true,
            })),
            place,
            next: 0,
        };
        if let Where::Threads(n) = place {
            let total = live.plan.total_runs();
            let next = Arc::new(std::sync::atomic::AtomicUsize::new(0));
            for _ in 0..n.clamp(1, total.max(1)) {
                let (plan, control, shared, next) = (
                    live.plan.clone(),
                    live.control.clone(),
                    live.shared.clone(),
                    next.clone(),
                );
                std::thread::spawn(move || {
                    loop {
                        let index = next.fetch_add(1, Ordering::SeqCst);
                        if index >= total || !control.go_on() {
                            break;
                        }
                        let result = train_run(&plan, index, &control);
                        if !record(&plan, &control, &shared, result) {
                            break;
                        }
                    }
                });
            }
        }
        live
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// One frame: inline, trains the next run (unless paused or done).
    pub fn tick(&mut self) {
        if self.place != Where::Inline || self.control.pause.load(Ordering::Relaxed) {
            return;
        }
        if self.next < self.plan.total_runs() && !self.control.cancelled() {
            let result = train_run(&self.plan, self.next, &self.control);
            self.next += 1;
            record(&self.plan, &self.control, &self.shared, result);
        }
    }

    /// The newest progress, if it changed since the last call. Never waits: while a worker
    /// summarises, the last progress stays on screen a frame longer.
    pub fn latest(&self) -> Option<Progress> {
        let mut shared = self.shared.try_lock().ok()?;
        if !shared.fresh {
            return None;
        }
        shared.fresh = false;
        Some(shared.progress.clone())
    }

    pub fn set_paused(&self, paused: bool) {
        self.control.pause.store(paused, Ordering::SeqCst);
        self.update(|p| p.paused = paused);
    }

    /// Stops every run: those under way end at their next episode, none start.
    pub fn cancel(&self) {
        self.control.cancel.store(true, Ordering::SeqCst);
        self.update(|p| {
            if !p.finished {
                p.cancelled = true;
            }
        });
    }

    fn update(&self, change: impl FnOnce(&mut Progress)) {
        if let Ok(mut shared) = self.shared.lock() {
            change(&mut shared.progress);
            shared.fresh = true;
        }
    }
}

impl Drop for LiveCompare {
    fn drop(&mut self) {
        self.control.cancel.store(true, Ordering::SeqCst);
    }
}

/// Puts a finished run with the others and summarises them all (on the worker's thread).
/// Whether its worker should go on.
fn record(
    plan: &Plan,
    control: &Control,
    shared: &Mutex<Shared>,
    result: Result<Option<RunResult>, super::SessionError>,
) -> bool {
    let Ok(mut shared) = shared.lock() else {
        return false;
    };
    match result {
        Ok(Some(run)) => {
            let at = shared.runs.partition_point(|r| r.index < run.index);
            shared.runs.insert(at, run);
            let summary = Summary::of(plan, &shared.runs);
            let done = shared.runs.len();
            let progress = &mut shared.progress;
            progress.done = done;
            progress.finished = done == progress.total;
            progress.summary = Some(summary);
            shared.fresh = true;
            control.done.fetch_add(1, Ordering::SeqCst);
            true
        }
        // Cancelled.
        Ok(None) => false,
        Err(e) => {
            control.cancel.store(true, Ordering::SeqCst);
            shared.progress.failure = Some(e.to_string());
            shared.fresh = true;
            false
        }
    }
}
