//! Doing a run again from its history ([`super::history::RunHistory`]): a session is
//! deterministic, so replaying the starting settings and each live edit at its step gives
//! the same agent, and a session's history is what it needs to be replayed.

use super::history::{ReplayError, RunHistory};
use super::session::Session;

impl Session {
    /// Makes the session `history` started as and trains it exactly as the run did: up to
    /// each edit's step, the edit, and on to the run's length. An edit out of order, one
    /// that would have restarted the agent, or a run that diverges is refused.
    pub fn replay(env_id: &str, agent: &str, history: &RunHistory) -> Result<Session, ReplayError> {
        let mut session = Session::new(history.start(env_id, agent)).map_err(|e| e.to_string())?;
        for edit in &history.edits {
            session.step_to(edit.step)?;
            match session.set_param(&edit.name, &edit.value) {
                Ok(crate::rl::agents::ParamEffect::Live) => {}
                Ok(_) => {
                    return Err(format!(
                        "`{} = {}` restarts the agent, so it cannot be an edit in the middle of a run",
                        edit.name, edit.value
                    ));
                }
                Err(e) => return Err(format!("`{} = {}`: {e}", edit.name, edit.value)),
            }
        }
        session.step_to(history.steps)?;
        if session.metrics().episode_count() != history.episodes {
            return Err(format!(
                "{} steps make {} episodes, not the {} recorded",
                history.steps,
                session.metrics().episode_count(),
                history.episodes
            ));
        }
        Ok(session)
    }

    /// Steps until `steps` steps in all have been taken.
    fn step_to(&mut self, steps: u64) -> Result<(), ReplayError> {
        let now = self.metrics().total_steps;
        if steps < now {
            return Err(format!(
                "an edit at step {steps} comes after step {now}: out of order"
            ));
        }
        for _ in now..steps {
            self.step().map_err(|d| format!("training diverged: {d}"))?;
        }
        Ok(())
    }

    /// This run's history so far.
    pub fn history(&self) -> RunHistory {
        RunHistory {
            env_args: self.started.env_args.clone(),
            settings: self.started.settings.clone(),
            seed: self.started.seed,
            load: self.started.load.clone(),
            edits: self.edits.clone(),
            steps: self.metrics().total_steps,
            episodes: self.metrics().episode_count(),
        }
    }
}
