//! A private CartPole with Gymnasium's Euler physics, used by the timing example and the
//! learning tests until the project's own `CartPole-v1` is merged. Reset draws from a
//! ChaCha stream (not numpy's PCG64), so its episodes differ from Gymnasium's, not its
//! dynamics.

use rand::{RngExt, SeedableRng};
use rltutor::rl::env::{CartPoleFrame, Env, EnvError, Frame, Obs, ObservationSpace, Step, TimeLimit};
use rltutor::rl::seeding::Rng;

const GRAVITY: f64 = 9.8;
const MASSPOLE: f64 = 0.1;
const TOTAL_MASS: f64 = 1.1;
const LENGTH: f64 = 0.5;
const POLEMASS_LENGTH: f64 = 0.05;
const FORCE_MAG: f64 = 10.0;
const TAU: f64 = 0.02;
const X_THRESHOLD: f64 = 2.4;
const THETA_THRESHOLD: f64 = 12.0 * 2.0 * std::f64::consts::PI / 360.0;

#[derive(Clone)]
pub struct CartPole {
    state: [f64; 4],
    rng: Rng,
    threshold: f64,
    id: &'static str,
}

/// `CartPole-v1` (500 steps, solved at 475) or `CartPole-v0` (200, 195).
pub fn make(v0: bool) -> TimeLimit<CartPole> {
    let (id, limit, threshold) = if v0 {
        ("CartPole-v0", 200, 195.0)
    } else {
        ("CartPole-v1", 500, 475.0)
    };
    TimeLimit::new(
        CartPole {
            state: [0.0; 4],
            rng: Rng::seed_from_u64(0),
            threshold,
            id,
        },
        Some(limit),
    )
}

impl Env for CartPole {
    fn id(&self) -> &str {
        self.id
    }

    fn reset(&mut self, seed: Option<u64>) -> Obs {
        if let Some(seed) = seed {
            self.rng = Rng::seed_from_u64(seed);
        }
        for s in &mut self.state {
            *s = self.rng.random_range(-0.05..0.05);
        }
        Obs::vector(&self.state)
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let [x, x_dot, theta, theta_dot] = self.state;
        let force = if action == 1 { FORCE_MAG } else { -FORCE_MAG };
        let (sin, cos) = (theta.sin(), theta.cos());
        let temp = (force + POLEMASS_LENGTH * theta_dot * theta_dot * sin) / TOTAL_MASS;
        let theta_acc =
            (GRAVITY * sin - cos * temp) / (LENGTH * (4.0 / 3.0 - MASSPOLE * cos * cos / TOTAL_MASS));
        let x_acc = temp - POLEMASS_LENGTH * theta_acc * cos / TOTAL_MASS;
        self.state = [
            x + TAU * x_dot,
            x_dot + TAU * x_acc,
            theta + TAU * theta_dot,
            theta_dot + TAU * theta_acc,
        ];
        let [x, _, theta, _] = self.state;
        let terminated = !(-X_THRESHOLD..=X_THRESHOLD).contains(&x)
            || !(-THETA_THRESHOLD..=THETA_THRESHOLD).contains(&theta);
        Ok(Step {
            obs: Obs::vector(&self.state),
            reward: 1.0,
            terminated,
            truncated: false,
        })
    }

    fn n_actions(&self) -> usize {
        2
    }

    fn action_names(&self) -> &'static [&'static str] {
        &["Left", "Right"]
    }

    fn observation_space(&self) -> ObservationSpace {
        let high = vec![4.8, f64::INFINITY, 0.418_879_032_135_009_77, f64::INFINITY];
        ObservationSpace::Box {
            low: high.iter().map(|h| -h).collect(),
            high,
        }
    }

    fn state(&self) -> Obs {
        Obs::vector(&self.state)
    }

    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        let v = state.as_vector().unwrap_or(&[]);
        if v.len() != 4 {
            return Err(EnvError::BadState {
                env: self.id.to_string(),
                state: format!("{state:?}"),
                expected: "four numbers".to_string(),
            });
        }
        self.state.copy_from_slice(v);
        Ok(())
    }

    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        let values: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse()).collect();
        match values {
            Ok(v) if v.len() == 4 => Ok(Obs::vector(&v)),
            _ => Err(EnvError::BadState {
                env: self.id.to_string(),
                state: text.to_string(),
                expected: "x,x_dot,theta,theta_dot".to_string(),
            }),
        }
    }

    fn frame(&self) -> Frame {
        let [x, x_dot, theta, theta_dot] = self.state;
        Frame::CartPole(CartPoleFrame {
            x,
            x_dot,
            theta,
            theta_dot,
            x_threshold: X_THRESHOLD,
            theta_threshold: THETA_THRESHOLD,
            last_action: None,
        })
    }

    fn ansi(&self) -> String {
        format!("{:?}\n", self.state)
    }

    fn reward_threshold(&self) -> Option<f64> {
        Some(self.threshold)
    }

    fn is_success(&self, last: &Step) -> bool {
        last.truncated && !last.terminated
    }

    fn clone_box(&self) -> Box<dyn Env> {
        Box::new(self.clone())
    }
}
