//! Blackjack, as Gymnasium 1.x's `Blackjack-v1` (Sutton & Barto 2nd ed., Example 5.1).
//!
//! ## Description
//! The dealer has one card face up and one face down; the player has two face-up cards. All
//! cards come from an infinite deck (drawn with replacement): an ace is 1, 2–10 their
//! number, jack, queen and king 10 (so a 10 comes up 4 times in 13). The player hits (takes
//! a card) until they stick or go over 21 (bust, an immediate loss). Then the dealer shows
//! the hidden card and draws until their sum is 17 or more (they stand on a soft 17). A
//! dealer bust is a win; otherwise the sum closer to 21 wins. An ace counts 11 ("usable")
//! unless that would bust the hand.
//!
//! ## Actions
//! `Discrete(2)`: 0 Stick, 1 Hit (Gymnasium's order).
//!
//! ## Observations
//! Gymnasium's tuple `(player sum, dealer's showing card 1–10, usable ace 0/1)`, in
//! `Discrete(32) × Discrete(11) × Discrete(2)`, numbered as one index so that tabular agents
//! read it: `index = (sum · 11 + dealer) · 2 + usable` ([`encode`], [`decode`]); 704 states,
//! most never seen. `env` commands and `--state` also take the tuple, written `sum,dealer,ace`.
//!
//! ## Rewards
//! Win +1, lose −1, draw 0. With `natural=true` a win holding a natural (an ace and a 10 as
//! the first two cards) pays +1.5. With `sab=true` (Sutton & Barto's rules; `natural` is then
//! ignored) a natural wins +1 unless the dealer also has one (then the usual comparison).
//!
//! ## Starting state
//! Two cards to the dealer, then two to the player (Gymnasium's order): player sums 4–21.
//! With `exploring_starts=true` (not in Gymnasium: Sutton & Barto's Example 5.3) the episode
//! starts instead in one of the 200 states player sum 12–21 × dealer 1–10 × usable ace or
//! not, each equally likely; the player's hand is the fewest cards with that sum ([`hand_with`]).
//!
//! ## Episode end
//! Terminated when the player sticks or busts. No time limit.
//!
//! ## Arguments
//! `natural` (default false), `sab` (default true: Gymnasium's `BlackjackEnv` class defaults
//! to `sab=False`, but its registration of `Blackjack-v1` passes `sab=True`, so
//! `gym.make("Blackjack-v1")` plays the book's rules, and so does this registry),
//! `exploring_starts` (default false), `max_episode_steps`.
//!
//! ## Transition table
//! With `sab=false` and `natural=false` the observation is Markov (the hidden card is independent
//! of it), so [`model`] writes the game as `P[s][a]`: a hit's ten card values, a stick's win,
//! draw and loss with the dealer's exact odds from its showing card ([`dealer_outcomes`]).
//! Steps are still played with cards, as in Gymnasium; the table is for planning (the exact
//! values of a policy, the optimal policy). `natural` and `sab` make the reward depend on
//! the first two cards, which the observation does not show: those variants have no table.

use super::args::Args;
use crate::rl::env::{BlackjackFrame, Env, EnvError, Frame, Obs, ObservationSpace, Step};
use crate::rl::seeding::Rng;
use crate::rl::tabular::{TabularModel, Transition};
use rand::{RngExt, SeedableRng};
use std::sync::{Arc, OnceLock};

pub const ACTION_NAMES: &[&str] = &["Stick", "Hit"];
pub const STICK: usize = 0;
pub const HIT: usize = 1;

/// The card values of one suit: ace, 2–10, jack, queen, king.
const DECK: [u8; 13] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 10, 10, 10];
/// The chance of drawing card value `c` (1–10) from the infinite deck.
pub fn card_probability(c: u8) -> f64 {
    if c == 10 { 4.0 / 13.0 } else { 1.0 / 13.0 }
}

/// Gymnasium's observation space sizes: sums 0–31, dealer cards 0–10, usable ace 0–1.
pub const SUMS: usize = 32;
pub const DEALER_CARDS: usize = 11;
pub const N_STATES: usize = SUMS * DEALER_CARDS * 2;

