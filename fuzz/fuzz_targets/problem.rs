//! Parse, validate and fly arbitrary problem files: nothing may panic, and every accepted problem
//! flies to a status within a bounded number of steps.
#![no_main]

use ascent::flight::{fly_with, FlyOptions};
use ascent::problem;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(value) = problem::parse_json(text, "fuzz") else { return };
    let Ok(mut p) = problem::from_value(&value, "fuzz") else { return };
    p.integrator.max_steps = p.integrator.max_steps.min(20_000);
    let options = FlyOptions { record: false, ..Default::default() };
    if let Ok(f) = fly_with(&p, &options) {
        assert!(f.final_time_s.is_finite());
    }
});
