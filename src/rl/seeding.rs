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

/// The full state of a ChaCha8 stream: seed, stream id and position.
pub fn rng_to_json(rng: &Rng) -> serde_json::Value {
    let seed: String = rng.get_seed().iter().map(|b| format!("{b:02x}")).collect();
    serde_json::json!({
        "seed": seed,
        "stream": rng.get_stream().to_string(),
        "word_pos": rng.get_word_pos().to_string(),
    })
}

/// The inverse of [`rng_to_json`].
pub fn rng_from_json(json: &serde_json::Value) -> Result<Rng, String> {
    let bad = || "its random-stream state (`rng`) is damaged".to_string();
    let hex = json["seed"].as_str().ok_or_else(bad)?;
    if hex.len() != 64 {
        return Err(bad());
    }
    let mut seed = [0u8; 32];
    for (i, byte) in seed.iter_mut().enumerate() {
        *byte = u8::from_str_radix(hex.get(2 * i..2 * i + 2).ok_or_else(bad)?, 16).map_err(|_| bad())?;
    }
    let stream: u64 = json["stream"]
        .as_str()
        .and_then(|s| s.parse().ok())
        .ok_or_else(bad)?;
    let word_pos: u128 = json["word_pos"]
        .as_str()
        .and_then(|s| s.parse().ok())
        .ok_or_else(bad)?;
    let mut rng = Rng::from_seed(seed);
    rng.set_stream(stream);
    rng.set_word_pos(word_pos);
    Ok(rng)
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
