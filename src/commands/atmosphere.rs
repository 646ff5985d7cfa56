//! `ascent atmosphere`: a model tabulated as CSV.

use super::CommandError;
use crate::atmosphere::{Atmosphere, AtmosphereKind, AtmosphereModel};

/// `ascent atmosphere`: a CSV table of the model on stdout.
pub fn atmosphere(
    kind: AtmosphereKind,
    from_km: f64,
    to_km: f64,
    step_km: f64,
) -> Result<String, CommandError> {
    if !(from_km.is_finite() && to_km.is_finite() && step_km.is_finite()) {
        return Err(CommandError::Input(
            "--from-km, --to-km and --step-km must be finite numbers".into(),
        ));
    }
    if step_km <= 0.0 {
        return Err(CommandError::Input(format!(
            "--step-km: found {step_km}; allowed: above 0"
        )));
    }
    if to_km < from_km {
        return Err(CommandError::Input(format!(
            "--to-km ({to_km}) is below --from-km ({from_km}); allowed: --to-km >= --from-km"
        )));
    }
    let n = ((to_km - from_km) / step_km + 1e-9).floor() as u64 + 1;
    if n > 10_000_000 {
        return Err(CommandError::Input(format!(
            "{n} rows requested; allowed: at most 10,000,000 (raise --step-km)"
        )));
    }
    let model = AtmosphereModel::new(kind, None);
    let mut out = String::from(
        "altitude_m,temperature_k,pressure_pa,density_kg_m3,speed_of_sound_m_s,viscosity_pa_s\n",
    );
    for i in 0..n {
        let h = (from_km + i as f64 * step_km) * 1000.0;
        let a = model.at(h);
        out.push_str(&format!(
            "{h},{},{:e},{:e},{},{:e}\n",
            a.temperature_k, a.pressure_pa, a.density_kg_m3, a.speed_of_sound_m_s, a.viscosity_pa_s
        ));
    }
    Ok(out)
}
