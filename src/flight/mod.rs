//! A flight: the sequence of phases and events, flown by one function, [`fly`], that every client
//! (simulate, optimise, pareto) calls.
//!
//! The flight alternates between integrating a phase, whose configuration (attached stages,
//! burning engines, rail) is fixed, and handling an event. Time events (ignitions, burnouts,
//! separations, the pitch-over kick, the time limit) end a phase exactly on time; state events
//! (rail exit, apogee, impact) are located by root finding on the interpolant. Thrust therefore never
//! jumps inside a step, which keeps the flight smooth in its inputs (finite-difference gradients
//! work) and the events exact.
//!
//! Triggers: every ignition and separation waits for a named event plus a delay (see
//! [`crate::problem::Trigger`]); when an event happens, what waits for it is scheduled.

pub mod model;
pub mod record;

pub use model::{Config, Forces, Model, ModelError};
pub use record::{Peak, Sample, Tracker};

use crate::dynamics::spherical::{self, SphericalState};
use crate::integrate::{self, Direction, Event, IntegrationError, Settings, Stats};
use crate::problem::{Method, Problem, StopAt, Trigger};
use nalgebra::SVector;
use serde::Serialize;

/// How a flight ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum FlightStatus {
    /// Reached the ground (stop at impact).
    Impact,
    /// Reached the first apogee (stop at apogee).
    Apogee,
    /// Reached the last burnout (stop at burnout).
    Burnout,
    /// Reached the requested time (stop at time).
    Completed,
    /// Reached the time limit before the requested stop.
    MaxTime,
    /// The thrust never beat gravity along the rail.
    NoLiftoff,
    /// Used up the step budget.
    MaxSteps,
    /// The step size underflowed.
    StepSizeUnderflow,
    /// The state became NaN or infinite.
    NonFiniteState,
    /// The sequence cannot be flown (a stage separating above an attached one).
    InvalidSequence,
    /// Hit the ground before the requested stop (apogee, burnout or time).
    PrematureImpact,
}

impl FlightStatus {
    /// Did the flight reach the stop it was asked for?
    pub fn is_success(self) -> bool {
        matches!(
            self,
            FlightStatus::Impact
                | FlightStatus::Apogee
                | FlightStatus::Burnout
                | FlightStatus::Completed
        )
    }

    /// The name used in files.
    pub fn as_str(self) -> &'static str {
        match self {
            FlightStatus::Impact => "impact",
            FlightStatus::Apogee => "apogee",
            FlightStatus::Burnout => "burnout",
            FlightStatus::Completed => "completed",
            FlightStatus::MaxTime => "max_time",
            FlightStatus::NoLiftoff => "no_liftoff",
            FlightStatus::MaxSteps => "max_steps",
            FlightStatus::StepSizeUnderflow => "step_size_underflow",
            FlightStatus::NonFiniteState => "non_finite_state",
            FlightStatus::InvalidSequence => "invalid_sequence",
            FlightStatus::PrematureImpact => "premature_impact",
        }
    }
}

/// One event as it happened.
#[derive(Debug, Clone)]
pub struct EventRecord {
    /// Name, e.g. `booster_burnout`.
    pub name: String,
    /// Time, s.
    pub time_s: f64,
    /// State after the event (after any mass drop).
    pub state: SphericalState,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Ground distance from the start, m.
    pub downrange_m: f64,
}

/// A flown trajectory.
#[derive(Debug, Clone)]
pub struct Flight {
    /// How it ended.
    pub status: FlightStatus,
    /// A sentence on why, for failures.
    pub message: Option<String>,
    /// Events in time order.
    pub events: Vec<EventRecord>,
    /// The final time, s.
    pub final_time_s: f64,
    /// The final state.
    pub final_state: SphericalState,
    /// The final configuration.
    pub final_config: Config,
    /// Rows and peaks.
    pub tracker: Tracker,
    /// Integration counters.
    pub stats: Stats,
    /// The physics it was flown with (for frames and derived outputs).
    pub model: Model,
    /// The problem's `stop.orbit_perigee_floor_m`.
    pub perigee_floor_m: f64,
}

