//! The terminal: set up and restored here and nowhere else.
