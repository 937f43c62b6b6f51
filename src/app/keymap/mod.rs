//! Every key the tutor knows, in one table: [`BINDINGS`]. What a key does ([`action_for`]),
//! the `?` overlay ([`help_sections`]), the key bars ([`key_bar`]) and play mode's keys
//! ([`play_keys`]) are all read from it, so what is shown is what works.

mod binding;
mod bindings;
mod derived;
mod lookup;

pub use binding::{BarEntry, Binding, Context, KeyBar};
pub use bindings::BINDINGS;
pub use derived::{PlayKey, help_sections, key_bar, play_keys};
pub use lookup::{action_for, active_contexts};