impl Flight {
    /// The first event of a name.
    pub fn event(&self, name: &str) -> Option<&EventRecord> {
        self.events.iter().find(|e| e.name == name)
    }
}

/// Options beyond the problem file.
#[derive(Debug, Clone, Copy)]
pub struct FlyOptions {
    /// Keep `trajectory.csv` rows.
    pub record: bool,
    /// Multiply rtol (and the RK4 step) by this; the optimiser's verification re-flies at 0.01.
    pub tolerance_factor: f64,
    /// Track the lowest altitude after the first apogee.
    pub track_min_altitude: bool,
}

impl Default for FlyOptions {
    fn default() -> Self {
        FlyOptions {
            record: true,
            tolerance_factor: 1.0,
            track_min_altitude: false,
        }
    }
}

/// Fly a validated problem with default options.
pub fn fly(problem: &Problem) -> Result<Flight, ModelError> {
    fly_with(problem, &FlyOptions::default())
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Action {
    Ignite(usize),
    Burnout(usize),
    Separate(usize),
    Jettison(usize),
    PitchOver,
}

struct Sequencer {
    /// (time, order, action), not yet done.
    scheduled: Vec<(f64, u64, Action)>,
    /// Actions waiting for an event: (event name, delay, action).
    waiting: Vec<(String, f64, Action)>,
    order: u64,
}

impl Sequencer {
    fn schedule(&mut self, t: f64, action: Action) {
        self.scheduled.push((t, self.order, action));
        self.order += 1;
    }

    /// An event happened at `t`: schedule whatever waits for it.
    fn fired(&mut self, name: &str, t: f64) {
        let mut i = 0;
        while i < self.waiting.len() {
            if self.waiting[i].0 == name {
                let (_, delay, action) = self.waiting.remove(i);
                self.schedule(t + delay, action);
            } else {
                i += 1;
            }
        }
    }

    /// The next action due at or before `t`, removed.
    fn pop_due(&mut self, t: f64) -> Option<Action> {
        let tol = 1e-12 * t.abs().max(1.0);
        let idx = self
            .scheduled
            .iter()
            .enumerate()
            .filter(|(_, s)| s.0 <= t + tol)
            .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0).then(a.1 .1.cmp(&b.1 .1)))
            .map(|(i, _)| i)?;
        Some(self.scheduled.remove(idx).2)
    }

    fn next_time(&self) -> Option<f64> {
        self.scheduled.iter().map(|s| s.0).min_by(f64::total_cmp)
    }

    fn ignition_pending(&self) -> bool {
        self.scheduled
            .iter()
            .map(|s| s.2)
            .chain(self.waiting.iter().map(|w| w.2))
            .any(|a| matches!(a, Action::Ignite(_)))
    }
}

struct State<'m> {
    model: &'m Model,
    cfg: Config,
    t: f64,
    y: SphericalState,
    events: Vec<EventRecord>,
    seq: Sequencer,
    burnt_out: Vec<bool>,
    kick_rad: Option<f64>,
    kick_due: bool,
    apogee_seen: bool,
}

