//! Design optimisation: the propagator is the objective and constraint function.
//!
//! [`nlp`] is the program the optimisers see, [`gradient`] its parallel finite differences, [`qp`]
//! the clarabel subproblem, [`sqp`] the SQP method.

pub mod design;
pub mod gradient;
pub mod nlp;
pub mod noise;
pub mod qp;
pub mod run;
pub mod spec;
pub mod sqp;
pub mod swarm;
