//! The experience-replay buffer of DQN: a ring of the last `capacity` transitions, sampled
//! uniformly (with replacement, as Stable-Baselines3 does) into preallocated batches.

use crate::rl::seeding::Rng;
use rand::RngExt;
use serde::Deserialize;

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

/// A buffer as a save file holds it: the filled slots only (slots `0..len`, since the ring
/// fills from 0), so a half-empty 100k buffer does not write 100k zeros.
#[derive(serde::Serialize, serde::Deserialize)]
struct SavedReplay {
    capacity: usize,
    obs_dim: usize,
    next: usize,
    len: usize,
    obs: Vec<f32>,
    next_obs: Vec<f32>,
    actions: Vec<usize>,
    rewards: Vec<f32>,
    terminated: Vec<bool>,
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

    /// The buffer's contents and ring position as JSON, for a save file.
    pub fn to_json(&self) -> serde_json::Value {
        let (n, d) = (self.len, self.obs_dim);
        let saved = SavedReplay {
            capacity: self.capacity,
            obs_dim: d,
            next: self.next,
            len: n,
            obs: self.obs[..n * d].to_vec(),
            next_obs: self.next_obs[..n * d].to_vec(),
            actions: self.actions[..n].to_vec(),
            rewards: self.rewards[..n].to_vec(),
            terminated: self.terminated[..n].to_vec(),
        };
        serde_json::to_value(saved).expect("a replay buffer is plain numbers")
    }

    /// The inverse of [`ReplayBuffer::to_json`]; the error names the field that is wrong.
    pub fn from_json(json: &serde_json::Value) -> Result<Self, String> {
        let s = SavedReplay::deserialize(json).map_err(|e| format!("`replay`: {e}"))?;
        let (n, d) = (s.len, s.obs_dim);
        let lengths_fit = s.obs.len() == n * d
            && s.next_obs.len() == n * d
            && s.actions.len() == n
            && s.rewards.len() == n
            && s.terminated.len() == n;
        if s.capacity == 0 || n > s.capacity || s.next >= s.capacity || !lengths_fit {
            return Err(format!(
                "`replay` is damaged: capacity {}, len {n}, next {} and its lists' lengths do not fit together",
                s.capacity, s.next
            ));
        }
        let mut buffer = Self::new(s.capacity, d);
        buffer.obs[..n * d].copy_from_slice(&s.obs);
        buffer.next_obs[..n * d].copy_from_slice(&s.next_obs);
        buffer.actions[..n].copy_from_slice(&s.actions);
        buffer.rewards[..n].copy_from_slice(&s.rewards);
        buffer.terminated[..n].copy_from_slice(&s.terminated);
        buffer.next = s.next;
        buffer.len = n;
        Ok(buffer)
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Floats per stored observation.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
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
