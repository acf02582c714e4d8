//! Workspace-level tests: the rotor model through the integrator, against oracles.

mod rotor_integration;
