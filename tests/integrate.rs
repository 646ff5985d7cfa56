//! The integrators: order of convergence, closed-form solutions, event location, dense output.

use ascent::integrate::{self, Dense, Direction, Event, NoObserver, Settings, Stats, StepObserver};
use nalgebra::SVector;
use proptest::prelude::*;

type V2 = SVector<f64, 2>;
type V3 = SVector<f64, 3>;

fn oscillator(_t: f64, y: &V2) -> V2 {
    V2::new(y[1], -y[0])
}

fn fixed(h: f64) -> Settings<2> {
    // rtol so loose that every step is accepted; max_step pins the step at h.
    Settings {
        rtol: 1e6,
        atol: V2::repeat(1e6),
        offset: nalgebra::SVector::zeros(),
        relative: nalgebra::SVector::repeat(1.0),
        step_s: h,
        max_step_s: h,
        min_step_s: 1e-12,
        max_steps: 10_000_000,
    }
}

fn global_error(method: &str, h: f64) -> f64 {
    let t_end = 10.0;
    let mut stats = Stats::default();
    let out = match method {
        "rk4" => integrate::rk4(
            &oscillator,
            0.0,
            V2::new(1.0, 0.0),
            t_end,
            &[],
            &fixed(h),
            &mut NoObserver,
            &mut stats,
        ),
        _ => integrate::dopri5(
            &oscillator,
            0.0,
            V2::new(1.0, 0.0),
            t_end,
            &[],
            &fixed(h),
            &mut NoObserver,
            &mut stats,
        ),
    }
    .expect("integrates");
    (out.y - V2::new(t_end.cos(), -t_end.sin())).norm()
}

#[test]
fn observed_orders_are_4_and_5() {
    for (method, order, hs) in [
        ("rk4", 4.0, [0.1, 0.05, 0.025]),
        ("dopri5", 5.0, [0.2, 0.1, 0.05]),
    ] {
        let e: Vec<f64> = hs.iter().map(|&h| global_error(method, h)).collect();
        for w in e.windows(2) {
            let p = (w[0] / w[1]).log2();
            assert!(
                (p - order).abs() < 0.25,
                "{method}: observed order {p} ({e:?})"
            );
        }
    }
}

#[test]
fn adaptive_error_follows_the_tolerance() {
    // Tighter tolerance, smaller error; at rtol 1e-12 the oscillator is right to ~1e-10.
    let run = |rtol: f64| {
        let s = Settings {
            rtol,
            atol: V2::repeat(rtol),
            offset: nalgebra::SVector::zeros(),
            relative: nalgebra::SVector::repeat(1.0),
            step_s: 0.0,
            max_step_s: 10.0,
            min_step_s: 1e-12,
            max_steps: 1_000_000,
        };
        let mut st = Stats::default();
        let o = integrate::dopri5(
            &oscillator,
            0.0,
            V2::new(1.0, 0.0),
            20.0,
            &[],
            &s,
            &mut NoObserver,
            &mut st,
        )
        .expect("ok");
        ((o.y - V2::new(20f64.cos(), -20f64.sin())).norm(), st)
    };
    let (e6, s6) = run(1e-6);
    let (e12, s12) = run(1e-12);
    assert!(e12 < 1e-9, "{e12}");
    assert!(e6 > e12 * 100.0);
    assert!(s12.steps > s6.steps);
}