/// The index of an observation tuple.
pub fn encode(sum: usize, dealer: usize, usable_ace: bool) -> usize {
    (sum * DEALER_CARDS + dealer) * 2 + usize::from(usable_ace)
}

/// The tuple `(player sum, dealer card, usable ace)` of an index.
pub fn decode(index: usize) -> (usize, usize, bool) {
    (index / 2 / DEALER_CARDS, index / 2 % DEALER_CARDS, index % 2 == 1)
}

/// Gymnasium's `usable_ace`: an ace that can count 11 without busting.
pub fn usable_ace(hand: &[u8]) -> bool {
    let raw: u32 = hand.iter().map(|&c| u32::from(c)).sum();
    hand.contains(&1) && raw + 10 <= 21
}

/// Gymnasium's `sum_hand`: the total with a usable ace counted 11.
pub fn sum_hand(hand: &[u8]) -> u32 {
    let raw: u32 = hand.iter().map(|&c| u32::from(c)).sum();
    if usable_ace(hand) { raw + 10 } else { raw }
}

fn is_bust(hand: &[u8]) -> bool {
    sum_hand(hand) > 21
}

/// Gymnasium's `score`: the total, 0 when bust.
fn score(hand: &[u8]) -> u32 {
    if is_bust(hand) { 0 } else { sum_hand(hand) }
}

/// An ace and a 10 as the only two cards.
pub fn is_natural(hand: &[u8]) -> bool {
    hand.len() == 2 && hand.contains(&1) && hand.contains(&10)
}

/// Whether a state can be played from: a hard sum 4–21 or a soft one 12–21, dealer 1–10.
pub fn is_playable(sum: usize, dealer: usize, usable_ace: bool) -> bool {
    let sums = if usable_ace { 12..=21 } else { 4..=21 };
    sums.contains(&sum) && (1..=10).contains(&dealer)
}

/// The fewest cards with this sum (and a usable ace or not), for [`Blackjack::set_state`] and
/// exploring starts: `A x` for a soft sum (so a soft 21 is a natural), `10 x` (or two small
/// cards) for a hard one.
pub fn hand_with(sum: usize, usable_ace: bool) -> Vec<u8> {
    let sum = sum as u8;
    if usable_ace {
        vec![1, sum - 11]
    } else if sum <= 11 {
        vec![sum - 2, 2]
    } else if sum <= 20 {
        vec![10, sum - 10]
    } else {
        vec![10, 9, sum - 19]
    }
}

/// Which rules pay.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Rules {
    pub natural: bool,
    pub sab: bool,
    pub exploring_starts: bool,
}

/// Blackjack-v1; see the module documentation.
#[derive(Clone, Debug)]
pub struct Blackjack {
    rules: Rules,
    player: Vec<u8>,
    dealer: Vec<u8>,
    /// The dealer's hand has been played out (the player stuck).
    revealed: bool,
    last_action: Option<usize>,
    last_reward: Option<f64>,
    rng: Rng,
    model: Option<Arc<TabularModel>>,
}

impl Blackjack {
    pub fn new(rules: Rules) -> Self {
        // Only the default rules are Markov in the observation (module documentation).
        let model = (!rules.natural && !rules.sab).then(|| Arc::clone(model()));
        let mut env = Self {
            rules,
            player: Vec::new(),
            dealer: Vec::new(),
            revealed: false,
            last_action: None,
            last_reward: None,
            rng: Rng::seed_from_u64(super::tabular_env::DEFAULT_SEED),
            model,
        };
        env.reset(None);
        env
    }

    pub fn from_args(args: &Args) -> Result<Self, EnvError> {
        Ok(Self::new(Rules {
            natural: args.bool("natural")?,
            sab: args.bool("sab")?,
            exploring_starts: args.bool("exploring_starts")?,
        }))
    }

    pub fn rules(&self) -> Rules {
        self.rules
    }

    pub fn player(&self) -> &[u8] {
        &self.player
    }

