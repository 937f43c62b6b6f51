//! The Q-network of a DQN agent, chosen by the kind of observation: a multi-layer
//! perceptron on a vector (CartPole's four numbers), and on an image (a MinAtar board) the
//! network of MinAtar's DQN baseline (Young & Tian, 2019, `examples/dqn.py`): one
//! convolution of 16 filters of 3×3 with ReLU, flattened, then the hidden layers (128) with
//! ReLU and one output per action. Mnih et al. (2015) read the pixels of Atari the same way,
//! with more and larger convolutions.
//!
//! Saved as JSON like every network; a convolutional network's weights are many (132,179
//! on Breakout), so they are stored as base64 bytes rather than decimal numbers: exact
//! little-endian f32 in an ordinary save, or bfloat16 (the top 16 bits of each f32, rounded)
//! in a [`player_file`], which halves it again.

use crate::rl::agents::FilterMaps;
use crate::rl::agents::common::{layer_sizes, saved_mlp};
use crate::rl::nn::conv::{ConvNet, ConvWorkspace};
use crate::rl::nn::persist::{base64_decode, base64_encode, mlp_to_json};
use crate::rl::nn::{Activation, Mlp, Params, Workspace};
use crate::rl::seeding::Rng;
use nalgebra::DMatrix;
use serde_json::{Value, json};

/// MinAtar's convolution: 16 filters ...
pub const CONV_FILTERS: usize = 16;
/// ... of 3×3 cells (valid padding, stride 1: a 10×10 board gives 8×8 positions).
pub const CONV_KERNEL: usize = 3;

/// A Q-network: observation in, one Q-value per action out.
#[derive(Clone, Debug, PartialEq)]
pub enum QNet {
    Mlp(Mlp<f32>),
    Conv(ConvNet<f32>),
}

/// The buffers of a [`QNet`]'s passes for one batch size.
#[derive(Clone, Debug)]
pub enum QWorkspace {
    Mlp(Workspace<f32>),
    Conv(ConvWorkspace<f32>),
}

impl QWorkspace {
    pub fn batch(&self) -> usize {
        match self {
            Self::Mlp(ws) => ws.batch(),
            Self::Conv(ws) => ws.batch(),
        }
    }

    /// `inputs × batch`, filled by the caller (one encoded observation per column).
    pub fn input_mut(&mut self) -> &mut DMatrix<f32> {
        match self {
            Self::Mlp(ws) => ws.input_mut(),
            Self::Conv(ws) => &mut ws.input,
        }
    }

    pub fn input(&self) -> &DMatrix<f32> {
        match self {
            Self::Mlp(ws) => ws.input(),
            Self::Conv(ws) => &ws.input,
        }
    }

    /// The Q-values of the last forward pass (`actions × batch`).
    pub fn output(&self) -> &DMatrix<f32> {
        match self {
            Self::Mlp(ws) => ws.output(),
            Self::Conv(ws) => ws.output(),
        }
    }

    /// ∂loss/∂output, set before `backward`.
    pub fn grad_output_mut(&mut self) -> &mut DMatrix<f32> {
        match self {
            Self::Mlp(ws) => &mut ws.grad_output,
            Self::Conv(ws) => &mut ws.grad_output,
        }
    }

    /// The convolution's feature maps after ReLU of the last forward pass (one column per
    /// sample, `(row · out_w + col) · filters + filter`); `None` for an MLP.
    pub fn feature_maps(&self) -> Option<&DMatrix<f32>> {
        match self {
            Self::Mlp(_) => None,
            Self::Conv(ws) => Some(ws.feature_maps()),
        }
    }
}

impl QNet {
    /// The network for observations of `input_dim` numbers (an image of `image` when
    /// given), `hidden` layer sizes and `n_actions` outputs. `activation` is the MLP's; the
    /// convolutional network uses ReLU throughout, as MinAtar's.
    pub fn new(
        input_dim: usize,
        image: Option<(usize, usize, usize)>,
        hidden: &[usize],
        activation: Activation,
        n_actions: usize,
        rng: &mut Rng,
    ) -> Self {
        match image {
            Some(shape) => Self::Conv(ConvNet::new(
                shape,
                CONV_FILTERS,
                CONV_KERNEL,
                hidden,
                n_actions,
                rng,
            )),
            None => Self::Mlp(Mlp::new(
                &layer_sizes(input_dim, hidden, n_actions),
                activation,
                rng,
            )),
        }
    }

    pub fn workspace(&self, batch: usize) -> QWorkspace {
        match self {
            Self::Mlp(net) => QWorkspace::Mlp(net.workspace(batch)),
            Self::Conv(net) => QWorkspace::Conv(net.workspace(batch)),
        }
    }

    /// The forward pass of `ws`'s input. Panics when `ws` was made by the other kind.
    pub fn forward(&self, ws: &mut QWorkspace) {
        match (self, ws) {
            (Self::Mlp(net), QWorkspace::Mlp(ws)) => net.forward(ws),
            (Self::Conv(net), QWorkspace::Conv(ws)) => net.forward(ws),
            _ => panic!("a Q-network's workspace was made by another kind of network"),
        }
    }

