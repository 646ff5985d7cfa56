//! The problem file's `optimise` section: its types live with the problem format
//! ([`crate::problem::study`]), so that every command reads it with one schema.

pub use crate::problem::study::{
    Constraint, FitTerm, MethodChoice, Objective, Op, OptimiseSpec, SqpSpec, SwarmSpec, Variable,
};