    pub fn dealer(&self) -> &[u8] {
        &self.dealer
    }

    fn draw_card(&mut self) -> u8 {
        DECK[self.rng.random_range(0..DECK.len())]
    }

    fn observation(&self) -> Obs {
        Obs::Discrete(encode(
            sum_hand(&self.player) as usize,
            usize::from(self.dealer[0]),
            usable_ace(&self.player),
        ))
    }

    /// Gymnasium's stick: the dealer draws to 17 or more, then the scores are compared.
    fn play_out(&mut self) -> f64 {
        while sum_hand(&self.dealer) < 17 {
            let card = self.draw_card();
            self.dealer.push(card);
        }
        self.revealed = true;
        let (player, dealer) = (score(&self.player), score(&self.dealer));
        let reward = f64::from(u8::from(player > dealer)) - f64::from(u8::from(player < dealer));
        if self.rules.sab && is_natural(&self.player) && !is_natural(&self.dealer) {
            1.0
        } else if !self.rules.sab && self.rules.natural && is_natural(&self.player) && reward == 1.0 {
            1.5
        } else {
            reward
        }
    }

    fn frame_data(&self) -> BlackjackFrame {
        BlackjackFrame {
            player: self.player.clone(),
            player_sum: sum_hand(&self.player),
            usable_ace: usable_ace(&self.player),
            dealer: if self.revealed {
                self.dealer.clone()
            } else {
                vec![self.dealer[0]]
            },
            dealer_sum: self.revealed.then(|| sum_hand(&self.dealer)),
            last_action: self.last_action,
            last_reward: self.last_reward,
        }
    }
}

impl Env for Blackjack {
    fn id(&self) -> &str {
        "Blackjack-v1"
    }

    fn reset(&mut self, seed: Option<u64>) -> Obs {
        super::common::reseed(&mut self.rng, seed);
        self.dealer = vec![self.draw_card(), self.draw_card()];
        if self.rules.exploring_starts {
            let sum = self.rng.random_range(12..=21);
            let usable = self.rng.random_bool(0.5);
            self.dealer[0] = self.rng.random_range(1..=10);
            self.player = hand_with(sum, usable);
        } else {
            self.player = vec![self.draw_card(), self.draw_card()];
        }
        self.revealed = false;
        self.last_action = None;
        self.last_reward = None;
        self.observation()
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= ACTION_NAMES.len() {
            return Err(super::common::refuse_action(self, action));
        }
        let (reward, terminated) = if action == HIT {
            let card = self.draw_card();
            self.player.push(card);
            if is_bust(&self.player) {
                (-1.0, true)
            } else {
                (0.0, false)
            }
        } else {
            (self.play_out(), true)
        };
        self.last_action = Some(action);
        self.last_reward = Some(reward);
        Ok(Step {
            obs: self.observation(),
            reward,
            terminated,
            truncated: false,
        })
    }

    fn action_names(&self) -> &'static [&'static str] {
        ACTION_NAMES
    }

    fn observation_space(&self) -> ObservationSpace {
        ObservationSpace::Discrete(N_STATES)
    }

    fn state(&self) -> Obs {
        self.observation()
    }

    /// Deals the player the fewest cards with the state's sum ([`hand_with`]), shows the
    /// state's dealer card and draws the hidden one afresh.
    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        let index = state.as_discrete().unwrap_or(N_STATES);
        let (sum, dealer, usable) = decode(index);
        if index >= N_STATES || !is_playable(sum, dealer, usable) {
            return Err(bad_state(&format!("{state:?}")));
        }
        self.player = hand_with(sum, usable);
        let hidden = self.draw_card();
        self.dealer = vec![dealer as u8, hidden];
        self.revealed = false;
        self.last_action = None;
        self.last_reward = None;
        Ok(())
    }

    fn rng(&self) -> Option<&Rng> {
        Some(&self.rng)
    }

    fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }

    fn set_last_action(&mut self, action: Option<usize>) {
        self.last_action = action.filter(|a| *a < ACTION_NAMES.len());
    }

    /// `sum,dealer,ace` (`13,10,0`), or the index.
    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        let index = match parts[..] {
            [one] => one.parse::<usize>().ok(),
            [sum, dealer, ace] => match (sum.parse::<usize>(), dealer.parse::<usize>(), ace) {
                (Ok(s), Ok(d), "0" | "1") if s < SUMS && d < DEALER_CARDS => Some(encode(s, d, ace == "1")),
                _ => None,
            },
            _ => None,
        };
        match index {
            Some(i) if i < N_STATES && is_playable(decode(i).0, decode(i).1, decode(i).2) => {
                Ok(Obs::Discrete(i))
            }
            _ => Err(bad_state(text)),
        }
    }

    fn frame(&self) -> Frame {
        Frame::Blackjack(self.frame_data())
    }

    fn ansi(&self) -> String {
        ansi(&self.frame_data())
    }

    fn tabular(&self) -> Option<&TabularModel> {
        self.model.as_deref()
    }
}

