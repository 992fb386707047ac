//! What both writers spell alike: the names a model file accepts, and the fields of an
//! element, of the simulation settings and of the track, as (key, value) pairs.

use crate::spec::{
    DirectionSpec, ElementKindSpec, ElementSpec, ExprSrc, Spanned, Spec, StartKind,
    TrackSourceSpec, Vec3Src,
};

pub(super) fn is_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
        && !s.ends_with('.')
        && !s.contains("..")
}

pub(super) fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The key–value fields of an element, in the order both writers use.
pub(super) enum Field {
    Expr(ExprSrc),
    Vec3(Vec3Src),
    Text(String),
    Bool(bool),
    Direction(String, Option<Vec3Src>),
    Table(Vec<[ExprSrc; 2]>),
    Pair([ExprSrc; 2]),
    Frame(Vec<(&'static str, ExprSrc)>),
}

pub(super) fn element_fields(e: &ElementSpec) -> Vec<(&'static str, Field)> {
    let mut f: Vec<(&'static str, Field)> = Vec::new();
    let dir = |d: &DirectionSpec| match d {
        DirectionSpec::Axis(a) => Field::Direction(a.value.name().to_string(), None),
        DirectionSpec::Vector(v) => Field::Direction(String::new(), Some(v.clone())),
    };
    match &e.kind {
        ElementKindSpec::SpringDamper {
            stiffness,
            damping,
            rotational_stiffness,
            rotational_damping,
            preload,
            frame,
        } => {
            for (k, v) in [
                ("stiffness", stiffness),
                ("damping", damping),
                ("rotational_stiffness", rotational_stiffness),
                ("rotational_damping", rotational_damping),
                ("preload", preload),
            ] {
                if let Some(v) = v {
                    f.push((k, Field::Vec3(v.clone())));
                }
            }
            if let Some(fr) = frame {
                let mut angles = Vec::new();
                for (k, v) in [("roll", &fr.roll), ("pitch", &fr.pitch), ("yaw", &fr.yaw)] {
                    if let Some(v) = v {
                        angles.push((k, v.clone()));
                    }
                }
                f.push(("frame", Field::Frame(angles)));
            }
        }
        ElementKindSpec::SeriesSpringDamper {
            direction,
            stiffness,
            damping,
        } => {
            f.push(("direction", dir(direction)));
            f.push(("stiffness", Field::Expr(stiffness.clone())));
            f.push(("damping", Field::Expr(damping.clone())));
        }
        ElementKindSpec::BumpStop {
            direction,
            clearance,
            table,
            stiffness,
        } => {
            f.push(("direction", dir(direction)));
            f.push(("clearance", Field::Expr(clearance.clone())));
            if let Some(t) = table {
                f.push(("table", Field::Table(t.value.clone())));
            }
            if let Some(s) = stiffness {
                f.push(("stiffness", Field::Expr(s.clone())));
            }
        }
        ElementKindSpec::Torsion {
            axis,
            stiffness,
            damping,
        } => {
            f.push(("axis", Field::Text(axis.value.name().to_string())));
            f.push(("stiffness", Field::Expr(stiffness.clone())));
            if let Some(d) = damping {
                f.push(("damping", Field::Expr(d.clone())));
            }
        }
        ElementKindSpec::ForceLaw { direction, force } => {
            f.push(("direction", dir(direction)));
            f.push(("force", Field::Expr(force.clone())));
        }
        ElementKindSpec::Friction(fr) => {
            f.push(("direction", dir(&fr.direction)));
            let ex = |f: &mut Vec<(&'static str, Field)>, k: &'static str, v: &Option<ExprSrc>| {
                if let Some(v) = v {
                    f.push((k, Field::Expr(v.clone())));
                }
            };
            ex(&mut f, "slip_force", &fr.slip_force);
            ex(&mut f, "friction", &fr.friction);
            if let Some(d) = &fr.normal_direction {
                f.push(("normal_direction", dir(d)));
            }
            ex(&mut f, "normal_stiffness", &fr.normal_stiffness);
            ex(&mut f, "normal_preload", &fr.normal_preload);
            f.push(("stick_stiffness", Field::Expr(fr.stick_stiffness.clone())));
        }
        ElementKindSpec::Tabulated(t) => {
            f.push(("direction", dir(&t.direction)));
            for (k, v) in [
                ("force_deflection", &t.force_deflection),
                ("unloading", &t.unloading),
                ("force_velocity", &t.force_velocity),
            ] {
                if let Some(v) = v {
                    f.push((k, Field::Table(v.value.clone())));
                }
            }
            if let Some(v) = &t.stick_stiffness {
                f.push(("stick_stiffness", Field::Expr(v.clone())));
            }
        }
        ElementKindSpec::AirSpring(a) => {
            if let Some(d) = &a.direction {
                f.push(("direction", dir(d)));
            }
            if let Some(v) = &a.area_stiffness {
                f.push(("area_stiffness", Field::Expr(v.clone())));
            }
            f.push(("bag_stiffness", Field::Expr(a.bag_stiffness.clone())));
            for (k, v) in [
                ("reservoir_stiffness", &a.reservoir_stiffness),
                ("orifice_damping", &a.orifice_damping),
                ("shear_stiffness", &a.shear_stiffness),
            ] {
                if let Some(v) = v {
                    f.push((k, Field::Expr(v.clone())));
                }
            }
            if let Some(p) = &a.preload {
                f.push(("preload", Field::Vec3(p.clone())));
            }
        }
        ElementKindSpec::WheelRail(w) => {
            let text =
                |s: &Option<Spanned<String>>| s.as_ref().map(|v| Field::Text(v.value.clone()));
            let pair = |f: &mut Vec<(&'static str, Field)>,
                        one: &'static str,
                        l: &'static str,
                        r: &'static str,
                        v: &[Option<Spanned<String>>; 2]| {
                match (&v[0], &v[1]) {
                    (Some(a), Some(b)) if a.value == b.value => {
                        f.push((one, Field::Text(a.value.clone())));
                    }
                    _ => {
                        if let Some(a) = &v[0] {
                            f.push((l, Field::Text(a.value.clone())));
                        }
                        if let Some(b) = &v[1] {
                            f.push((r, Field::Text(b.value.clone())));
                        }
                    }
                }
            };
            pair(&mut f, "wheel", "wheel_left", "wheel_right", &w.wheel);
            pair(&mut f, "rail", "rail_left", "rail_right", &w.rail);
            if let Some(t) = text(&w.table) {
                f.push(("contact_table", t));
            }
            if let Some(t) = text(&w.inclination) {
                f.push(("inclination", t));
            }
            let ex = |f: &mut Vec<(&'static str, Field)>, k: &'static str, v: &Option<ExprSrc>| {
                if let Some(v) = v {
                    f.push((k, Field::Expr(v.clone())));
                }
            };
            ex(&mut f, "gauge", &w.gauge);
            ex(&mut f, "flange_back", &w.flange_back);
            match (&w.radius[0], &w.radius[1]) {
                (Some(a), Some(b)) if a.text == b.text => {
                    f.push(("radius", Field::Expr(a.clone())));
                }
                (l, r) => {
                    ex(&mut f, "radius_left", l);
                    ex(&mut f, "radius_right", r);
                }
            }
            if let Some(r) = &w.roll {
                f.push(("roll", Field::Bool(r.value)));
            }
            ex(&mut f, "y_max", &w.y_max);
            ex(&mut f, "y_step", &w.y_step);
            if let Some(t) = text(&w.creep) {
                f.push(("creep", t));
            }
            ex(&mut f, "friction", &w.friction);
            if let Some(t) = text(&w.normal) {
                f.push(("normal", t));
            }
            ex(&mut f, "young", &w.young);
            ex(&mut f, "poisson", &w.poisson);
            ex(&mut f, "shear", &w.shear);
            if let Some(t) = text(&w.derailment) {
                f.push(("derailment", t));
            }
            if let Some(s) = &w.stop_on_lift_off {
                f.push(("stop_on_lift_off", Field::Bool(s.value)));
            }
            ex(&mut f, "normal_damping", &w.normal_damping);
            ex(&mut f, "creep_scale", &w.creep_scale);
        }
    }
    f
}

pub(super) fn simulation_fields(spec: &Spec) -> Vec<(&'static str, Field)> {
    let s = &spec.simulation;
    let mut f = Vec::new();
    let ex = |k: &'static str, v: &Option<ExprSrc>, f: &mut Vec<(&'static str, Field)>| {
        if let Some(v) = v {
            f.push((k, Field::Expr(v.clone())));
        }
    };
    ex("duration", &s.duration, &mut f);
    ex("output_rate", &s.output_rate, &mut f);
    if let Some(i) = &s.integrator {
        f.push(("integrator", Field::Text(i.value.clone())));
    }
    ex("rtol", &s.rtol, &mut f);
    ex("atol", &s.atol, &mut f);
    ex("max_step", &s.max_step, &mut f);
    if let Some(st) = &s.start {
        let name = match st.value {
            StartKind::Equilibrium => "equilibrium",
            StartKind::Nominal => "nominal",
        };
        f.push(("start", Field::Direction(name.to_string(), None)));
    }
    f
}

pub(super) fn track_fields(spec: &Spec) -> Option<Vec<(&'static str, Field)>> {
    let t = spec.track.as_ref()?;
    let mut f = Vec::new();
    let ex = |k: &'static str, v: &Option<ExprSrc>, f: &mut Vec<(&'static str, Field)>| {
        if let Some(v) = v {
            f.push((k, Field::Expr(v.clone())));
        }
    };
    match &t.source {
        TrackSourceSpec::Record(r) => f.push(("record", Field::Text(r.value.clone()))),
        TrackSourceSpec::Spectrum {
            name,
            table,
            seed,
            length,
            dx,
            band,
        } => {
            if let Some(n) = name {
                f.push(("spectrum", Field::Text(n.value.clone())));
            }
            if let Some(n) = table {
                f.push(("spectrum_table", Field::Text(n.value.clone())));
            }
            ex("seed", seed, &mut f);
            ex("length", length, &mut f);
            ex("dx", dx, &mut f);
            if let Some(b) = band {
                f.push(("band", Field::Pair(b.value.clone())));
            }
        }
    }
    ex("start", &t.start, &mut f);
    ex("taper", &t.taper, &mut f);
    ex("run_in", &t.run_in, &mut f);
    ex("half_base", &t.half_base, &mut f);
    Some(f)
}
