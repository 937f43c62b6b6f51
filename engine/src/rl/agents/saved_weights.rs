//! A save file's network weights, checked before they are used (issue 17, fault 23). A NaN
//! or infinite weight makes every output it touches NaN (or infinite), so such a file is
//! refused. A weight past [`ABSURD_WEIGHT`] in magnitude is one no training here produces,
//! so the file loads with a warning naming the network, the layer and the value.

use serde_json::Value;

/// The largest weight magnitude taken as trained: 1e6. Observations are scaled to about unit
/// size and the returns of these environments are at most a few hundred, so a trained
/// network's weights stay near 1 (under 0.7 in every save of `tests/fixtures/saves`); at 1e6
/// an f32 weight's spacing is 0.0625, so Adam steps of a learning rate below that no longer
/// move it. Such a weight comes from an edited file or a run that diverged.
pub const ABSURD_WEIGHT: f32 = 1e6;

/// Refuses a save holding a weight that is NaN or infinite, naming where it is.
pub fn refuse_unusable(save: &Value) -> Result<(), String> {
    match odd_weights(save).into_iter().find(|w| !w.value.is_finite()) {
        Some(w) => Err(format!(
            "the saved {} has a weight of {} in {}: a network with it computes NaN, so the file cannot be used",
            w.network, w.value, w.layer
        )),
        None => Ok(()),
    }
}

/// A warning for each layer holding a weight past [`ABSURD_WEIGHT`] (finite ones: others
/// are refused by [`refuse_unusable`]).
pub fn warnings(save: &Value) -> Vec<String> {
    odd_weights(save)
        .into_iter()
        .filter(|w| w.value.is_finite())
        .map(|w| {
            format!(
                "the saved {} has a weight of {:e} in {}, past the {ABSURD_WEIGHT:e} no training here reaches (was the file edited, or did the run diverge?); it is used as it is",
                w.network, w.value, w.layer
            )
        })
        .collect()
}

/// A layer's most extreme weight, when it is not finite or past the bound.
struct OddWeight {
    /// The network's field in the file, e.g. `networks.actor`.
    network: String,
    /// e.g. `layer 2 (64 → 2)`.
    layer: String,
    value: f32,
}

/// Every network in the file (an object with `sizes` and its weights), layer by layer.
fn odd_weights(save: &Value) -> Vec<OddWeight> {
    let mut found = Vec::new();
    visit(save, "", &mut found);
    found
}

fn visit(value: &Value, place: &str, found: &mut Vec<OddWeight>) {
    let Value::Object(fields) = value else {
        return;
    };
    if let Some(sizes) = fields
        .get("sizes")
        .and_then(|s| serde_json::from_value::<Vec<usize>>(s.clone()).ok())
        && let Some(params) = weights(value)
    {
        let network = format!("network `{place}`");
        found.extend(layers(&sizes, &params).into_iter().filter_map(|(layer, values)| {
            let value = most_extreme(values)?;
            Some(OddWeight {
                network: network.clone(),
                layer,
                value,
            })
        }));
        return;
    }
    for (key, inner) in fields {
        let inner_place = if place.is_empty() {
            key.clone()
        } else {
            format!("{place}.{key}")
        };
        visit(inner, &inner_place, found);
    }
}

/// A network's weights as the loaders read them: JSON numbers as f32 (one past f32's range
/// becomes infinite, as it would when loaded), or a convolutional network's encoded bytes.
fn weights(net: &Value) -> Option<Vec<f32>> {
    if let Some(params) = net["params"].as_array() {
        return Some(
            params
                .iter()
                .map(|p| p.as_f64().unwrap_or(f64::NAN) as f32)
                .collect(),
        );
    }
    super::dqn_net::conv_params(net, "network").ok()
}

/// The weights split by layer: the dense layers `sizes` names are the last ones (a
/// convolutional network's `sizes` start at its convolution's output, and the weights
/// before the dense layers' are the convolution's). Each layer holds its weights, then its
/// biases.
fn layers<'a>(sizes: &[usize], params: &'a [f32]) -> Vec<(String, &'a [f32])> {
    // Sizes that do not fit the weights (an edited file, refused by the loader after this
    // check): the weights as one.
    let lengths: Option<Vec<usize>> = sizes
        .windows(2)
        .map(|w| w[0].checked_add(1).and_then(|n| n.checked_mul(w[1])))
        .collect();
    let dense = lengths
        .as_ref()
        .and_then(|l| l.iter().try_fold(0usize, |total, &n| total.checked_add(n)));
    let (Some(lengths), Some(conv)) = (lengths, dense.and_then(|d| params.len().checked_sub(d))) else {
        return vec![("its weights".to_string(), params)];
    };
    let mut out = Vec::new();
    if conv > 0 {
        out.push(("the convolution".to_string(), &params[..conv]));
    }
    let mut start = conv;
    for (i, (len, w)) in lengths.iter().zip(sizes.windows(2)).enumerate() {
        out.push((
            format!("layer {} ({} → {})", i + 1, w[0], w[1]),
            &params[start..start + len],
        ));
        start += len;
    }
    out
}

/// The value to report: a NaN or infinity first, else the largest magnitude past the bound.
fn most_extreme(values: &[f32]) -> Option<f32> {
    if let Some(&bad) = values.iter().find(|v| !v.is_finite()) {
        return Some(bad);
    }
    values
        .iter()
        .copied()
        .filter(|v| v.abs() > ABSURD_WEIGHT)
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::nn::persist::base64_encode;

    /// A NaN can only come from encoded f32 bytes (JSON has no NaN): a convolutional
    /// network's, named by its part.
    #[test]
    fn a_nan_in_encoded_weights_is_refused_and_named() {
        let mut params = [0.1f32; 7 + (3 + 1) * 2];
        params[2] = f32::NAN;
        let bytes: Vec<u8> = params.iter().flat_map(|x| x.to_le_bytes()).collect();
        let save =
            serde_json::json!({"q": {"conv": {}, "sizes": [3, 2], "params_f32": base64_encode(&bytes)}});
        let why = refuse_unusable(&save).unwrap_err();
        assert!(
            why.contains("network `q`") && why.contains("NaN in the convolution"),
            "{why}"
        );
        params[2] = 0.1;
        params[7 + 5] = -4e8;
        let bytes: Vec<u8> = params.iter().flat_map(|x| x.to_le_bytes()).collect();
        let save =
            serde_json::json!({"q": {"conv": {}, "sizes": [3, 2], "params_f32": base64_encode(&bytes)}});
        assert!(refuse_unusable(&save).is_ok());
        let warned = warnings(&save);
        assert_eq!(warned.len(), 1, "{warned:?}");
        assert!(warned[0].contains("-4e8 in layer 1 (3 → 2)"), "{}", warned[0]);
    }
}
