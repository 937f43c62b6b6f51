//! The experience-replay buffer of DQN: a ring of the last `capacity` transitions, sampled
//! uniformly (with replacement, as Stable-Baselines3 does) into preallocated batches.

use crate::rl::seeding::Rng;
use rand::RngExt;

/// Transitions stored column by column; observations as `f32` rows of `obs_dim`.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayBuffer {
    capacity: usize,
    obs_dim: usize,
    obs: Vec<f32>,
    next_obs: Vec<f32>,
    actions: Vec<usize>,
    rewards: Vec<f32>,
    terminated: Vec<bool>,
    /// Where the next transition goes.
    next: usize,
    len: usize,
}

/// One stored transition, borrowed from the buffer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition<'a> {
    pub obs: &'a [f32],
    pub action: usize,
    pub reward: f32,
    pub next_obs: &'a [f32],
    /// Only true terminations: a time-limit truncation is stored as not terminated, so its
    /// target still bootstraps from the next state.
    pub terminated: bool,
}

impl ReplayBuffer {
    pub fn new(capacity: usize, obs_dim: usize) -> Self {
        assert!(capacity > 0, "a replay buffer needs room for one transition");
        Self {
            capacity,
            obs_dim,
            obs: vec![0.0; capacity * obs_dim],
            next_obs: vec![0.0; capacity * obs_dim],
            actions: vec![0; capacity],
            rewards: vec![0.0; capacity],
            terminated: vec![false; capacity],
            next: 0,
            len: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Stores a transition, overwriting the oldest once full.
    pub fn push(&mut self, obs: &[f32], action: usize, reward: f32, next_obs: &[f32], terminated: bool) {
        let i = self.next;
        let d = self.obs_dim;
        self.obs[i * d..(i + 1) * d].copy_from_slice(obs);
        self.next_obs[i * d..(i + 1) * d].copy_from_slice(next_obs);
        self.actions[i] = action;
        self.rewards[i] = reward;
        self.terminated[i] = terminated;
        self.next = (self.next + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
    }

    /// The transition in slot `i` (`0..len`).
    pub fn get(&self, i: usize) -> Transition<'_> {
        let d = self.obs_dim;
        Transition {
            obs: &self.obs[i * d..(i + 1) * d],
            action: self.actions[i],
            reward: self.rewards[i],
            next_obs: &self.next_obs[i * d..(i + 1) * d],
            terminated: self.terminated[i],
        }
    }

    /// Fills `indices` with slots drawn uniformly with replacement. Panics when empty.
    pub fn sample_indices(&self, rng: &mut Rng, indices: &mut [usize]) {
        assert!(self.len > 0, "cannot sample an empty replay buffer");
        for i in indices.iter_mut() {
            *i = rng.random_range(0..self.len);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::seeding;

    #[test]
    fn ring_overwrites_the_oldest() {
        let mut buffer = ReplayBuffer::new(3, 1);
        for k in 0..5 {
            buffer.push(&[k as f32], k, k as f32, &[k as f32 + 1.0], k == 4);
        }
        assert_eq!(buffer.len(), 3);
        let rewards: Vec<f32> = (0..3).map(|i| buffer.get(i).reward).collect();
        assert_eq!(rewards, vec![3.0, 4.0, 2.0]);
        assert!(buffer.get(1).terminated);
        assert_eq!(buffer.get(1).next_obs, &[5.0]);
        let mut idx = [0; 100];
        buffer.sample_indices(&mut seeding::stream(1, "replay"), &mut idx);
        assert!(idx.iter().all(|&i| i < 3));
        assert!((0..3).all(|k| idx.contains(&k)));
    }
}
