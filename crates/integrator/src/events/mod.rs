//! Event detection and location on the dense output of an accepted step.
//!
//! An event `i` occurs at the earliest `t* in (t_old, t_new]` where
//!
//! ```text
//!     g_i(t*, x(t*)) = 0,   crossed in direction d_i  (Direction::accepts(g(t*-), g(t*+))),
//! ```
//!
//! `x(t)` being the step's continuous extension. [`detect`] samples `g` and
//! `dg/dt` on sub-intervals to bracket every crossing, including pairs of roots and
//! tangencies a sign test at the step ends misses; [`locate`] shrinks a bracket to the
//! event time tolerance and keeps its far end.

pub(crate) mod detect;
pub(crate) mod locate;