/// A vertical burn at constant thrust F and mass flow mdot under constant g0:
/// v(t) = c ln(m0/m) - g0 t, h(t) = c t - (c m / mdot) ln(m0/m) - g0 t^2 / 2, c = F / mdot.
#[test]
fn constant_thrust_vertical_burn_matches_its_closed_form() {
    let (f, mdot, m0, g0) = (20_000.0, 8.0, 1_000.0, 9.80665);
    let rhs = |_t: f64, y: &V3| V3::new(y[1], f / y[2] - g0, -mdot);
    let t_bo = 60.0;
    for method in ["rk4", "dopri5"] {
        let s = Settings {
            rtol: 1e-12,
            atol: V3::repeat(1e-10),
            offset: nalgebra::SVector::zeros(),
            relative: nalgebra::SVector::repeat(1.0),
            step_s: 0.01,
            max_step_s: 5.0,
            min_step_s: 1e-12,
            max_steps: 1_000_000,
        };
        let mut st = Stats::default();
        let y0 = V3::new(0.0, 0.0, m0);
        let o = match method {
            "rk4" => integrate::rk4(&rhs, 0.0, y0, t_bo, &[], &s, &mut NoObserver, &mut st),
            _ => integrate::dopri5(&rhs, 0.0, y0, t_bo, &[], &s, &mut NoObserver, &mut st),
        }
        .expect("ok");
        let c = f / mdot;
        let m = m0 - mdot * t_bo;
        let v = c * (m0 / m).ln() - g0 * t_bo;
        let h = c * t_bo - c * m / mdot * (m0 / m).ln() - 0.5 * g0 * t_bo * t_bo;
        assert!((o.y[1] - v).abs() < 1e-6, "{method} v {} vs {v}", o.y[1]);
        assert!((o.y[0] - h).abs() < 1e-5, "{method} h {} vs {h}", o.y[0]);
        assert!((o.y[2] - m).abs() < 1e-9);

        // Coast to apogee: v crosses zero at t_bo + v_bo / g0.
        let coast = |_t: f64, y: &V3| V3::new(y[1], -g0, 0.0);
        let g = |_t: f64, y: &V3| y[1];
        let ev = [Event {
            g: &g,
            direction: Direction::Falling,
        }];
        let o2 = integrate::dopri5(
            &coast,
            t_bo,
            o.y,
            10_000.0,
            &ev,
            &s,
            &mut NoObserver,
            &mut st,
        )
        .expect("ok");
        assert_eq!(o2.event, Some(0));
        let t_apogee = t_bo + v / g0;
        assert!(
            (o2.t - t_apogee).abs() < 1e-9,
            "{method}: apogee at {} vs {t_apogee}",
            o2.t
        );
    }
}

#[test]
fn events_are_located_to_1e_9_s_and_respect_direction() {
    // y' = cos t, y = sin t: y = 0.5 rising at pi/6; falling at 5 pi/6.
    let rhs = |t: f64, _y: &SVector<f64, 1>| SVector::<f64, 1>::new(t.cos());
    let s = Settings {
        rtol: 1e-12,
        atol: SVector::<f64, 1>::repeat(1e-12),
        offset: nalgebra::SVector::zeros(),
        relative: nalgebra::SVector::repeat(1.0),
        step_s: 0.0,
        max_step_s: 0.5,
        min_step_s: 1e-12,
        max_steps: 100_000,
    };
    let g = |_t: f64, y: &SVector<f64, 1>| y[0] - 0.5;
    for (dir, expect) in [
        (Direction::Rising, std::f64::consts::PI / 6.0),
        (Direction::Falling, 5.0 * std::f64::consts::PI / 6.0),
    ] {
        let ev = [Event {
            g: &g,
            direction: dir,
        }];
        let mut st = Stats::default();
        let o = integrate::dopri5(
            &rhs,
            0.0,
            SVector::<f64, 1>::new(0.0),
            10.0,
            &ev,
            &s,
            &mut NoObserver,
            &mut st,
        )
        .expect("ok");
        assert_eq!(o.event, Some(0));
        assert!((o.t - expect).abs() < 1e-9, "{dir:?}: {} vs {expect}", o.t);
        // The located point is on the far side of the crossing: a restart does not fire again.
        let o2 = integrate::dopri5(&rhs, o.t, o.y, o.t + 0.1, &ev, &s, &mut NoObserver, &mut st)
            .expect("ok");
        assert_eq!(o2.event, None);
    }
    // RK4 with its Hermite interpolant.
    let ev = [Event {
        g: &g,
        direction: Direction::Rising,
    }];
    let s4 = Settings { step_s: 0.01, ..s };
    let mut st = Stats::default();
    let o = integrate::rk4(
        &rhs,
        0.0,
        SVector::<f64, 1>::new(0.0),
        10.0,
        &ev,
        &s4,
        &mut NoObserver,
        &mut st,
    )
    .expect("ok");
    assert!((o.t - std::f64::consts::PI / 6.0).abs() < 1e-9, "{}", o.t);
}

