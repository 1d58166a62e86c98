//! One module per command.

pub mod batch;
pub mod cable;
pub mod forward;
pub mod gra;
pub mod map;
pub mod pose;
pub mod spiral;
pub mod study;
