//! The two drivers of a [`Runner`], behind one [`Trainer`] trait: [`ThreadTrainer`] runs it
//! on a worker thread (one control channel in, one latest-wins snapshot slot out), and
//! [`InlineTrainer`] runs the same commands synchronously in virtual time for the scripted
//! headless mode.

use super::runner::{Command, RunSpec, Runner};
use super::snapshot::{Snapshot, Speed};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, TryRecvError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The frame interval the worker trains in between snapshots (about 30 per second).
pub const FRAME: Duration = Duration::from_millis(33);

/// How the App drives training, whichever driver runs it.
pub trait Trainer {
    fn send(&mut self, command: Command);
    /// The newest snapshot, if there is one the caller has not had yet.
    fn latest(&mut self) -> Option<Snapshot>;
    /// The training stopped because of a bug (a panic in the engine): why, once.
    fn failure(&mut self) -> Option<String> {
        None
    }
    /// Virtual time: advance one frame (the inline driver trains a frame's worth when
    /// running; the thread driver ignores it, its worker keeps real time).
    fn tick(&mut self) {}
}

/// A one-value slot: the newest value replaces the one not yet taken.
struct Slot<T> {
    value: Mutex<Option<T>>,
}

/// The worker's end of the snapshot slot.
struct SlotSender<T> {
    slot: Arc<Slot<T>>,
}

impl<T> SlotSender<T> {
    /// Fails once the receiver is gone (the UI has quit).
    fn send(&self, value: T) -> Result<(), T> {
        if Arc::strong_count(&self.slot) < 2 {
            return Err(value);
        }
        *self.slot.value.lock().unwrap_or_else(|e| e.into_inner()) = Some(value);
        Ok(())
    }
}

/// The worker thread's name (the terminal's panic hook tells its panics from the UI's).
pub const THREAD_NAME: &str = "rltutor-trainer";

/// Training on a worker thread.
pub struct ThreadTrainer {
    commands: Sender<Command>,
    slot: Arc<Slot<Snapshot>>,
    handle: Option<JoinHandle<()>>,
    /// Set if the worker panicked (a bug): its message, reported once.
    failure: Arc<Mutex<Option<String>>>,
}

impl ThreadTrainer {
    pub fn spawn(spec: RunSpec) -> Self {
        let (commands, rx) = mpsc::channel();
        let slot = Arc::new(Slot {
            value: Mutex::new(None),
        });
        let out = SlotSender {
            slot: Arc::clone(&slot),
        };
        let failure = Arc::new(Mutex::new(None));
        let failed = Arc::clone(&failure);
        let handle = std::thread::Builder::new()
            .name(THREAD_NAME.to_string())
            .spawn(move || {
                // A panic here is a bug in the engine; the UI says so instead of dying.
                let run = std::panic::AssertUnwindSafe(|| worker_loop(Runner::new(spec), rx, out));
                if let Err(payload) = std::panic::catch_unwind(run) {
                    let message = payload
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| payload.downcast_ref::<String>().cloned())
                        .unwrap_or_else(|| "unknown panic".to_string());
                    *failed.lock().unwrap_or_else(|e| e.into_inner()) = Some(message);
                }
            })
            .expect("spawn the training thread");
        Self {
            commands,
            slot,
            handle: Some(handle),
            failure,
        }
    }
}

impl Trainer for ThreadTrainer {
    fn send(&mut self, command: Command) {
        // A send fails only if the worker has ended; the UI then keeps the last snapshot.
        let _ = self.commands.send(command);
    }

    fn latest(&mut self) -> Option<Snapshot> {
        self.slot.value.lock().unwrap_or_else(|e| e.into_inner()).take()
    }

    fn failure(&mut self) -> Option<String> {
        self.failure.lock().unwrap_or_else(|e| e.into_inner()).take()
    }
}

impl Drop for ThreadTrainer {
    fn drop(&mut self) {
        let _ = self.commands.send(Command::Quit);
        if let Some(handle) = self.handle.take() {
            let _ = handle.join();
        }
    }
}