impl State<'_> {
    fn record(&mut self, name: String, tracker: &mut Tracker) {
        let y = self.y;
        tracker.push_sample(self.model, &self.cfg, self.t, &y);
        self.seq.fired(&name, self.t);
        self.events.push(EventRecord {
            altitude_m: self.model.altitude_m(&y),
            downrange_m: self.model.downrange_m(&y),
            name,
            time_s: self.t,
            state: y,
        });
    }

    fn apply_kick(&mut self, tracker: &mut Tracker) {
        if let Some(kick) = self.kick_rad.take() {
            self.y[spherical::FPA] -= kick;
            self.record("pitch_over".into(), tracker);
        }
    }

    /// Do one action; an error message if the sequence cannot be flown.
    fn act(&mut self, action: Action, tracker: &mut Tracker) -> Result<(), String> {
        let v = &self.model.vehicle;
        match action {
            Action::Ignite(e) => {
                let stage = v.engines[e].stage;
                if stage >= self.cfg.lowest
                    && self.cfg.ignited_at[e].is_none()
                    && !self.burnt_out[e]
                {
                    self.cfg.ignited_at[e] = Some(self.t);
                    let burn = v.engines[e].engine.curve.burn_time_s();
                    self.seq.schedule(self.t + burn, Action::Burnout(e));
                    let name = format!("{}_ignition", v.engines[e].engine.name);
                    self.record(name, tracker);
                }
            }
            Action::Burnout(e) => {
                if self.cfg.ignited_at[e].take().is_some() {
                    self.burnt_out[e] = true;
                    let name = format!("{}_burnout", v.engines[e].engine.name);
                    self.record(name, tracker);
                    let s = v.engines[e].stage;
                    if v.stages[s].engines.iter().all(|&i| self.burnt_out[i]) {
                        self.record(format!("{}_burnout", v.stages[s].name), tracker);
                    }
                }
            }
            Action::Separate(s) => {
                if s != self.cfg.lowest {
                    return Err(if s < self.cfg.lowest {
                        format!("stage {} separates twice", v.stages[s].name)
                    } else {
                        format!(
                            "stage {} separates while stage {} below it is still attached",
                            v.stages[s].name, v.stages[self.cfg.lowest].name
                        )
                    });
                }
                let mut dropped = v.stages[s].dry_mass_kg;
                for &e in &v.stages[s].engines {
                    let eng = &v.engines[e].engine;
                    let used = match self.cfg.ignited_at[e] {
                        Some(t_ign) => eng.propellant_used_kg(self.t - t_ign),
                        None if self.burnt_out[e] => eng.propellant_kg,
                        None => 0.0,
                    };
                    dropped += eng.propellant_kg - used;
                    self.cfg.ignited_at[e] = None;
                }
                self.y[spherical::MASS] -= dropped;
                self.cfg.lowest += 1;
                self.cfg.inertial_direction = self
                    .model
                    .inertial_direction_for(&self.cfg, self.t, &self.y);
                self.record(format!("{}_separation", v.stages[s].name), tracker);
            }
            Action::Jettison(j) => {
                let (name, mass, _) = &v.jettisons[j];
                self.y[spherical::MASS] -= mass;
                self.record(format!("{name}_jettison"), tracker);
            }
            Action::PitchOver => {
                if self.cfg.on_rail {
                    self.kick_due = true;
                } else {
                    self.apply_kick(tracker);
                }
            }
        }
        Ok(())
    }
}

