//! Schedules for exploration rates and learning rates: a value as a function of the
//! number of finished episodes.
//!
//! - `constant`: always `start`.
//! - `linear`: from `start` down to `min` over `episodes` episodes, then `min`.
//! - `exponential`: `max(min, start · decay^episode)`.
//! - `log`: `max(min, min(1, 1 − log10((episode + 1) / k)))`, the schedule of the classic
//!   bucketed CartPole Q-learner: 1 for the first `k/10` or so episodes, then falling by 1
//!   every tenfold of episodes. (Older save and lesson files call it `thesis`, and `k`
//!   `thesis_k`; both names still load.)

crate::rl::params::named_choices! {
    /// The shape of a schedule, as `--set epsilon_schedule=...` names it (the names the
    /// command line accepts, in this order).
    pub enum ScheduleKind {
        Constant = "constant",
        Linear = "linear",
        Exponential = "exponential",
        // `thesis`: the name older save and lesson files use.
        Log = "log" | "thesis",
    }
}

impl ScheduleKind {
    pub fn parse(name: &str) -> Option<Self> {
        Self::from_name(name)
    }
}

/// A schedule with its numbers. Only the fields its kind uses matter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    pub kind: ScheduleKind,
    /// The value at episode 0 (`constant`, `linear`, `exponential`).
    pub start: f64,
    /// The floor every decaying schedule stops at.
    pub min: f64,
    /// `exponential`: the factor per episode.
    pub decay: f64,
    /// `linear`: episodes from `start` to `min`.
    pub episodes: f64,
    /// `log`: the divisor `k`.
    pub k: f64,
}

impl Schedule {
    pub fn constant(value: f64) -> Self {
        Self {
            kind: ScheduleKind::Constant,
            start: value,
            min: value,
            decay: 1.0,
            episodes: 1.0,
            k: 1.0,
        }
    }

    pub fn linear(start: f64, min: f64, episodes: f64) -> Self {
        Self {
            kind: ScheduleKind::Linear,
            episodes,
            min,
            ..Self::constant(start)
        }
    }

    pub fn exponential(start: f64, min: f64, decay: f64) -> Self {
        Self {
            kind: ScheduleKind::Exponential,
            decay,
            min,
            ..Self::constant(start)
        }
    }

    pub fn log(min: f64, k: f64) -> Self {
        Self {
            kind: ScheduleKind::Log,
            k,
            min,
            ..Self::constant(1.0)
        }
    }

    /// The value after `episode` finished episodes.
    pub fn value(&self, episode: u64) -> f64 {
        let e = episode as f64;
        match self.kind {
            ScheduleKind::Constant => self.start,
            ScheduleKind::Linear => {
                let fraction = if self.episodes > 0.0 {
                    (e / self.episodes).min(1.0)
                } else {
                    1.0
                };
                // Never rise: a `min` above `start` leaves the value at `start`.
                (self.start + (self.min - self.start) * fraction).min(self.start)
            }
            ScheduleKind::Exponential => (self.start * self.decay.powf(e)).max(self.min).min(self.start),
            ScheduleKind::Log => {
                let k = self.k.max(f64::MIN_POSITIVE);
                (1.0 - ((e + 1.0) / k).log10()).min(1.0).max(self.min)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_stays() {
        assert_eq!(Schedule::constant(0.3).value(0), 0.3);
        assert_eq!(Schedule::constant(0.3).value(10_000), 0.3);
    }

    #[test]
    fn linear_reaches_its_floor_and_stays() {
        let s = Schedule::linear(1.0, 0.1, 100.0);
        assert_eq!(s.value(0), 1.0);
        assert!((s.value(50) - 0.55).abs() < 1e-12);
        assert!((s.value(100) - 0.1).abs() < 1e-12);
        assert!((s.value(1000) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn exponential_decays_to_its_floor() {
        let s = Schedule::exponential(1.0, 0.05, 0.9);
        assert_eq!(s.value(0), 1.0);
        assert!((s.value(2) - 0.81).abs() < 1e-12);
        assert_eq!(s.value(1000), 0.05);
    }

    #[test]
    fn log_schedule_matches_its_formula() {
        // max(0.1, min(1, 1 - log10((e + 1) / 25)))
        let s = Schedule::log(0.1, 25.0);
        assert_eq!(s.value(0), 1.0);
        assert_eq!(s.value(24), 1.0);
        assert_eq!(s.value(249), 0.1);
        assert!((s.value(49) - (1.0 - 2f64.log10())).abs() < 1e-12);
        assert_eq!(s.value(100_000), 0.1);
    }

    #[test]
    fn names_round_trip() {
        for name in ScheduleKind::NAMES {
            assert_eq!(ScheduleKind::parse(name).unwrap().name(), *name);
        }
        assert_eq!(ScheduleKind::parse("cosine"), None);
    }
}