fn worker_loop(mut runner: Runner, rx: Receiver<Command>, out: SlotSender<Snapshot>) {
    let mut dirty = true;
    let mut last_tick = Instant::now();
    let mut owed = 0.0_f64;
    loop {
        loop {
            match rx.try_recv() {
                Ok(Command::Quit) | Err(TryRecvError::Disconnected) => return,
                Ok(command) => {
                    runner.apply(command);
                    dirty = true;
                }
                Err(TryRecvError::Empty) => break,
            }
        }
        if dirty {
            if out.send(runner.snapshot_mut()).is_err() {
                return;
            }
            dirty = false;
        }
        if !runner.is_running() {
            // Paused: sleep until the next command, using no CPU.
            match rx.recv() {
                Ok(Command::Quit) | Err(_) => return,
                Ok(command) => {
                    runner.apply(command);
                    dirty = true;
                    last_tick = Instant::now();
                    owed = 0.0;
                }
            }
            continue;
        }
        let frame_start = Instant::now();
        match runner.speed() {
            Speed::Full => {
                runner.train_for(FRAME);
                dirty = true;
            }
            Speed::PerSecond(rate) => {
                owed += frame_start.duration_since(last_tick).as_secs_f64() * f64::from(rate);
                // Never owe more than a second's worth (after a stall).
                owed = owed.min(f64::from(rate));
                let due = owed.floor();
                owed -= due;
                if due > 0.0 {
                    runner.train_steps(due as u64);
                    dirty = true;
                }
                last_tick = frame_start;
                let rest = FRAME.saturating_sub(frame_start.elapsed());
                match rx.recv_timeout(rest) {
                    Ok(Command::Quit) | Err(RecvTimeoutError::Disconnected) => return,
                    Ok(command) => {
                        runner.apply(command);
                        dirty = true;
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
        }
    }
}

/// Training in the caller's thread, in virtual time: commands run at once and a frame
/// passes only when [`Trainer::tick`] is called. Scripts use it, so the same script gives
/// the same screens every time.
pub struct InlineTrainer {
    runner: Runner,
    fresh: bool,
    owed: f64,
}

impl InlineTrainer {
    pub fn new(spec: RunSpec) -> Self {
        Self {
            runner: Runner::new(spec),
            fresh: true,
            owed: 0.0,
        }
    }

    pub fn runner(&self) -> &Runner {
        &self.runner
    }
}

impl Trainer for InlineTrainer {
    fn send(&mut self, command: Command) {
        self.runner.apply(command);
        self.fresh = true;
    }

    fn latest(&mut self) -> Option<Snapshot> {
        if !self.fresh {
            return None;
        }
        self.fresh = false;
        Some(self.runner.snapshot_mut())
    }

    fn tick(&mut self) {
        if !self.runner.is_running() {
            return;
        }
        let steps = match self.runner.speed() {
            // Virtual full speed: a fixed number of steps per frame, so it repeats.
            Speed::Full => 1000,
            Speed::PerSecond(rate) => {
                self.owed += f64::from(rate) * FRAME.as_secs_f64();
                let due = self.owed.floor();
                self.owed -= due;
                due as u64
            }
        };
        if steps > 0 {
            self.runner.train_steps(steps);
            self.fresh = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::SessionConfig;
    use crate::train::runner::Budget;
    use crate::train::snapshot::Status;

    #[test]
    fn slot_keeps_only_the_latest_and_fails_without_a_receiver() {
        let slot = Arc::new(Slot {
            value: Mutex::new(None),
        });
        let tx = SlotSender {
            slot: Arc::clone(&slot),
        };
        tx.send(1).unwrap();
        tx.send(2).unwrap();
        assert_eq!(slot.value.lock().unwrap().take(), Some(2));
        drop(slot);
        assert_eq!(tx.send(3), Err(3));
    }

    fn taxi(agent: &str) -> RunSpec {
        RunSpec::Agent(SessionConfig {
            load: None,
            env_id: "Taxi-v3".into(),
            env_args: vec![],
            agent: agent.into(),
            settings: vec![],
            seed: 1,
        })
    }

    #[test]
    fn the_worker_trains_in_the_background_and_pauses() {
        let mut trainer = ThreadTrainer::spawn(taxi("random"));
        trainer.send(Command::SetSpeed(Speed::Full));
        trainer.send(Command::Run);
        let start = Instant::now();
        let mut latest = Snapshot::default();
        while latest.total_steps < 1000 {
            assert!(start.elapsed() < Duration::from_secs(10), "no training progress");
            if let Some(s) = trainer.latest() {
                latest = s;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        trainer.send(Command::Pause);
        // Once paused, the steps stop changing.
        let mut paused = None;
        while paused.is_none() {
            assert!(start.elapsed() < Duration::from_secs(10), "never paused");
            if let Some(s) = trainer.latest().filter(|s| s.status == Status::Paused) {
                paused = Some(s.total_steps);
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_millis(100));
        let after = trainer.latest().map_or(paused, |s| Some(s.total_steps));
        assert_eq!(after, paused);
        drop(trainer); // joins the worker
    }

    #[test]
    fn the_inline_trainer_repeats_exactly() {
        let run = || {
            let mut t = InlineTrainer::new(taxi("q-learning"));
            t.send(Command::SetParam {
                name: "alpha".into(),
                value: "0.5".into(),
            });
            t.send(Command::Train(Budget::Episodes(20)));
            t.send(Command::SetSpeed(Speed::PerSecond(300)));
            t.send(Command::Run);
            for _ in 0..10 {
                t.tick();
            }
            t.latest().expect("a snapshot")
        };
        let (a, b) = (run(), run());
        assert_eq!(a, b);
        assert!(a.episodes >= 20 && a.total_steps > 0);
        assert_eq!(a.marks.len(), 1, "the edit is marked on the chart");
    }
}
