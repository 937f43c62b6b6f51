//! Networks and optimizer state as JSON, for saving agents.
//! Floats are written as JSON numbers (f32 → f64 is exact, and serde_json's
//! `float_roundtrip` reads them back bit for bit).

use super::{Activation, Adam, Mlp};
use crate::rl::seeding::Rng;
use rand::SeedableRng;
use serde_json::{Value, json};

pub fn mlp_to_json(net: &Mlp<f32>) -> Value {
    json!({
        "sizes": net.sizes(),
        "activation": net.activation.name(),
        "params": net.flat_params(),
    })
}

pub fn mlp_from_json(value: &Value) -> Result<Mlp<f32>, String> {
    let sizes: Vec<usize> =
        serde_json::from_value(value["sizes"].clone()).map_err(|e| format!("network `sizes`: {e}"))?;
    if sizes.len() < 2 || sizes.contains(&0) {
        return Err(format!(
            "network `sizes` must be at least two positive sizes, got {sizes:?}"
        ));
    }
    let activation = value["activation"]
        .as_str()
        .and_then(Activation::from_name)
        .ok_or_else(|| format!("network `activation` must be one of {:?}", Activation::NAMES))?;
    let params: Vec<f32> =
        serde_json::from_value(value["params"].clone()).map_err(|e| format!("network `params`: {e}"))?;
    // The sizes are checked against the weights actually stored before a network of those
    // sizes is allocated: an edited file naming huge layers must be refused, not built.
    let needed = sizes.windows(2).try_fold(0usize, |total, w| {
        w[0].checked_add(1)
            .and_then(|inputs| inputs.checked_mul(w[1]))
            .and_then(|layer| total.checked_add(layer))
    });
    if needed != Some(params.len()) {
        return Err(format!(
            "network `sizes` {sizes:?} need {} parameters, but the file holds {}",
            needed.map_or("more than 2^64".to_string(), |n| n.to_string()),
            params.len()
        ));
    }
    let mut net = Mlp::new(&sizes, activation, &mut Rng::seed_from_u64(0));
    net.set_flat_params(&params)?;
    Ok(net)
}

pub fn adam_to_json(adam: &Adam<f32>) -> Value {
    json!({"t": adam.t, "m": adam.m, "v": adam.v})
}

/// Restores the moments and step count into an optimizer built for the same network.
pub fn adam_from_json(adam: &mut Adam<f32>, value: &Value) -> Result<(), String> {
    let t = value["t"]
        .as_u64()
        .ok_or("optimizer `t` must be a whole number")?;
    let m: Vec<Vec<f32>> =
        serde_json::from_value(value["m"].clone()).map_err(|e| format!("optimizer `m`: {e}"))?;
    let v: Vec<Vec<f32>> =
        serde_json::from_value(value["v"].clone()).map_err(|e| format!("optimizer `v`: {e}"))?;
    let shape = |x: &Vec<Vec<f32>>| x.iter().map(Vec::len).collect::<Vec<_>>();
    if shape(&m) != shape(&adam.m) || shape(&v) != shape(&adam.v) {
        return Err("optimizer moments do not match the network's shape".to_string());
    }
    adam.t = t;
    adam.m = m;
    adam.v = v;
    Ok(())
}

const BASE64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 (RFC 4648, with `=` padding): large weight arrays as compact text.
pub fn base64_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(BASE64[((n >> (18 - 6 * i)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// The bytes of [`base64_encode`]'s text; refuses any other character or length.
pub fn base64_decode(text: &str) -> Result<Vec<u8>, String> {
    let text = text.as_bytes();
    if !text.len().is_multiple_of(4) {
        return Err(format!(
            "base64 text of {} characters is not a multiple of 4",
            text.len()
        ));
    }
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    for (q, quad) in text.chunks_exact(4).enumerate() {
        let pad = quad.iter().rev().take_while(|&&c| c == b'=').count();
        if pad > 2 || (pad > 0 && q + 1 != text.len() / 4) {
            return Err("base64 padding `=` is only allowed at the end".to_string());
        }
        let mut n = 0u32;
        for &c in &quad[..4 - pad] {
            let v = BASE64
                .iter()
                .position(|&x| x == c)
                .ok_or_else(|| format!("`{}` is not a base64 character", c as char))?;
            n = (n << 6) | v as u32;
        }
        n <<= 6 * pad as u32;
        out.extend_from_slice(&[(n >> 16) as u8, (n >> 8) as u8, n as u8][..3 - pad]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::seeding;

    #[test]
    fn mlp_round_trips() {
        let net = Mlp::<f32>::new(&[3, 5, 2], Activation::Tanh, &mut seeding::stream(1, "init"));
        let text = serde_json::to_string(&mlp_to_json(&net)).unwrap();
        let back = mlp_from_json(&serde_json::from_str(&text).unwrap()).unwrap();
        assert_eq!(back.flat_params(), net.flat_params());
        assert_eq!(back.activation, Activation::Tanh);
    }

    #[test]
    fn base64_round_trips_and_matches_rfc_4648() {
        assert_eq!(base64_encode(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64_encode(b"fo"), "Zm8=");
        assert_eq!(base64_encode(b"f"), "Zg==");
        for n in 0..10u8 {
            let bytes: Vec<u8> = (0..n).map(|i| i.wrapping_mul(97)).collect();
            assert_eq!(base64_decode(&base64_encode(&bytes)).unwrap(), bytes);
        }
        assert!(base64_decode("Zm9v!A==").is_err());
        assert!(base64_decode("Zg==Zm9v").is_err());
    }
}
