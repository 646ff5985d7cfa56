//! ascent: a launch-vehicle trajectory simulator and design optimiser.
//!
//! A 3-degree-of-freedom point-mass flight over a rotating WGS84 Earth in Tewari's planet-fixed
//! spherical state, with zonal gravity, standard atmospheres, Mach-dependent drag, staging and
//! events located exactly. See the README for the commands and `docs/` for the models.

pub mod aero;
pub mod atmosphere;
pub mod batch;
pub mod commands;
pub mod dynamics;
pub mod earth;
pub mod flight;
pub mod gravity;
pub mod ground;
pub mod integrate;
pub mod montecarlo;
pub mod optimise;
pub mod orbit;
pub mod pareto;
pub mod problem;
pub mod propulsion;
pub mod report;
pub mod text;
pub mod vehicle;
pub mod wind;
pub mod windweight;
