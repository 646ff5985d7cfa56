//! The problem format's version and the fields renamed or removed since the first release: a
//! file of an earlier release that names one is refused with the new name and what changed, not
//! only "unknown field".
//!
//! Format 1: every release before the format carried a number. Format 2 (this one): dispersions
//! name what they draw (`uniform` became `uniform_offset`, and `uniform_value` draws the value
//! itself). A file may state `"format": N`; one newer than [`FORMAT_VERSION`] is refused.

/// The problem format this build reads and writes.
pub const FORMAT_VERSION: u32 = 2;

/// A renamed or removed field.
pub struct Renamed {
    /// The old field's path, `N` for any index (`dispersions.N.uniform`).
    pub old: &'static str,
    /// What to write instead.
    pub new: &'static str,
    /// What changed with it, if anything.
    pub note: &'static str,
}

/// Every field renamed or removed since the first release, oldest first.
pub const RENAMED: &[Renamed] = &[
    Renamed {
        old: "stop.orbit_perigee_floor_m",
        new: "stop.orbit_floor_m",
        note: "and its meaning: a bound insertion orbit lasts when its lowest altitude over the \
               first revolution, flown with drag, is at least this (default 150 km); the old \
               field bounded the osculating perigee (default 100 km)",
    },
    Renamed {
        old: "dispersions.N.uniform",
        new: "dispersions.N.uniform_offset",
        note: "format 2: the same draw, an offset added to the nominal value; \
               `uniform_value` draws the value itself",
    },
];

/// The migration hint for an unknown field at dotted `path`, if it is a renamed one.
pub fn hint(path: &str) -> Option<String> {
    let general = generalise(path);
    RENAMED.iter().find(|r| r.old == general).map(|r| {
        let new = specialise(r.new, path);
        let note = if r.note.is_empty() {
            String::new()
        } else {
            format!(" ({})", r.note)
        };
        format!("renamed: `{path}` is `{new}` since an earlier release{note}")
    })
}

/// `path` with every index replaced by `N`.
fn generalise(path: &str) -> String {
    path.split('.')
        .map(|p| {
            if p.chars().all(|c| c.is_ascii_digit()) && !p.is_empty() {
                "N"
            } else {
                p
            }
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// `pattern` with its `N`s replaced by the indices of `path`, in order.
fn specialise(pattern: &str, path: &str) -> String {
    let mut indices = path
        .split('.')
        .filter(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_digit()));
    pattern
        .split('.')
        .map(|p| {
            if p == "N" {
                indices.next().unwrap_or("N").to_string()
            } else {
                p.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(".")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_renamed_field_is_named_with_its_indices() {
        let h = hint("dispersions.3.uniform").expect("a hint");
        assert!(h.contains("`dispersions.3.uniform_offset`"), "{h}");
        assert!(hint("stop.orbit_perigee_floor_m")
            .expect("a hint")
            .contains("`stop.orbit_floor_m`"));
        assert_eq!(hint("vehicle.stages.0.colour"), None);
    }
}
