//! `ascent montecarlo`: the problem flown under its dispersions, sample by sample, each from
//! its own reproducible draws ([`draw`]) through the batch layer, and the statistics of what
//! they reached ([`statistics`]).

pub mod draw;
pub mod statistics;

use crate::batch::{self, Shard};
use crate::flight::{self, summary, FlightStatus, FlyOptions};
use crate::problem::dispersion::Dispersion;
use crate::problem::study::Constraint;
use crate::problem::variants::Variants;
use crate::problem::{paths, Problem, Source};
use indicatif::ProgressBar;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// The summary quantities a Monte Carlo reports, where the nominal flight has them (the
/// `six_dof` ones in a 6-DOF flight only).
pub const OUTPUTS: &[&str] = &[
    "apogee_altitude_m",
    "apogee_time_s",
    "apogee_downrange_m",
    "impact_time_s",
    "impact_downrange_m",
    "max_dynamic_pressure_pa",
    "max_mach",
    "max_axial_load_g",
    "insertion.time_s",
    "insertion.orbit.perigee_altitude_m",
    "insertion.orbit.apogee_altitude_m",
    "insertion.orbit_of_date.inclination_deg",
    "insertion.lowest_altitude_m",
    "six_dof.max_total_incidence_deg",
    "six_dof.max_q_alpha_pa_deg",
    "six_dof.rail_exit_speed_m_s",
    "six_dof.rail_exit_static_margin_calibres",
    "six_dof.min_static_margin_calibres",
];

/// The body name of the vehicle itself (what is left of it at the end) in the footprints.
pub const VEHICLE: &str = "vehicle";

/// One dispersed flight's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Its index.
    pub index: usize,
    /// The dispersed inputs, in the order of the dispersions.
    pub inputs: Vec<f64>,
    /// The flight's status, or `invalid` (the dispersed problem is not a valid one) or
    /// `failed` (it cannot be flown).
    pub status: String,
    /// Why, for `invalid` and `failed` samples and failed flights.
    pub message: Option<String>,
    /// Whether the flight ended as the problem's stop says.
    pub success: bool,
    /// Each output (NaN where the flight has none; `null` in JSON).
    #[serde(with = "nan_as_null")]
    pub outputs: Vec<f64>,
    /// Whether it is in a lasting orbit (orbital flights).
    pub in_orbit: Option<bool>,
    /// Whether it meets every requirement.
    pub meets: bool,
    /// Each body's impact point (geodetic latitude, longitude, deg), if it came down.
    pub impacts: Vec<Option<(f64, f64)>>,
}

/// What a Monte Carlo is and reports: everything its outputs are written from (a shard file
/// carries it, so that merged shards write what the whole run writes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The problem's name.
    pub name: String,
    /// The dispersions.
    pub dispersions: Vec<Dispersion>,
    /// The nominal values of the dispersed numbers.
    pub nominal: Vec<f64>,
    /// Seed.
    pub seed: u64,
    /// Samples in the whole run.
    pub samples: usize,
    /// What a flight must reach.
    pub requirements: Vec<Constraint>,
    /// The samples' integrator tolerance (`None`: the problem's).
    pub rtol: Option<f64>,
    /// The reported outputs.
    pub outputs: Vec<String>,
    /// The bodies whose impacts are collected: the nominal flight's spent stages and parts, and
    /// the vehicle if it comes down.
    pub bodies: Vec<String>,
    /// Whether the nominal flight is orbital (has an insertion).
    pub orbital: bool,
}

/// A Monte Carlo ready to fly.
pub struct MonteCarlo {
    /// What it is.
    pub plan: Plan,
    variants: Variants,
    source: Arc<Source>,
}

impl MonteCarlo {
    /// Set up from a loaded problem (`value` as given, `typed` from it): the section's
    /// settings unless `samples`/`seed` are given, and what the nominal flight reports.
    pub fn new(
        value: &Value,
        typed: &Problem,
        source: Arc<Source>,
        samples: Option<usize>,
        seed: Option<u64>,
    ) -> Result<Self, String> {
        let spec = typed.montecarlo.clone().unwrap_or_default();
        let nominal_flight = flight::fly_with(typed, &options())
            .map_err(|e| format!("the nominal flight cannot be flown: {e}"))?;
        let s = summary::summarise(&typed.name, &nominal_flight, "");
        let sv = serde_json::to_value(&s).map_err(|e| e.to_string())?;
        let mut outputs: Vec<String> = OUTPUTS
            .iter()
            .filter(|q| paths::get_number(&sv, q).is_ok())
            .map(|q| q.to_string())
            .collect();
        for r in &spec.requirements {
            if !outputs.contains(&r.quantity) {
                outputs.push(r.quantity.clone());
            }
        }
        let mut bodies: Vec<String> = nominal_flight
            .landings
            .iter()
            .map(|l| l.name.clone())
            .collect();
        if nominal_flight.status == FlightStatus::Impact {
            bodies.push(VEHICLE.into());
        }
        let paths: Vec<String> = typed.dispersions.iter().map(|d| d.path.clone()).collect();
        let nominal = paths
            .iter()
            .map(|p| paths::get_number(value, p).map_err(|e| e.to_string()))
            .collect::<Result<Vec<f64>, String>>()?;
        Ok(MonteCarlo {
            plan: Plan {
                name: typed.name.clone(),
                dispersions: typed.dispersions.clone(),
                nominal,
                seed: seed.unwrap_or(spec.seed),
                samples: samples.unwrap_or(spec.samples),
                requirements: spec.requirements,
                rtol: spec.rtol,
                outputs,
                bodies,
                orbital: s.insertion.is_some(),
            },
            variants: Variants::new(value, &paths),
            source,
        })
    }

