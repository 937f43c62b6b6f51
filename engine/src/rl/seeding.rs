//! One `u64` seed per run, split into independent named streams (env, exploration,
//! replay, network init, evaluation), so that changing how one of them is used does not
//! shift every other random draw.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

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

/// The full state of a stream (seed, stream id and position) as JSON, in rand_chacha's
/// serde form: `{"seed": [32 bytes], "stream": n, "word_pos": n}`.
pub fn rng_to_json(rng: &Rng) -> serde_json::Value {
    // A ChaCha state is plain numbers; only a position beyond 2^64 words (more than a
    // hundred years of drawing) would not fit a JSON number.
    serde_json::to_value(rng).expect("a random stream's state is plain numbers")
}

/// The inverse of [`rng_to_json`].
pub fn rng_from_json(json: &serde_json::Value) -> Result<Rng, String> {
    Rng::deserialize(json).map_err(|e| {
        format!("its random-stream state is damaged ({e}); it must be {{\"seed\": [32 bytes], \"stream\": n, \"word_pos\": n}}")
    })
}

/// A stream's state as save files of version 1 wrote it — `{"seed": "64 hex digits",
/// "stream": "n" or n, "word_pos": "n"}` — in the form [`rng_from_json`] reads.
pub fn rng_json_from_v1(old: &serde_json::Value) -> Result<serde_json::Value, String> {
    let bad = |what: &str| format!("its random-stream state is damaged: bad `{what}`");
    let hex = old["seed"]
        .as_str()
        .filter(|h| h.len() == 64)
        .ok_or_else(|| bad("seed"))?;
    let seed = (0..32)
        .map(|i| {
            hex.get(2 * i..2 * i + 2)
                .and_then(|b| u8::from_str_radix(b, 16).ok())
        })
        .collect::<Option<Vec<u8>>>()
        .ok_or_else(|| bad("seed"))?;
    let number = |v: &serde_json::Value| v.as_u64().or_else(|| v.as_str().and_then(|s| s.parse().ok()));
    let stream = number(&old["stream"]).ok_or_else(|| bad("stream"))?;
    let word_pos = number(&old["word_pos"]).ok_or_else(|| bad("word_pos"))?;
    Ok(serde_json::json!({"seed": seed, "stream": stream, "word_pos": word_pos}))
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

    #[test]
    fn rng_state_round_trips_and_version_1_states_continue() {
        use rand::RngExt;
        let mut rng = stream(3, "x");
        for _ in 0..17 {
            rng.random::<u32>();
        }
        let mut back = rng_from_json(&rng_to_json(&rng)).unwrap();
        let seed: String = rng.get_seed().iter().map(|b| format!("{b:02x}")).collect();
        let v1 = serde_json::json!({"seed": seed, "stream": "0", "word_pos": rng.get_word_pos().to_string()});
        let mut migrated = rng_from_json(&rng_json_from_v1(&v1).unwrap()).unwrap();
        let next = rng.random::<u64>();
        assert_eq!(back.random::<u64>(), next);
        assert_eq!(migrated.random::<u64>(), next);
        let damaged = serde_json::json!({"seed": "zz", "stream": 0, "word_pos": "1"});
        assert!(rng_json_from_v1(&damaged).unwrap_err().contains("`seed`"));
    }
}
