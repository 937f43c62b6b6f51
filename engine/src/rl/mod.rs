//! The engine: environments, planning, agents and the neural-network library.
//! Nothing in here knows about terminals or the tutor.

pub mod agents;
pub mod discretize;
pub mod env;
pub mod envs;
pub mod frame;
pub mod nn;
pub mod params;
pub mod planning;
pub mod replay;
pub mod schedule;
pub mod seeding;
pub mod tabular;