    /// The dispersed inputs of sample `index`.
    pub fn inputs(&self, index: usize) -> Vec<f64> {
        self.plan
            .dispersions
            .iter()
            .zip(&self.plan.nominal)
            .map(|(d, &x)| d.apply(x, draw::offset(d, self.plan.seed, index as u64)))
            .collect()
    }

    /// Fly sample `index`.
    pub fn sample(&self, index: usize) -> Sample {
        let inputs = self.inputs(index);
        let mut out = Sample {
            index,
            inputs: inputs.clone(),
            status: "invalid".into(),
            message: None,
            success: false,
            outputs: vec![f64::NAN; self.plan.outputs.len()],
            in_orbit: None,
            meets: false,
            impacts: vec![None; self.plan.bodies.len()],
        };
        let written: Vec<f64> = inputs
            .iter()
            .zip(&self.plan.dispersions)
            .map(|(&x, d)| d.written(x))
            .collect();
        let flown = self.variants.with(&written, |v| {
            let mut p = self
                .source
                .problem(v)
                .map_err(|e| ("invalid", e.to_string()))?;
            if let Some(r) = self.plan.rtol {
                p.integrator.rtol = r;
            }
            let f = flight::fly_with(&p, &options()).map_err(|e| ("failed", e.to_string()))?;
            let s = summary::summarise(&p.name, &f, "");
            let sv = serde_json::to_value(&s).map_err(|e| ("failed", e.to_string()))?;
            let outputs: Vec<f64> = self
                .plan
                .outputs
                .iter()
                .map(|q| summary::quantity(&sv, v, q).unwrap_or(f64::NAN))
                .collect();
            Ok((f, s, outputs))
        });
        match flown {
            Err((path, x)) => out.message = Some(format!("{path} = {x} cannot be written")),
            Ok(Err((status, message))) => {
                out.status = status.into();
                out.message = Some(message);
            }
            Ok(Ok((f, s, outputs))) => {
                out.status = f.status.as_str().into();
                out.success = f.status.is_success();
                out.message = f.message.clone();
                out.in_orbit = s.insertion.as_ref().and_then(|i| i.in_orbit);
                out.meets = f.status.is_success()
                    && self.plan.requirements.iter().all(|r| {
                        let q = outputs[self
                            .plan
                            .outputs
                            .iter()
                            .position(|o| *o == r.quantity)
                            .unwrap_or(0)];
                        r.margin(q) >= 0.0
                    });
                out.outputs = outputs;
                out.impacts = self.impacts(&f);
            }
        }
        out
    }

    /// Where each body came down in flight `f`.
    fn impacts(&self, f: &flight::Flight) -> Vec<Option<(f64, f64)>> {
        self.plan
            .bodies
            .iter()
            .map(|b| {
                if b == VEHICLE {
                    (f.status == FlightStatus::Impact).then(|| {
                        let (_, lat, lon) = flight::record::position_deg(&f.final_state);
                        (lat, lon)
                    })
                } else {
                    f.landings
                        .iter()
                        .find(|l| l.name == *b && l.status == FlightStatus::Impact)
                        .map(|l| (l.geodetic_latitude_deg, l.longitude_deg))
                }
            })
            .collect()
    }

    /// Fly the samples of `shard` (on the current rayon pool); those finished before `stop`.
    pub fn run(
        &self,
        shard: Shard,
        stop: Option<&AtomicBool>,
        bar: Option<&ProgressBar>,
    ) -> Vec<Sample> {
        batch::run(&shard.indices(self.plan.samples), stop, bar, |i| {
            self.sample(i)
        })
        .into_iter()
        .map(|(_, s)| s)
        .collect()
    }
}

/// How every sample is flown: no rows, the coast the problem asks for, the bodies to the ground.
fn options() -> FlyOptions {
    FlyOptions {
        record: false,
        coast: true,
        drops: true,
        ..Default::default()
    }
}

/// A list of numbers with NaN written as `null` (JSON has no NaN) and read back.
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|x| x.is_finite().then_some(*x)))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let v: Vec<Option<f64>> = Vec::deserialize(d)?;
        Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
    }
}