#[test]
fn a_zero_at_the_start_does_not_fire() {
    let rhs = |_t: f64, y: &V2| V2::new(y[1], -9.8);
    let g = |_t: f64, y: &V2| y[0];
    let ev = [Event {
        g: &g,
        direction: Direction::Either,
    }];
    let s = Settings {
        rtol: 1e-10,
        atol: V2::repeat(1e-10),
        offset: nalgebra::SVector::zeros(),
        relative: nalgebra::SVector::repeat(1.0),
        step_s: 0.0,
        max_step_s: 1.0,
        min_step_s: 1e-12,
        max_steps: 100_000,
    };
    let mut st = Stats::default();
    let o = integrate::dopri5(
        &rhs,
        0.0,
        V2::new(0.0, 49.0),
        100.0,
        &ev,
        &s,
        &mut NoObserver,
        &mut st,
    )
    .expect("ok");
    assert_eq!(o.event, Some(0));
    assert!(
        (o.t - 10.0).abs() < 1e-9,
        "lands at 2 v0 / g = 10 s, got {}",
        o.t
    );
}

#[test]
fn failures_are_values() {
    // Blow-up: y' = y^2 from 1 reaches infinity at t = 1.
    let rhs = |_t: f64, y: &SVector<f64, 1>| SVector::<f64, 1>::new(y[0] * y[0]);
    let s = Settings {
        rtol: 1e-8,
        atol: SVector::<f64, 1>::repeat(1e-8),
        offset: nalgebra::SVector::zeros(),
        relative: nalgebra::SVector::repeat(1.0),
        step_s: 0.0,
        max_step_s: 1.0,
        min_step_s: 1e-9,
        max_steps: 100_000,
    };
    let mut st = Stats::default();
    let r = integrate::dopri5(
        &rhs,
        0.0,
        SVector::<f64, 1>::new(1.0),
        2.0,
        &[],
        &s,
        &mut NoObserver,
        &mut st,
    );
    assert!(r.is_err(), "{r:?}");
    let few = Settings { max_steps: 5, ..s };
    let r = integrate::dopri5(
        &oscillator_1,
        0.0,
        SVector::<f64, 1>::new(1.0),
        1e6,
        &[],
        &few,
        &mut NoObserver,
        &mut st,
    );
    assert!(
        matches!(r, Err(integrate::IntegrationError::MaxSteps { .. })),
        "{r:?}"
    );
}

fn oscillator_1(t: f64, _y: &SVector<f64, 1>) -> SVector<f64, 1> {
    SVector::<f64, 1>::new(t.sin())
}

struct NodeCheck {
    last_end: Option<(f64, V2)>,
    worst_node: f64,
    worst_interior: f64,
}

impl StepObserver<2> for NodeCheck {
    fn on_step<D: Dense<2>>(&mut self, step: &D) {
        let (t0, t1) = (step.t_start(), step.t_end());
        if let Some((t, y)) = self.last_end {
            assert_eq!(t, t0);
            self.worst_node = self.worst_node.max((step.eval(t0) - y).norm());
        }
        for k in 1..4 {
            let t = t0 + (t1 - t0) * k as f64 / 4.0;
            let exact = V2::new(t.cos(), -t.sin());
            self.worst_interior = self.worst_interior.max((step.eval(t) - exact).norm());
        }
        self.last_end = Some((t1, step.eval(t1)));
    }
}

proptest! {
    #[test]
    fn dense_output_matches_the_steps(rtol_exp in 6.0..11.0f64, t_end in 1.0..30.0f64) {
        let rtol = 10f64.powf(-rtol_exp);
        let s = Settings { rtol, atol: V2::repeat(rtol), offset: nalgebra::SVector::zeros(),
        relative: nalgebra::SVector::repeat(1.0), step_s: 0.0, max_step_s: 5.0, min_step_s: 1e-12, max_steps: 1_000_000 };
        let mut obs = NodeCheck { last_end: None, worst_node: 0.0, worst_interior: 0.0 };
        let mut st = Stats::default();
        let o = integrate::dopri5(&oscillator, 0.0, V2::new(1.0, 0.0), t_end, &[], &s, &mut obs, &mut st).expect("ok");
        prop_assert!(obs.worst_node < 1e-14);
        if let Some((t, y)) = obs.last_end {
            prop_assert_eq!(t, o.t);
            prop_assert!((y - o.y).norm() < 1e-14);
        }
        // Interior error of the order-4 interpolant stays within a small multiple of the tolerance:
        // at most 0.47 rtol t_end over a grid of rtol 1e-6..1e-11 and t_end 1..30 s.
        prop_assert!(obs.worst_interior < 5.0 * rtol * t_end.max(1.0), "{} at rtol {}", obs.worst_interior, rtol);
    }
}
