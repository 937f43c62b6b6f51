//! rltutor's engine: environments, planning, agents, the neural-network library (`rl`) and
//! training sessions (`train`). It knows nothing of terminals, command lines or lessons;
//! the tutor crate builds on it.
//!
//! Data flows one way: `rl` knows nothing of `train`.

pub mod rl;
pub mod train;