fn bad_state(state: &str) -> EnvError {
    EnvError::BadState {
        env: "Blackjack-v1".to_string(),
        state: state.to_string(),
        expected: "`sum,dealer,ace` with a hard sum 4-21 or a soft one 12-21, dealer 1-10, ace 0 or 1 (e.g. 13,10,0), or its index (sum·11 + dealer)·2 + ace".to_string(),
    }
}

/// A card as the table shows it: `A` or its value.
pub fn card_name(c: u8) -> String {
    if c == 1 { "A".to_string() } else { c.to_string() }
}

/// The text rendering (Gymnasium draws Blackjack only as pixels): the last action, the
/// dealer's cards (one hidden until the player sticks), the player's cards and sum.
pub fn ansi(f: &BlackjackFrame) -> String {
    let mut out = super::common::last_action_line(ACTION_NAMES, f.last_action);
    let cards = |hand: &[u8]| hand.iter().map(|&c| card_name(c)).collect::<Vec<_>>().join(" ");
    match f.dealer_sum {
        Some(sum) => out.push_str(&format!("dealer: {} = {sum}{}\n", cards(&f.dealer), bust(sum))),
        None => out.push_str(&format!("dealer: {} ?\n", cards(&f.dealer))),
    }
    let soft = if f.usable_ace { " (usable ace)" } else { "" };
    out.push_str(&format!(
        "player: {} = {}{soft}{}\n",
        cards(&f.player),
        f.player_sum,
        bust(f.player_sum)
    ));
    if let Some(r) = f
        .last_reward
        .filter(|_| f.dealer_sum.is_some() || f.player_sum > 21)
    {
        let verdict = match r {
            r if r > 0.0 => "win",
            r if r < 0.0 => "loss",
            _ => "draw",
        };
        let sign = if r > 0.0 { "+" } else { "" };
        out.push_str(&format!("{verdict}: {sign}{r}\n"));
    }
    out
}

fn bust(sum: u32) -> &'static str {
    if sum > 21 { " bust" } else { "" }
}

/// The dealer's final total from a showing card, by the infinite deck's odds: the chances
/// of 17, 18, 19, 20, 21 and bust (index 5).
pub fn dealer_outcomes(showing: u8) -> [f64; 6] {
    // raw: cards counted with aces as 1; a usable ace adds 10.
    fn play(raw: u32, ace: bool) -> [f64; 6] {
        let total = if ace && raw + 10 <= 21 { raw + 10 } else { raw };
        let mut out = [0.0; 6];
        if total > 21 {
            out[5] = 1.0;
        } else if total >= 17 {
            out[(total - 17) as usize] = 1.0;
        } else {
            for c in 1..=10u8 {
                let next = play(raw + u32::from(c), ace || c == 1);
                for (o, n) in out.iter_mut().zip(next) {
                    *o += card_probability(c) * n;
                }
            }
        }
        out
    }
    play(u32::from(showing), showing == 1)
}

