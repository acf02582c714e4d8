//! Interval arithmetic with guaranteed enclosures: for every operation `∘` and intervals
//! `X`, `Y`, the computed `X ∘ Y` contains `{x ∘ y : x ∈ X, y ∈ Y}`.
//!
//! [`arith`] proves this for `+ − × ÷ √` from IEEE 754 round-to-nearest widened by one
//! ulp; [`elementary`] for `sin` and `cos` from an enclosure of π and Taylor polynomials
//! with Lagrange remainders, evaluated in that arithmetic.

pub mod arith;
pub mod elementary;

pub use arith::Interval;
