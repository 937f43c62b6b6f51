//! A small neural-network library on nalgebra (f32).