/// The chances of a stick winning, drawing and losing with `sum` against `showing`.
pub fn stick_odds(sum: usize, showing: u8) -> (f64, f64, f64) {
    let d = dealer_outcomes(showing);
    let (mut win, mut draw, mut lose) = (d[5], 0.0, 0.0);
    for (i, p) in d[..5].iter().enumerate() {
        match sum.cmp(&(17 + i)) {
            std::cmp::Ordering::Greater => win += p,
            std::cmp::Ordering::Equal => draw += p,
            std::cmp::Ordering::Less => lose += p,
        }
    }
    (win, draw, lose)
}

/// The game under the default rules as `P[s][a]` (module documentation), built once.
pub fn model() -> &'static Arc<TabularModel> {
    static MODEL: OnceLock<Arc<TabularModel>> = OnceLock::new();
    MODEL.get_or_init(|| Arc::new(build_model()))
}

fn build_model() -> TabularModel {
    let t = Transition::new;
    let mut p = Vec::with_capacity(N_STATES);
    for s in 0..N_STATES {
        let (sum, dealer, usable) = decode(s);
        if !is_playable(sum, dealer, usable) {
            // Busts and indices no deal reaches: absorbing, worth nothing.
            p.push(vec![vec![t(1.0, s, 0.0, true)]; 2]);
            continue;
        }
        let (win, draw, lose) = stick_odds(sum, dealer as u8);
        let stick = [(win, 1.0), (draw, 0.0), (lose, -1.0)]
            .into_iter()
            .filter(|&(prob, _)| prob > 0.0)
            .map(|(prob, reward)| t(prob, s, reward, true))
            .collect();
        let raw = if usable { sum - 10 } else { sum };
        let hit = (1..=10u8)
            .map(|c| {
                let raw = raw + usize::from(c);
                // A hard hand's ace (if any) can never be usable again: its raw sum is 12+.
                let soft = (usable || c == 1) && raw + 10 <= 21;
                let next_sum = if soft { raw + 10 } else { raw };
                let next = encode(next_sum, dealer, soft);
                if next_sum > 21 {
                    t(card_probability(c), next, -1.0, true)
                } else {
                    t(card_probability(c), next, 0.0, false)
                }
            })
            .collect();
        p.push(vec![stick, hit]);
    }
    TabularModel::new(p, initial_distribution())
}

/// The chance of each starting observation: two player cards and the dealer's showing one.
fn initial_distribution() -> Vec<(usize, f64)> {
    let mut mass = vec![0.0; N_STATES];
    for a in 1..=10u8 {
        for b in 1..=10u8 {
            let hand = [a, b];
            for d in 1..=10u8 {
                let s = encode(sum_hand(&hand) as usize, usize::from(d), usable_ace(&hand));
                mass[s] += card_probability(a) * card_probability(b) * card_probability(d);
            }
        }
    }
    mass.into_iter().enumerate().filter(|&(_, p)| p > 0.0).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_round_trip() {
        for s in 0..N_STATES {
            let (sum, dealer, ace) = decode(s);
            assert_eq!(encode(sum, dealer, ace), s);
        }
    }

    #[test]
    fn the_hands_for_a_state_have_its_sum() {
        for sum in 4..=21 {
            for usable in [false, true] {
                if !is_playable(sum, 1, usable) {
                    continue;
                }
                let hand = hand_with(sum, usable);
                assert_eq!(
                    (sum_hand(&hand) as usize, usable_ace(&hand)),
                    (sum, usable),
                    "{hand:?}"
                );
                assert!(hand.iter().all(|c| (1..=10).contains(c)));
            }
        }
    }

    #[test]
    fn the_dealers_odds_sum_to_one() {
        for d in 1..=10 {
            let total: f64 = dealer_outcomes(d).iter().sum();
            assert!((total - 1.0).abs() < 1e-12, "{d}: {total}");
        }
        // The classic figure: a dealer showing a 6 busts about 42% of the time (infinite deck,
        // stands on soft 17).
        let bust6 = dealer_outcomes(6)[5];
        assert!((0.41..0.43).contains(&bust6), "{bust6}");
    }
}
