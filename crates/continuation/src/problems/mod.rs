//! Test systems with known answers.

pub mod duffing;
pub mod shaw_holmes;

pub use duffing::Duffing;
pub use shaw_holmes::{InOmega, ShawHolmes, ShawHolmesOrbit};
