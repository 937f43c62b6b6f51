//! One `u64` seed per run, split into independent named streams (env, exploration,
//! replay, network init, evaluation), so that changing how one of them is used does not
//! shift every other random draw.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The random generator used everywhere: ChaCha8 gives the same numbers on every
/// platform and across rand versions.
pub type Rng = ChaCha8Rng;

/// A seed for the named stream of a run, mixed with SplitMix64 so that nearby seeds and
/// similar names give unrelated streams.
pub fn derive_seed(seed: u64, stream: &str) -> u64 {
    // FNV-1a of the name, then SplitMix64 of the combination.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in stream.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    splitmix64(seed ^ splitmix64(h))
}

/// A generator for the named stream of a run.
pub fn stream(seed: u64, name: &str) -> Rng {
    Rng::seed_from_u64(derive_seed(seed, name))
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_by_name_and_seed() {
        assert_ne!(derive_seed(1, "env"), derive_seed(1, "explore"));
        assert_ne!(derive_seed(1, "env"), derive_seed(2, "env"));
        assert_eq!(derive_seed(7, "env"), derive_seed(7, "env"));
    }
}