/// Fly a validated problem.
pub fn fly_with(problem: &Problem, options: &FlyOptions) -> Result<Flight, ModelError> {
    let (model, cfg, y0) = Model::new(problem)?;
    let ig = &problem.integrator;
    let rtol = ig.rtol * options.tolerance_factor;
    // Absolute floors per component: r, delta, l, v, phi, A, m, s.
    let floors = SVector::<f64, 8>::from([1.0e3, 1e-3, 1e-3, 10.0, 1e-3, 1e-3, 1.0, 1.0e3]);
    let mut settings = Settings {
        rtol,
        atol: floors * rtol,
        offset: SVector::<f64, 8>::from([
            crate::earth::EQUATORIAL_RADIUS_M,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ]),
        step_s: match ig.method {
            Method::Rk4 => ig.step_s * options.tolerance_factor.sqrt().sqrt(),
            Method::Dopri5 => 0.0,
        },
        max_step_s: ig.max_step_s,
        min_step_s: 1e-10,
        max_steps: ig.max_steps,
    };
    let n_engines = model.vehicle.engines.len();
    let mut tracker = Tracker {
        record: options.record,
        interval_s: ig.output_interval_s,
        track_min_altitude: false,
        ..Default::default()
    };
    if options.record {
        // Rows for the whole flight up front, so the step loop does not allocate (more only if
        // the events outnumber this margin).
        let rows = (problem.stop.max_time_s / ig.output_interval_s).min(2e6) as usize;
        tracker.samples.reserve(rows + 64);
    }
    let mut st = State {
        model: &model,
        cfg,
        t: 0.0,
        y: y0,
        events: Vec::new(),
        seq: Sequencer {
            scheduled: Vec::new(),
            waiting: Vec::new(),
            order: 0,
        },
        burnt_out: vec![false; n_engines],
        kick_rad: problem
            .sequence
            .pitch_over
            .as_ref()
            .map(|p| p.kick_deg.to_radians()),
        kick_due: false,
        apogee_seen: false,
    };
    let wait = |seq: &mut Sequencer, t: &Trigger, a: Action| {
        seq.waiting.push((t.after.clone(), t.delay_s, a));
    };
    for (i, e) in model.vehicle.engines.iter().enumerate() {
        wait(&mut st.seq, &e.ignition, Action::Ignite(i));
    }
    for (i, s) in model.vehicle.stages.iter().enumerate() {
        wait(&mut st.seq, &s.separation, Action::Separate(i));
    }
    for (i, j) in model.vehicle.jettisons.iter().enumerate() {
        wait(&mut st.seq, &j.2, Action::Jettison(i));
    }
    if let Some(p) = &problem.sequence.pitch_over {
        st.seq.schedule(p.time_s, Action::PitchOver);
    }
    let launched = problem.launch.is_some();
    st.record(
        if launched { "liftoff" } else { "start" }.into(),
        &mut tracker,
    );
    if !launched {
        // Triggers on lift-off count from the start of a given-state flight.
        st.seq.fired("liftoff", 0.0);
    }
    let stop = problem.stop.at;
    let mut t_max = problem.stop.max_time_s;
    let mut coasting = false;
    let mut stats = Stats::default();
    let mut last_step = 0.0;
    let mut message = None;

    let status = 'flight: loop {
        while let Some(action) = st.seq.pop_due(st.t) {
            if let Err(m) = st.act(action, &mut tracker) {
                message = Some(m);
                break 'flight FlightStatus::InvalidSequence;
            }
        }
        let burning = st.cfg.ignited_at.iter().any(Option::is_some);
        let pending = st.seq.ignition_pending();
        if stop == StopAt::Burnout
            && !coasting
            && n_engines > 0
            && !burning
            && !pending
            && st.seq.next_time().is_none_or(|t| t > st.t)
        {
            st.record("insertion".into(), &mut tracker);
            if st.apogee_seen {
                tracker.descending = true;
            }
            let el = model.elements(st.t, &st.y);
            if problem.stop.coast_orbits > 0.0 && el.eccentricity < 1.0 {
                coasting = true;
                let period = el.period_s(model.env.gravity.mu_m3_s2);
                t_max = t_max.min(st.t + problem.stop.coast_orbits * period);
                tracker.track_min_altitude = true;
                tracker.min_altitude = Peak::default();
            } else {
                break FlightStatus::Burnout;
            }
        }
        if st.cfg.on_rail && !burning && !pending && st.y[spherical::SPEED] <= 0.0 {
            message = Some("no engine burning on the rail: the vehicle never moves".into());
            break FlightStatus::NoLiftoff;
        }
        if st.t >= t_max {
            break if stop == StopAt::Time {
                FlightStatus::Completed
            } else if coasting {
                st.record("coast_end".into(), &mut tracker);
                FlightStatus::Burnout
            } else {
                FlightStatus::MaxTime
            };
        }
        let t_next = st.seq.next_time().map_or(t_max, |t| t.min(t_max));

        let rail_length = model.rail_length_m;
        let rail = |_t: f64, y: &SphericalState| y[spherical::PATH] - rail_length;
        let apogee = |_t: f64, y: &SphericalState| model.climb_rate_m_s(y);
        let impact = |_t: f64, y: &SphericalState| model.altitude_m(y);
        let mut events: Vec<Event<'_, 8>> = Vec::with_capacity(3);
        let mut kinds: Vec<u8> = Vec::with_capacity(3);
        if st.cfg.on_rail {
            events.push(Event {
                g: &rail,
                direction: Direction::Rising,
            });
            kinds.push(0);
        }
        if !st.apogee_seen {
            events.push(Event {
                g: &apogee,
                direction: Direction::Falling,
            });
            kinds.push(1);
        }
        if !st.cfg.on_rail {
            events.push(Event {
                g: &impact,
                direction: Direction::Falling,
            });
            kinds.push(2);
        }
        let cfg = st.cfg.clone();
        let rhs = |t: f64, y: &SphericalState| model.spherical_rhs(&cfg, t, y).0;
        settings.step_s = match ig.method {
            Method::Rk4 => settings.step_s,
            Method::Dopri5 => last_step,
        };
        settings.max_steps = ig
            .max_steps
            .saturating_sub(stats.steps as usize + stats.rejected_steps as usize);
        let mut observer = record::SegmentObserver {
            tracker: &mut tracker,
            model: &model,
            cfg: &cfg,
            last: None,
        };
        let outcome = match ig.method {
            Method::Dopri5 => integrate::dopri5(
                &rhs,
                st.t,
                st.y,
                t_next,
                &events,
                &settings,
                &mut observer,
                &mut stats,
            ),
            Method::Rk4 => integrate::rk4(
                &rhs,
                st.t,
                st.y,
                t_next,
                &events,
                &settings,
                &mut observer,
                &mut stats,
            ),
        };
        let outcome = match outcome {
            Ok(o) => o,
            Err(e) => {
                message = Some(e.to_string());
                break match e {
                    IntegrationError::MaxSteps { .. } => FlightStatus::MaxSteps,
                    IntegrationError::StepSizeUnderflow { .. } => FlightStatus::StepSizeUnderflow,
                    _ => FlightStatus::NonFiniteState,
                };
            }
        };
        st.t = outcome.t;
        st.y = outcome.y;
        last_step = outcome.last_step_s;
        match outcome.event.map(|i| kinds[i]) {
            None => {}
            Some(0) => {
                st.cfg.on_rail = false;
                st.record("rail_exit".into(), &mut tracker);
                if st.kick_due {
                    st.apply_kick(&mut tracker);
                }
            }
            Some(1) => {
                st.apogee_seen = true;
                if options.track_min_altitude {
                    tracker.track_min_altitude = true;
                }
                // The ascent ends at the first apogee unless engines are still to burn.
                let burning = st.cfg.ignited_at.iter().any(Option::is_some);
                if !burning && !st.seq.ignition_pending() {
                    tracker.descending = true;
                }
                st.record("apogee".into(), &mut tracker);
                if stop == StopAt::Apogee {
                    break FlightStatus::Apogee;
                }
            }
            Some(_) => {
                st.record("impact".into(), &mut tracker);
                break if stop == StopAt::Impact {
                    FlightStatus::Impact
                } else {
                    FlightStatus::PrematureImpact
                };
            }
        }
    };
    if st.events.last().is_none_or(|e| e.time_s < st.t) {
        tracker.push_sample(&model, &st.cfg, st.t, &st.y);
    }
    let State {
        cfg, t, y, events, ..
    } = st;
    Ok(Flight {
        status,
        message,
        events,
        final_time_s: t,
        final_state: y,
        final_config: cfg,
        tracker,
        stats,
        model,
        perigee_floor_m: problem.stop.orbit_perigee_floor_m,
    })
}
