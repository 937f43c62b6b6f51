//! Script commands for teachers, run beside the others: `expect refused set PARAM VALUE`
//! (a setting or value the lesson must not let a student use) and `save progress FILE` (the
//! run's progress, with its pass records, as `progress export` writes it: a reference pass
//! to verify). [`super::parse`] reads them; the agent's numbers a teacher's `expect metric`
//! reads are in [`super::metrics`], and `rltutor script DIR` and `--seeds` in
//! [`super::run`].

use super::exec::{Executor, Stop};
use std::path::Path;

impl Executor<'_> {
    /// The panel must refuse `name value` (not editable here, or out of range); an accepted
    /// value is a failed expectation and is left applied, as it would be for a student.
    pub(super) fn expect_refused(&mut self, name: &str, value: &str) -> Result<(), Stop> {
        // Only the panel's refusal counts: not a missing lesson or an overlay in the way.
        if self.app.lesson.is_none() || self.app.overlay.is_some() || self.app.play.is_some() {
            return Err(Stop::Bad(
                "`expect refused set` works on a lesson screen with no overlay open (`lesson ID`, `key esc`)"
                    .to_string(),
            ));
        }
        match self.set_param(name, value) {
            Err(Stop::Bad(_)) => Ok(()),
            Err(failed) => Err(failed),
            Ok(()) => Err(self.failed(format!(
                "expected the panel to refuse `{name} {value}`, and it accepted it"
            ))),
        }
    }

    pub(super) fn save_progress(&mut self, path: &Path) -> Result<(), Stop> {
        let json = self.app.progress.progress().to_json();
        crate::files::write_atomically(path, json.as_bytes())
            .map_err(|e| Stop::Bad(format!("cannot write `{}`: {e}", path.display())))
    }
}