    /// The backward pass of the last `forward`, from `ws`'s `grad_output`.
    pub fn backward(&mut self, ws: &mut QWorkspace) {
        match (self, ws) {
            (Self::Mlp(net), QWorkspace::Mlp(ws)) => net.backward(ws),
            (Self::Conv(net), QWorkspace::Conv(ws)) => net.backward(ws),
            _ => panic!("a Q-network's workspace was made by another kind of network"),
        }
    }

    pub fn as_params(&self) -> &dyn Params<f32> {
        match self {
            Self::Mlp(net) => net,
            Self::Conv(net) => net,
        }
    }

    /// The parameters and gradients, for an optimizer.
    pub fn params_mut(&mut self) -> &mut dyn Params<f32> {
        match self {
            Self::Mlp(net) => net,
            Self::Conv(net) => net,
        }
    }

    /// The layer sizes: an MLP's, or a convolutional network's input, flattened
    /// convolution output, hidden layers and outputs.
    pub fn sizes(&self) -> Vec<usize> {
        match self {
            Self::Mlp(net) => net.sizes(),
            Self::Conv(net) => {
                let mut sizes = vec![net.conv.in_len(), net.conv.out_len()];
                sizes.extend(net.head.iter().map(|l| l.fan_out()));
                sizes
            }
        }
    }

    /// The convolution's feature maps of the first sample of `ws`'s last forward pass,
    /// filter by filter; `None` for an MLP.
    pub fn filter_maps(&self, ws: &QWorkspace) -> Option<FilterMaps> {
        let conv = &self.conv()?.conv;
        let (rows, cols) = conv.out_size();
        let filters = conv.filters();
        // The workspace holds them position by position, `(row · cols + col) · filters + filter`.
        let sample = ws.feature_maps()?.column(0);
        let values = (0..filters)
            .flat_map(|f| sample.iter().skip(f).step_by(filters).copied())
            .collect();
        Some(FilterMaps {
            filters,
            rows,
            cols,
            values,
        })
    }

    /// The convolutional network, if this is one.
    pub fn conv(&self) -> Option<&ConvNet<f32>> {
        match self {
            Self::Mlp(_) => None,
            Self::Conv(net) => Some(net),
        }
    }

    fn flat_params(&self) -> Vec<f32> {
        match self {
            Self::Mlp(net) => net.flat_params(),
            Self::Conv(net) => net.flat_params(),
        }
    }

    pub fn is_finite(&self) -> bool {
        match self {
            Self::Mlp(net) => net.is_finite(),
            Self::Conv(net) => net.flat_params().iter().all(|x| x.is_finite()),
        }
    }

    /// `θ ← τ·θ_other + (1−τ)·θ` (`τ = 1`: a copy), for the target network. `other` has
    /// the same shape.
    pub fn blend_params_from(&mut self, other: &QNet, tau: f32) {
        if let (Self::Mlp(mine), Self::Mlp(theirs)) = (&mut *self, other) {
            if tau >= 1.0 {
                mine.copy_params_from(theirs);
            } else {
                mine.blend_params_from(theirs, tau);
            }
            return;
        }
        let theirs = other.flat_params();
        let mut at = 0;
        self.params_mut().visit_params(&mut |_, p, _| {
            for (a, &b) in p.iter_mut().zip(&theirs[at..]) {
                *a = if tau >= 1.0 { b } else { tau * b + (1.0 - tau) * *a };
            }
            at += p.len();
        });
    }

    /// The network as JSON: an MLP as every agent saves one, a convolutional network with
    /// its shape and its weights as exact f32 bytes.
    pub fn to_json(&self) -> Value {
        match self {
            Self::Mlp(net) => mlp_to_json(net),
            Self::Conv(net) => conv_json(net, "params_f32", base64_encode(&f32_bytes(&net.flat_params()))),
        }
    }

    /// A network saved by [`QNet::to_json`] or rounded by [`player_file`], which must have the
    /// shape of `like` (the network this environment and the settings build).
    pub fn from_json(json: &Value, like: &QNet, what: &str) -> Result<QNet, String> {
        match like {
            Self::Mlp(like) => {
                if !json["conv"].is_null() {
                    return Err(format!(
                        "the saved {what} is convolutional, but this environment's observations are not images"
                    ));
                }
                Ok(Self::Mlp(saved_mlp(json, like, what)?))
            }
            Self::Conv(like) => {
                let mut net = like.clone();
                let shape = conv_shape(like);
                if json["conv"] != shape["conv"] || json["sizes"] != shape["sizes"] {
                    return Err(format!(
                        "the saved {what} has the shape {}, but this environment and `hidden` need {}",
                        json!({"conv": json["conv"], "sizes": json["sizes"]}),
                        shape
                    ));
                }
                net.set_flat_params(&conv_params(json, what)?)?;
                Ok(Self::Conv(net))
            }
        }
    }
}

