//! The nonlinear program the optimisers see: bounded variables, an objective to minimise, and
//! constraints c_i(x) = 0 or c_i(x) <= 0, evaluated together (one flight gives all of them).

/// The kind of a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// c(x) = 0.
    Equal,
    /// c(x) <= 0.
    AtMost,
}

/// Objective and constraint values at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Objective, to be minimised.
    pub f: f64,
    /// Constraint values, in the order of [`Nlp::kinds`].
    pub c: Vec<f64>,
}

/// Why a point could not be evaluated (a flight that did not reach its stop, a quantity it did
/// not produce, a design outside what the problem allows), in words for the user.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct EvalError(pub String);

/// A bounded nonlinear program. `evaluate` fails where the model cannot be evaluated (a failed
/// flight): the optimisers treat that point as infeasible, and say why where it matters.
pub trait Nlp: Sync {
    /// Lower bounds of the variables.
    fn lower(&self) -> &[f64];
    /// Upper bounds of the variables.
    fn upper(&self) -> &[f64];
    /// Kinds of the constraints.
    fn kinds(&self) -> &[Kind];
    /// Objective and constraints at `x`.
    fn evaluate(&self, x: &[f64]) -> Result<Point, EvalError>;
}

/// Each constraint's violation: |c| for equalities, max(c, 0) for inequalities.
pub fn violations<'a>(kinds: &'a [Kind], c: &'a [f64]) -> impl Iterator<Item = f64> + 'a {
    kinds.iter().zip(c).map(|(k, &v)| match k {
        Kind::Equal => v.abs(),
        Kind::AtMost => v.max(0.0),
    })
}

/// The largest violation of a point's constraints.
pub fn max_violation(kinds: &[Kind], c: &[f64]) -> f64 {
    violations(kinds, c).fold(0.0, f64::max)
}

/// The L1 norm of a point's violations.
pub fn l1_violation(kinds: &[Kind], c: &[f64]) -> f64 {
    violations(kinds, c).sum()
}

/// The map between a program's variables and the unit box the optimisers work in:
/// x = lo + z (hi - lo).
#[derive(Debug, Clone)]
pub struct Scaling {
    /// Lower bounds.
    pub lo: Vec<f64>,
    /// Upper bounds.
    pub hi: Vec<f64>,
}

impl Scaling {
    /// The scaling of a program's bounds.
    pub fn of(nlp: &dyn Nlp) -> Self {
        Scaling {
            lo: nlp.lower().to_vec(),
            hi: nlp.upper().to_vec(),
        }
    }
    /// Physical variables of a unit-box point.
    pub fn to_x(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(z, (lo, hi))| lo + z.clamp(0.0, 1.0) * (hi - lo))
            .collect()
    }
    /// Unit-box point of physical variables.
    pub fn to_z(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(x, (lo, hi))| if hi > lo { (x - lo) / (hi - lo) } else { 0.0 })
            .collect()
    }
}
