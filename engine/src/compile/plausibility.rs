//! Warnings for values that are legal but implausible for a railway vehicle: printed by
//! `engine check` and `engine run`, never fatal.
//!
//! The ranges are deliberately wide, so that only a value typed in the wrong unit (a car
//! body of 32 kg written in tonnes, an inertia in t·m²) or a forgotten piece of the model
//! trips them. A body's role is read from the model: a wheelset is a body that a
//! `wheel_rail` element rolls; a car body or a bogie frame is recognised by its name (its
//! last segment contains `carbody`/`car_body` or is `body`; contains `frame` or `bogie`).
//! Ranges, from the vehicles of docs/sources.md and common railway data:
//! - wheelset: 300 kg – 10 t (a freight wheelset ≈ 1.2 t, a passenger one ≈ 1.5–2 t
//!   ([Touati 2018] 2 t), a locomotive's with its drive up to ≈ 5 t); radius of gyration in
//!   roll and yaw 0.3–1.5 m (half the wheel base is ≈ 0.75 m), in spin 0.1–0.6 m (the
//!   wheel radius is 0.3–0.6 m);
//! - bogie frame: 300 kg – 20 t ([Iwnicki 1998] 2.6 t); radii of gyration 0.2–3 m;
//! - car body: 3 t – 150 t ([Iwnicki 1998] 32 t; a loaded freight wagon below ≈ 100 t);
//!   radius of gyration in roll 0.3–5 m, in pitch and yaw 1–25 m (a body of length L has
//!   ≈ L/√12);
//! - any other body: 0.1 kg – 500 t, radii of gyration 1 mm – 50 m.

use std::collections::HashSet;

use crate::diag::{Diagnostic, Location};
use crate::model::Body;

use super::flatten::FlatBody;

/// What a body is in the vehicle, for the plausible ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    Wheelset,
    Frame,
    CarBody,
    Other,
}

impl Role {
    fn of(name: &str, rolled: bool) -> Self {
        let last = name.rsplit('.').next().unwrap_or(name).to_ascii_lowercase();
        if rolled {
            Role::Wheelset
        } else if last.contains("carbody") || last.contains("car_body") || last == "body" {
            Role::CarBody
        } else if last.contains("frame") || last.contains("bogie") {
            Role::Frame
        } else {
            Role::Other
        }
    }

    fn words(self) -> &'static str {
        match self {
            Role::Wheelset => "a wheelset",
            Role::Frame => "a bogie frame",
            Role::CarBody => "a car body",
            Role::Other => "a vehicle body",
        }
    }

    /// Plausible mass [kg].
    fn mass(self) -> (f64, f64) {
        match self {
            Role::Wheelset => (300.0, 10e3),
            Role::Frame => (300.0, 20e3),
            Role::CarBody => (3e3, 150e3),
            Role::Other => (0.1, 500e3),
        }
    }

    /// Plausible radius of gyration [m] about the body's x, y and z axes.
    fn gyration(self) -> [(f64, f64); 3] {
        match self {
            Role::Wheelset => [(0.3, 1.5), (0.1, 0.6), (0.3, 1.5)],
            Role::Frame => [(0.2, 3.0); 3],
            Role::CarBody => [(0.3, 5.0), (1.0, 25.0), (1.0, 25.0)],
            Role::Other => [(1e-3, 50.0); 3],
        }
    }
}

/// Warnings on the bodies of a compiled model. `rolled`: the bodies a wheel–rail element
/// rolls on the rails.
pub(super) fn body_warnings(
    bodies: &[Body],
    flat: &[FlatBody],
    rolled: &HashSet<usize>,
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (b, fb) in bodies.iter().zip(flat) {
        let is_rolled = rolled.contains(&b.id.index());
        let role = Role::of(&b.name, is_rolled);
        let (lo, hi) = role.mass();
        if !(lo..=hi).contains(&b.mass) {
            out.push(Diagnostic::new(
                fb.spec.mass.loc.clone(),
                format!(
                    "body '{}' has a mass of {} kg, outside {lo}–{hi} kg for {} (masses are in kg)",
                    b.name,
                    b.mass,
                    role.words()
                ),
            ));
        }
        let loc = fb
            .spec
            .inertia
            .as_ref()
            .map_or_else(|| fb.spec.loc.clone(), |i| i.loc.clone());
        for (k, (axis, (lo, hi))) in ["x (roll)", "y (pitch)", "z (yaw)"]
            .iter()
            .zip(role.gyration())
            .enumerate()
        {
            let i = b.inertia[k][k];
            // a zero inertia about a fixed coordinate is a modelling choice, not a typo
            if i == 0.0 {
                continue;
            }
            let r = (i / b.mass).sqrt();
            if !(lo..=hi).contains(&r) {
                out.push(Diagnostic::new(
                    loc.clone(),
                    format!(
                        "body '{}' has an inertia of {i} kg m² about {axis}: a radius of gyration \
                         of {r:.3} m, outside {lo}–{hi} m for {} (inertias are in kg m²)",
                        b.name,
                        role.words()
                    ),
                ));
            }
        }
        if fb.spec.spin.is_some() && b.spin != 0.0 && !is_rolled {
            out.push(Diagnostic::new(
                fb.spec
                    .spin
                    .as_ref()
                    .map_or(Location::None, |s| s.loc.clone()),
                format!(
                    "body '{}' spins at {:.4} rad/s but no wheel_rail element rolls it on the \
                     rails: its gyroscopic moments act without contact forces",
                    b.name, b.spin
                ),
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roles_from_names_and_contact() {
        assert_eq!(Role::of("front.ws1", true), Role::Wheelset);
        assert_eq!(Role::of("car1.carbody", false), Role::CarBody);
        assert_eq!(Role::of("body", false), Role::CarBody);
        assert_eq!(Role::of("rear.frame", false), Role::Frame);
        assert_eq!(Role::of("bogie", false), Role::Frame);
        assert_eq!(Role::of("axlebox", false), Role::Other);
        // a car body of 32 kg (tonnes typed as kg) is out, 32 t is in
        let (lo, hi) = Role::CarBody.mass();
        assert!(!(lo..=hi).contains(&32.0) && (lo..=hi).contains(&32e3));
    }
}