/// A DQN save file of a convolutional network made into a player file: only the online
/// network, its weights rounded to bfloat16 (the target network, the optimizer's moments and
/// any replay buffer dropped). About a quarter of the save; it loads, acts and evaluates
/// (with the rounded weights), and a player that trains on starts a fresh optimizer. Its
/// `run` names the environment it was trained on and marks it a player (`"player": true`),
/// so `run --load` finds the environment and says what the file is.
pub fn player_file(save: &Value, env_id: &str, env_args: &[(String, String)]) -> Result<Value, String> {
    let q = &save["q"];
    if q["conv"].is_null() {
        return Err("a player file is made from a DQN save of a convolutional network".to_string());
    }
    let params = conv_params(q, "network")?;
    let bytes: Vec<u8> = params.iter().flat_map(|&x| bf16_bits(x).to_le_bytes()).collect();
    let mut player = save.clone();
    let object = player.as_object_mut().ok_or("a save file is a JSON object")?;
    for dropped in ["q_target", "optimizer", "replay"] {
        object.remove(dropped);
    }
    let mut net = q.clone();
    let fields = net.as_object_mut().ok_or("the saved network is a JSON object")?;
    fields.remove("params_f32");
    fields.insert("params_bf16".to_string(), json!(base64_encode(&bytes)));
    object.insert("q".to_string(), net);
    let env_args: Vec<[&str; 2]> = env_args.iter().map(|(k, v)| [k.as_str(), v.as_str()]).collect();
    object.insert(
        "run".to_string(),
        json!({"env": env_id, "env_args": env_args, "player": true}),
    );
    Ok(player)
}

/// The shape of a convolutional network as its JSON states it.
fn conv_shape(net: &ConvNet<f32>) -> Value {
    let c = &net.conv;
    let mut sizes = vec![c.out_len()];
    sizes.extend(net.head.iter().map(|l| l.fan_out()));
    json!({
        "conv": {"image": [c.height, c.width, c.in_channels], "filters": c.filters(), "kernel": c.kernel},
        "sizes": sizes,
    })
}

fn conv_json(net: &ConvNet<f32>, key: &str, params: String) -> Value {
    let mut json = conv_shape(net);
    json[key] = json!(params);
    json
}

/// How a saved convolutional network's weights may be encoded: the key, the bytes of one
/// weight, and how they become an f32 (exact little-endian f32, or bfloat16's top 16 bits).
type Encoding = (&'static str, usize, fn(&[u8]) -> f32);
const ENCODINGS: [Encoding; 2] = [
    ("params_f32", 4, |b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
    ("params_bf16", 2, |b| {
        f32::from_bits(u32::from(u16::from_le_bytes([b[0], b[1]])) << 16)
    }),
];

/// The weights of a saved convolutional network, from whichever encoding it holds.
pub(super) fn conv_params(json: &Value, what: &str) -> Result<Vec<f32>, String> {
    for (key, width, decode) in ENCODINGS {
        let Some(text) = json[key].as_str() else {
            continue;
        };
        let bytes = base64_decode(text).map_err(|e| format!("the saved {what}'s `{key}`: {e}"))?;
        if !bytes.len().is_multiple_of(width) {
            return Err(format!(
                "the saved {what}'s `{key}` is not a whole number of {width}-byte weights"
            ));
        }
        return Ok(bytes.chunks_exact(width).map(decode).collect());
    }
    Err(format!(
        "the saved {what} has neither `params_f32` nor `params_bf16`"
    ))
}

fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// `x` rounded to the nearest bfloat16 (ties to even), as its 16 bits.
fn bf16_bits(x: f32) -> u16 {
    let bits = x.to_bits();
    let round = 0x7fff + ((bits >> 16) & 1);
    (bits.wrapping_add(round) >> 16) as u16
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::seeding;

    fn board_net() -> QNet {
        QNet::new(
            400,
            Some((10, 10, 4)),
            &[128],
            Activation::Relu,
            3,
            &mut seeding::stream(3, "init"),
        )
    }

    #[test]
    fn conv_network_round_trips_exactly() {
        let net = board_net();
        let back = QNet::from_json(&net.to_json(), &board_net(), "network").unwrap();
        assert_eq!(back, net);
    }

    #[test]
    fn a_player_file_keeps_three_significant_digits() {
        let net = board_net();
        let save = json!({"q": net.to_json(), "q_target": net.to_json()});
        let player = player_file(&save, "MinAtar/Breakout-v1", &[]).unwrap();
        assert!(player["q_target"].is_null());
        assert_eq!(
            player["run"],
            json!({"env": "MinAtar/Breakout-v1", "env_args": [], "player": true})
        );
        let back = QNet::from_json(&player["q"], &board_net(), "network").unwrap();
        for (a, b) in net.flat_params().iter().zip(back.flat_params()) {
            assert!((a - b).abs() <= a.abs() / 256.0, "{a} became {b}");
        }
    }

    #[test]
    fn a_conv_save_is_refused_for_a_vector_env() {
        let mlp = QNet::new(
            4,
            None,
            &[8],
            Activation::Relu,
            2,
            &mut seeding::stream(0, "init"),
        );
        let err = QNet::from_json(&board_net().to_json(), &mlp, "network").unwrap_err();
        assert!(err.contains("convolutional"), "{err}");
    }
}
