//! Building force elements from their specification: values evaluated in the element's scope,
//! directions normalised, tables checked; every error points at the offending value.

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use crate::contact::command::{ProfileOptions, ProfileSource, parse_inclination, unknown_profile};
use crate::contact::creep_force::{ContactMechanics, CreepLaw, PolachParams};
use crate::contact::dytsi::{RsgeoTable, is_rsgeo_path};
use crate::contact::element::{NormalContact, TableColumns, WheelRail};
use crate::contact::fastsim::FastsimGrid;
use crate::contact::geometry::ContactGeometry;
use crate::contact::hertz::Material;
use crate::contact::table::{ContactTable, LateralGrid};
use crate::diag::{Error, Location};
use crate::expr::{Graph, TableFn, TableKind, lower, table::PiecewiseLinear};
use crate::mechanics::elements::{
    AirSpring, Attachment, BumpStop, ForceElement, ForceLaw, Friction, Hysteresis, NormalLoad,
    Reservoir, SeriesSpringDamper, SpringDamper, Tabulated, Torsion,
};
use crate::mechanics::{BodyId, BodyRef};
use crate::model::{Body, CoordKind};
use crate::spec::{
    AirSpringSpec, AttachSpec, DirectionSpec, ElementKindSpec, ExprSrc, FrameSpec, FrictionSpec,
    Spanned, TableSpec, TabulatedSpec, Vec3Src, WheelRailSpec,
};

use super::flatten::FlatElement;
use super::scope::{ScopeId, Scopes};

pub(super) struct Ctx<'a> {
    pub scopes: &'a Scopes,
    pub body_ids: &'a HashMap<String, BodyId>,
    pub bodies: &'a [Body],
    pub speed: f64,
    /// Number of degrees of freedom (velocities follow the positions in the state).
    pub ndof: usize,
    /// Directory of the model file, against which data-file paths are resolved.
    pub model_dir: PathBuf,
    /// Contact tables already computed, by set-up (wheelsets of one vehicle share them).
    pub tables: RefCell<HashMap<String, TableColumns>>,
}

impl Ctx<'_> {
    fn num(&self, scope: ScopeId, e: &ExprSrc) -> Result<f64, Error> {
        self.scopes.eval(scope, e)
    }

    fn nonneg(&self, scope: ScopeId, e: &ExprSrc, what: &str) -> Result<f64, Error> {
        let v = self.num(scope, e)?;
        if v < 0.0 {
            return Err(Error::input(
                e.loc.clone(),
                format!("{what} must not be negative (found {v})"),
            ));
        }
        Ok(v)
    }

    fn positive(&self, scope: ScopeId, e: &ExprSrc, what: &str) -> Result<f64, Error> {
        let v = self.num(scope, e)?;
        if v <= 0.0 {
            return Err(Error::input(
                e.loc.clone(),
                format!("{what} must be positive (found {v})"),
            ));
        }
        Ok(v)
    }

    fn vec3(
        &self,
        scope: ScopeId,
        v: Option<&Vec3Src>,
        nonneg: Option<&str>,
    ) -> Result<[f64; 3], Error> {
        let Some(v) = v else { return Ok([0.0; 3]) };
        let mut out = [0.0; 3];
        for (k, e) in v.value.iter().enumerate() {
            out[k] = match nonneg {
                Some(what) => self.nonneg(scope, e, what)?,
                None => self.num(scope, e)?,
            };
        }
        Ok(out)
    }

    fn attachment(
        &self,
        flat: &FlatElement,
        a: &AttachSpec,
        resolved: Option<&String>,
    ) -> Result<Attachment, Error> {
        let body = match resolved {
            None => BodyRef::Ground,
            Some(name) => BodyRef::Body(self.body_ids[name]),
        };
        let mut r = self.vec3(flat.scope, a.at.as_ref(), None)?;
        if body == BodyRef::Ground && a.at.is_some() {
            // a ground point written inside a template moves with the template
            for k in 0..3 {
                r[k] += flat.offset[k];
            }
        }
        Ok(Attachment { body, r })
    }

    fn direction(&self, scope: ScopeId, d: &DirectionSpec) -> Result<[f64; 3], Error> {
        match d {
            DirectionSpec::Axis(a) => {
                let mut u = [0.0; 3];
                u[a.value.index()] = 1.0;
                Ok(u)
            }
            DirectionSpec::Vector(v) => {
                let u = self.vec3(scope, Some(v), None)?;
                let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
                if n == 0.0 || !n.is_finite() {
                    return Err(Error::input(
                        v.loc.clone(),
                        "direction must be a non-zero vector",
                    ));
                }
                Ok([u[0] / n, u[1] / n, u[2] / n])
            }
        }
    }

    /// Element axes (columns) from yaw–pitch–roll angles: R = Rz(ψ) Ry(θ) Rx(φ).
    fn frame(&self, scope: ScopeId, f: Option<&FrameSpec>) -> Result<[[f64; 3]; 3], Error> {
        let Some(f) = f else {
            return Ok([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        };
        let phi = self.scopes.eval_or(scope, f.roll.as_ref(), 0.0)?;
        let theta = self.scopes.eval_or(scope, f.pitch.as_ref(), 0.0)?;
        let psi = self.scopes.eval_or(scope, f.yaw.as_ref(), 0.0)?;
        let r = nalgebra::Rotation3::from_euler_angles(phi, theta, psi);
        let m = r.matrix();
        Ok(std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])))
    }

    pub fn build(&self, flat: &FlatElement) -> Result<Box<dyn ForceElement>, Error> {
        let s = flat.scope;
        let from = self.attachment(flat, &flat.spec.from, flat.from.as_ref())?;
        let to = self.attachment(flat, &flat.spec.to, flat.to.as_ref())?;
        let name = flat.name.clone();
        Ok(match &flat.spec.kind {
            ElementKindSpec::SpringDamper {
                stiffness,
                damping,
                rotational_stiffness,
                rotational_damping,
                preload,
                frame,
            } => {
                if stiffness.is_none()
                    && damping.is_none()
                    && rotational_stiffness.is_none()
                    && rotational_damping.is_none()
                {
                    return Err(Error::input(
                        flat.spec.loc.clone(),
                        format!("spring_damper '{name}' needs a stiffness or a damping"),
                    ));
                }
                Box::new(SpringDamper {
                    name,
                    from,
                    to,
                    frame: self.frame(s, frame.as_ref())?,
                    stiffness: self.vec3(s, stiffness.as_ref(), None)?,
                    damping: self.vec3(s, damping.as_ref(), Some("damping"))?,
                    rotational_stiffness: self.vec3(s, rotational_stiffness.as_ref(), None)?,
                    rotational_damping: self.vec3(
                        s,
                        rotational_damping.as_ref(),
                        Some("damping"),
                    )?,
                    preload: self.vec3(s, preload.as_ref(), None)?,
                })
            }
            ElementKindSpec::SeriesSpringDamper {
                direction,
                stiffness,
                damping,
            } => Box::new(SeriesSpringDamper {
                name,
                from,
                to,
                direction: self.direction(s, direction)?,
                stiffness: self.positive(
                    s,
                    stiffness,
                    "the stiffness of a series spring–damper",
                )?,
                damping: self.positive(s, damping, "the damping of a series spring–damper")?,
            }),
            ElementKindSpec::BumpStop {
                direction,
                clearance,
                table,
                stiffness,
            } => {
                let clearance = self.nonneg(s, clearance, "clearance")?;
                let (x, y, points) = if let Some(t) = table {
                    let mut x = Vec::new();
                    let mut y = Vec::new();
                    for row in &t.value {
                        x.push(self.num(s, &row[0])?);
                        y.push(self.num(s, &row[1])?);
                    }
                    for k in 0..x.len() {
                        if x[k] < 0.0 || (k > 0 && x[k] <= x[k - 1]) {
                            return Err(Error::input(
                                t.value[k][0].loc.clone(),
                                "bump-stop table compressions must be ≥ 0 and increase strictly",
                            ));
                        }
                    }
                    if x.is_empty() {
                        return Err(Error::input(t.loc.clone(), "bump-stop table is empty"));
                    }
                    let n = x.len();
                    if x[0] > 0.0 {
                        // the force starts from zero at the end of the free play
                        x.insert(0, 0.0);
                        y.insert(0, 0.0);
                    } else if y[0] != 0.0 {
                        return Err(Error::input(
                            t.value[0][1].loc.clone(),
                            "bump-stop force must be 0 at zero compression",
                        ));
                    }
                    if x.len() < 2 {
                        return Err(Error::input(
                            t.loc.clone(),
                            "bump-stop table needs a point beyond 0",
                        ));
                    }
                    (x, y, n)
                } else {
                    let k = self.positive(
                        s,
                        stiffness
                            .as_ref()
                            .expect("loader requires table or stiffness"),
                        "bump-stop stiffness",
                    )?;
                    (vec![0.0, 1.0], vec![0.0, k], 2)
                };
                Box::new(BumpStop {
                    table: Arc::new(PiecewiseLinear::new(format!("{name}.table"), x, y)),
                    name,
                    from,
                    to,
                    direction: self.direction(s, direction)?,
                    clearance,
                    points,
                })
            }
            ElementKindSpec::Torsion {
                axis,
                stiffness,
                damping,
            } => Box::new(Torsion {
                name,
                from,
                to,
                axis: axis.value,
                stiffness: self.num(s, stiffness)?,
                damping: match damping {
                    Some(d) => self.nonneg(s, d, "damping")?,
                    None => 0.0,
                },
            }),
            ElementKindSpec::WheelRail(w) => self.wheel_rail(flat, w)?,
            ElementKindSpec::Friction(fr) => self.friction(flat, from, to, fr)?,
            ElementKindSpec::Tabulated(t) => self.tabulated(flat, from, to, t)?,
            ElementKindSpec::AirSpring(a) => self.air_spring(flat, from, to, a)?,
            ElementKindSpec::ForceLaw { direction, force } => {
                let builder = self.force_law(s, force)?;
                Box::new(ForceLaw {
                    name,
                    from,
                    to,
                    direction: self.direction(s, direction)?,
                    text: force.text.clone(),
                    law: builder,
                })
            }
        })
    }

    /// A piecewise-linear curve from table rows: at least two points, abscissae strictly
    /// increasing, every value finite.
    fn curve(
        &self,
        scope: ScopeId,
        t: &TableSpec,
        what: &str,
        name: String,
    ) -> Result<PiecewiseLinear, Error> {
        let mut x = Vec::with_capacity(t.value.len());
        let mut y = Vec::with_capacity(t.value.len());
        for row in &t.value {
            x.push(self.num(scope, &row[0])?);
            y.push(self.num(scope, &row[1])?);
        }
        if x.len() < 2 {
            return Err(Error::input(
                t.loc.clone(),
                format!(
                    "the {what} table needs at least two rows (found {})",
                    x.len()
                ),
            ));
        }
        for k in 1..x.len() {
            if x[k] <= x[k - 1] {
                return Err(Error::input(
                    t.value[k][0].loc.clone(),
                    format!(
                        "the {what} table's first column must increase strictly ({} after {})",
                        x[k],
                        x[k - 1]
                    ),
                ));
            }
        }
        Ok(PiecewiseLinear::new(name, x, y))
    }

    fn friction(
        &self,
        flat: &FlatElement,
        from: Attachment,
        to: Attachment,
        fr: &FrictionSpec,
    ) -> Result<Box<dyn ForceElement>, Error> {
        let s = flat.scope;
        let direction = self.direction(s, &fr.direction)?;
        let slip_force = match &fr.slip_force {
            Some(e) => self.nonneg(s, e, "the slip force")?,
            None => 0.0,
        };
        let coefficient = match &fr.friction {
            Some(e) => self.nonneg(s, e, "the friction coefficient")?,
            None => 0.0,
        };
        let normal = if fr.normal_stiffness.is_some() || fr.normal_preload.is_some() {
            if fr.friction.is_none() {
                let at = fr
                    .normal_stiffness
                    .as_ref()
                    .or(fr.normal_preload.as_ref())
                    .expect("one of them is given");
                return Err(Error::input(
                    at.loc.clone(),
                    format!(
                        "friction '{}' has a normal load but no friction coefficient \
                         ('friction: μ')",
                        flat.name
                    ),
                ));
            }
            Some(NormalLoad {
                direction: match &fr.normal_direction {
                    Some(d) => self.direction(s, d)?,
                    None => direction,
                },
                stiffness: self.scopes.eval_or(s, fr.normal_stiffness.as_ref(), 0.0)?,
                preload: self.scopes.eval_or(s, fr.normal_preload.as_ref(), 0.0)?,
            })
        } else {
            if let Some(d) = &fr.normal_direction {
                let loc = match d {
                    DirectionSpec::Axis(a) => a.loc.clone(),
                    DirectionSpec::Vector(v) => v.loc.clone(),
                };
                return Err(Error::input(
                    loc,
                    "normal_direction needs a normal load ('normal_preload' or \
                     'normal_stiffness')",
                ));
            }
            None
        };
        let stick_stiffness = self.positive(
            s,
            &fr.stick_stiffness,
            "the stick stiffness of a friction element",
        )?;
        let el = Friction {
            name: flat.name.clone(),
            from,
            to,
            direction,
            slip_force,
            coefficient,
            normal,
            stick_stiffness,
        };
        if el.nominal_slip_force() <= 0.0 {
            return Err(Error::input(
                flat.spec.loc.clone(),
                format!(
                    "friction '{}' has no slip force at its nominal position: give \
                     'slip_force' or a positive 'normal_preload' with 'friction'",
                    flat.name
                ),
            ));
        }
        Ok(Box::new(el))
    }

    fn tabulated(
        &self,
        flat: &FlatElement,
        from: Attachment,
        to: Attachment,
        t: &TabulatedSpec,
    ) -> Result<Box<dyn ForceElement>, Error> {
        let s = flat.scope;
        let name = &flat.name;
        if t.force_deflection.is_none() && t.force_velocity.is_none() {
            return Err(Error::input(
                flat.spec.loc.clone(),
                format!(
                    "tabulated '{name}' needs a 'force_deflection' or a 'force_velocity' table"
                ),
            ));
        }
        let mut points = [0; 3];
        let deflection = match &t.force_deflection {
            None => None,
            Some(tab) => {
                let c = self.curve(
                    s,
                    tab,
                    "force_deflection",
                    format!("{name}.force_deflection"),
                )?;
                points[0] = tab.value.len();
                Some(c)
            }
        };
        let hysteresis = match (&t.unloading, &deflection) {
            (None, _) => {
                if let Some(k) = &t.stick_stiffness {
                    return Err(Error::input(
                        k.loc.clone(),
                        "stick_stiffness is the transition between the loading and the \
                         unloading curve: it needs an 'unloading' table",
                    ));
                }
                None
            }
            (Some(tab), None) => {
                return Err(Error::input(
                    tab.loc.clone(),
                    "an unloading curve needs its loading curve ('force_deflection')",
                ));
            }
            (Some(tab), Some(up)) => {
                let low = self.curve(s, tab, "unloading", format!("{name}.unloading"))?;
                points[1] = tab.value.len();
                let Some(k) = &t.stick_stiffness else {
                    return Err(Error::input(
                        tab.loc.clone(),
                        format!(
                            "tabulated '{name}' with an unloading curve needs \
                             'stick_stiffness', the stiffness of the transition from one \
                             curve to the other [N/m]"
                        ),
                    ));
                };
                let stick_stiffness = self.positive(s, k, "the stick stiffness")?;
                // the loading curve must lie above the unloading curve at every breakpoint of
                // both (between breakpoints both are linear, so that covers the range)
                let mut min_half = f64::INFINITY;
                for (x, at) in up.points().chain(low.points()).map(|(x, _)| x).zip(
                    t.force_deflection
                        .as_ref()
                        .expect("given")
                        .value
                        .iter()
                        .chain(tab.value.iter()),
                ) {
                    let (fu, fl) = (up.eval(x, TableKind::Value), low.eval(x, TableKind::Value));
                    let half = 0.5 * (fu - fl);
                    if half <= 0.0 {
                        return Err(Error::input(
                            at[1].loc.clone(),
                            format!(
                                "the loading curve must lie above the unloading curve: at a \
                                 deflection of {x} m they give {fu} N and {fl} N"
                            ),
                        ));
                    }
                    min_half = min_half.min(half);
                }
                Some(Hysteresis {
                    unloading: Arc::new(low),
                    stick_stiffness,
                    min_half_width: min_half,
                })
            }
        };
        let velocity = match &t.force_velocity {
            None => None,
            Some(tab) => {
                points[2] = tab.value.len();
                Some(Arc::new(self.curve(
                    s,
                    tab,
                    "force_velocity",
                    format!("{name}.force_velocity"),
                )?))
            }
        };
        Ok(Box::new(Tabulated {
            name: name.clone(),
            from,
            to,
            direction: self.direction(s, &t.direction)?,
            deflection: deflection.map(Arc::new),
            hysteresis,
            velocity,
            points,
        }))
    }

    fn air_spring(
        &self,
        flat: &FlatElement,
        from: Attachment,
        to: Attachment,
        a: &AirSpringSpec,
    ) -> Result<Box<dyn ForceElement>, Error> {
        let s = flat.scope;
        let direction = match &a.direction {
            Some(d) => self.direction(s, d)?,
            None => [0.0, 0.0, 1.0],
        };
        let bag_stiffness = self.positive(s, &a.bag_stiffness, "the bag stiffness")?;
        let reservoir = match (&a.reservoir_stiffness, &a.orifice_damping) {
            (None, None) => None,
            (Some(k), Some(c)) => Some(Reservoir {
                stiffness: self.positive(s, k, "the reservoir stiffness")?,
                damping: self.positive(s, c, "the orifice damping")?,
            }),
            (Some(k), None) => {
                return Err(Error::input(
                    k.loc.clone(),
                    format!(
                        "air spring '{}' has a reservoir but no 'orifice_damping' between it \
                         and the bag [N s/m]",
                        flat.name
                    ),
                ));
            }
            (None, Some(c)) => {
                return Err(Error::input(
                    c.loc.clone(),
                    format!(
                        "air spring '{}' has an orifice but no 'reservoir_stiffness' behind it",
                        flat.name
                    ),
                ));
            }
        };
        let area_stiffness = self.scopes.eval_or(s, a.area_stiffness.as_ref(), 0.0)?;
        let el = AirSpring {
            name: flat.name.clone(),
            from,
            to,
            direction,
            area_stiffness,
            bag_stiffness,
            reservoir,
            shear_stiffness: match &a.shear_stiffness {
                Some(e) => self.nonneg(s, e, "the shear stiffness")?,
                None => 0.0,
            },
            preload: self.vec3(s, a.preload.as_ref(), None)?,
        };
        if el.static_stiffness() <= 0.0 || area_stiffness + bag_stiffness <= 0.0 {
            let at = a
                .area_stiffness
                .as_ref()
                .map_or(flat.spec.loc.clone(), |e| e.loc.clone());
            return Err(Error::input(
                at,
                format!(
                    "air spring '{}' has no positive axial stiffness (area {} N/m with the \
                     bag and reservoir {} N/m)",
                    flat.name,
                    area_stiffness,
                    el.static_stiffness() - area_stiffness
                ),
            ));
        }
        Ok(Box::new(el))
    }

    /// A file path from the model file, relative to the model's directory.
    fn data_path(&self, p: &str) -> PathBuf {
        let path = PathBuf::from(p);
        if path.is_absolute() {
            path
        } else {
            self.model_dir.join(path)
        }
    }

    fn wheel_rail(
        &self,
        flat: &FlatElement,
        w: &WheelRailSpec,
    ) -> Result<Box<dyn ForceElement>, Error> {
        let s = flat.scope;
        let name = flat.name.clone();
        let Some(ws_name) = flat.to.as_ref() else {
            return Err(Error::input(
                flat.spec.to.body.loc.clone(),
                "a wheel–rail element needs a wheelset body, not the ground",
            ));
        };
        let ws = self.body_ids[ws_name];
        let body = &self.bodies[ws.index()];
        let opt_pos = |e: Option<&ExprSrc>, default: f64, what: &str| -> Result<f64, Error> {
            match e {
                None => Ok(default),
                Some(e) => {
                    let v = self.num(s, e)?;
                    if !(v > 0.0 && v.is_finite()) {
                        return Err(Error::input(
                            e.loc.clone(),
                            format!("{what} must be positive (found {v})"),
                        ));
                    }
                    Ok(v)
                }
            }
        };
        // ---- contact geometry: a table file, or a table computed from profiles
        let columns = if let Some(t) = &w.table {
            for (field, present) in [
                ("wheel", w.wheel[0].is_some()),
                ("rail", w.rail[0].is_some()),
            ] {
                if present {
                    return Err(Error::input(
                        w.loc.clone(),
                        format!("give either 'contact_table' or '{field}' profiles, not both"),
                    ));
                }
            }
            let path = self.data_path(&t.value);
            let key = format!("file:{}", path.display());
            if let Some(c) = self.tables.borrow().get(&key) {
                c.clone()
            } else {
                // DYTSI's RSGEO table (`.dat`, geometry and contact mechanics), or a CSV
                // written by `engine contact`
                let c = if is_rsgeo_path(&path) {
                    RsgeoTable::read(&path)?.columns()
                } else {
                    TableColumns::new(&ContactTable::read_csv(&path)?)
                };
                self.tables.borrow_mut().insert(key, c.clone());
                c
            }
        } else {
            let profile = |p: &Option<Spanned<String>>,
                           what: &str|
             -> Result<ProfileSource, Error> {
                let Some(p) = p else {
                    return Err(Error::input(
                        w.loc.clone(),
                        format!(
                            "wheel_rail element '{name}' needs a '{what}' profile (or a 'contact_table')"
                        ),
                    ));
                };
                Ok(match ProfileSource::parse(&p.value) {
                    ProfileSource::File(f) => {
                        let path = self.data_path(&f.to_string_lossy());
                        if let Some(m) = unknown_profile(&p.value, &path, what) {
                            return Err(Error::input(p.loc.clone(), m));
                        }
                        ProfileSource::File(path)
                    }
                    named @ ProfileSource::Named(_) => named,
                })
            };
            let radius = |k: usize| -> Result<f64, Error> {
                match &w.radius[k] {
                    None => Err(Error::input(
                        w.loc.clone(),
                        format!(
                            "wheel_rail element '{name}' needs the nominal rolling 'radius' [m]"
                        ),
                    )),
                    Some(e) => {
                        let v = self.positive(s, e, "rolling radius")?;
                        if v > 2.0 {
                            return Err(Error::input(
                                e.loc.clone(),
                                format!(
                                    "rolling radius {v} m is implausible: the model file is in metres"
                                ),
                            ));
                        }
                        Ok(v)
                    }
                }
            };
            let inclination = match &w.inclination {
                None => {
                    return Err(Error::input(
                        w.loc.clone(),
                        format!(
                            "wheel_rail element '{name}' needs the rail 'inclination' (1:20, 1:40, none, ...)"
                        ),
                    ));
                }
                Some(i) => match parse_inclination(&i.value) {
                    Ok(v) => v,
                    // an expression in radians
                    Err(msg) => self
                        .num(
                            s,
                            &ExprSrc {
                                text: i.value.clone(),
                                loc: i.loc.clone(),
                            },
                        )
                        .map_err(|_| Error::input(i.loc.clone(), msg))?,
                },
            };
            let gauge = opt_pos(w.gauge.as_ref(), 1.435, "gauge")?;
            if gauge > 10.0 {
                return Err(Error::input(
                    w.gauge.as_ref().map_or(w.loc.clone(), |g| g.loc.clone()),
                    format!(
                        "gauge {gauge} is in metres in a model file: write {}",
                        gauge / 1000.0
                    ),
                ));
            }
            let flange_back = opt_pos(w.flange_back.as_ref(), 1.360, "flange-back spacing")?;
            let opts = ProfileOptions {
                wheel: [
                    profile(&w.wheel[0], "wheel")?,
                    profile(&w.wheel[1], "wheel")?,
                ],
                rail: [profile(&w.rail[0], "rail")?, profile(&w.rail[1], "rail")?],
                inclination,
                gauge: Some(gauge),
                flange_back,
                radius: [radius(0)?, radius(1)?],
                roll: w.roll.as_ref().is_none_or(|r| r.value),
                ..ProfileOptions::default()
            };
            let y_max = opt_pos(w.y_max.as_ref(), 0.015, "y_max")?;
            let y_step = opt_pos(w.y_step.as_ref(), 1e-4, "y_step")?;
            let key = format!("{opts:?} {y_max} {y_step}");
            if let Some(c) = self.tables.borrow().get(&key) {
                c.clone()
            } else {
                let at = |e: Error| match e {
                    Error::Input(d) if matches!(d.location, Location::None) => Error::input(
                        w.loc.clone(),
                        format!("in wheel_rail element '{name}': {}", d.message),
                    ),
                    other => other,
                };
                let setup = opts.setup().map_err(at)?;
                let geometry = ContactGeometry::new(&setup).map_err(at)?;
                let grid = LateralGrid::new(-y_max, y_max, y_step).map_err(at)?;
                let table = ContactTable::compute(&geometry, &grid).map_err(at)?;
                let c = TableColumns::new(&table);
                self.tables.borrow_mut().insert(key, c.clone());
                c
            }
        };
        // ---- mechanics
        let material = {
            let e = w
                .young
                .as_ref()
                .map(|x| self.positive(s, x, "Young's modulus"))
                .transpose()?;
            let nu = w.poisson.as_ref().map(|x| self.num(s, x)).transpose()?;
            let g = w
                .shear
                .as_ref()
                .map(|x| self.positive(s, x, "shear modulus"))
                .transpose()?;
            let r = match (e, nu, g) {
                (None, None, None) => Ok(Material::steel()),
                (Some(e), Some(nu), None) => Material::new(e, nu),
                (None, Some(nu), Some(g)) => Material::from_shear(g, nu),
                (Some(e), None, None) => Material::new(e, 0.3),
                _ => {
                    return Err(Error::input(
                        w.loc.clone(),
                        "give the material as 'young' and 'poisson', or 'shear' and 'poisson'",
                    ));
                }
            };
            r.map_err(|m| Error::input(w.loc.clone(), m.0))?
        };
        let creep_name = w
            .creep
            .as_ref()
            .map_or("kalker_linear", |c| c.value.as_str());
        let creep_forces = creep_name != "none";
        let (law, law_name) = match if creep_forces {
            creep_name
        } else {
            "kalker_linear"
        } {
            "kalker_linear" | "kalker" | "linear" => (CreepLaw::KalkerLinear, "Kalker linear"),
            "johnson_vermeulen" => (
                CreepLaw::JohnsonVermeulen,
                "Kalker linear with Johnson–Vermeulen saturation",
            ),
            "shen_hedrick_elkins" => (
                CreepLaw::ShenHedrickElkins,
                "Kalker linear with Shen–Hedrick–Elkins saturation",
            ),
            "fastsim" => (CreepLaw::Fastsim(FastsimGrid::default()), "FASTSIM"),
            "polach" => (CreepLaw::Polach(PolachParams::default()), "Polach"),
            other => {
                const LAWS: &[&str] = &[
                    "kalker_linear",
                    "johnson_vermeulen",
                    "shen_hedrick_elkins",
                    "fastsim",
                    "polach",
                    "none",
                ];
                let hint = crate::diag::closest(other, LAWS)
                    .map(|l| format!("; did you mean '{l}'?"))
                    .unwrap_or_default();
                return Err(Error::input(
                    w.creep.as_ref().map_or(w.loc.clone(), |c| c.loc.clone()),
                    format!(
                        "unknown creep law '{other}' (expected kalker_linear, johnson_vermeulen, shen_hedrick_elkins, fastsim, polach or none){hint}"
                    ),
                ));
            }
        };
        let saturated = creep_forces && !matches!(law, CreepLaw::KalkerLinear);
        let friction = match &w.friction {
            Some(f) => self.positive(s, f, "friction coefficient")?,
            None if saturated => {
                return Err(Error::input(
                    w.loc.clone(),
                    format!("the {law_name} law needs a 'friction' coefficient"),
                ));
            }
            // Kalker's linear theory has no friction limit; μ only enters the Nadal limit
            None => 0.4,
        };
        let normal = match w.normal.as_ref().map_or("elastic", |n| n.value.as_str()) {
            "elastic" => {
                if !matches!(body.coords[2], CoordKind::Free(_)) {
                    return Err(Error::input(
                        w.normal.as_ref().map_or(w.loc.clone(), |n| n.loc.clone()),
                        format!(
                            "elastic normal contact needs the vertical coordinate z of '{}' free (or use normal: track)",
                            body.name
                        ),
                    ));
                }
                NormalContact::Elastic
            }
            "track" => match &body.coords[2] {
                CoordKind::Prescribed { acc, .. } => NormalContact::Track { z_acc: *acc },
                _ => {
                    return Err(Error::input(
                        w.normal.as_ref().map_or(w.loc.clone(), |n| n.loc.clone()),
                        format!(
                            "track-following normal contact needs z of '{}' prescribed (prescribed: {{z: track}})",
                            body.name
                        ),
                    ));
                }
            },
            other => {
                return Err(Error::input(
                    w.normal.as_ref().map_or(w.loc.clone(), |n| n.loc.clone()),
                    format!("unknown normal contact '{other}' (expected elastic or track)"),
                ));
            }
        };
        let flange_angle = columns.max_gamma[0].min(columns.max_gamma[1]);
        let yq_limit = match w.derailment.as_ref().map_or("nadal", |d| d.value.as_str()) {
            "nadal" => Some(crate::analysis::safety::nadal_limit(flange_angle, friction)),
            "none" => None,
            _ => {
                let d = w.derailment.as_ref().expect("a value was given");
                Some(self.positive(
                    s,
                    &ExprSrc {
                        text: d.value.clone(),
                        loc: d.loc.clone(),
                    },
                    "Y/Q limit",
                )?)
            }
        };
        // creepages are relative to the running speed: the element is undefined at rest
        if !(self.speed > 0.0 && self.speed.is_finite()) {
            return Err(Error::input(
                w.loc.clone(),
                format!(
                    "wheel–rail element '{name}' needs a positive running speed (`speed:` is {} m/s)",
                    self.speed
                ),
            ));
        }
        // rolling without longitudinal creepage at the centred position: the mean rolling
        // radius of the two contacts there, not the nominal (taping-line) radius, which the
        // contact of a worn or inclined profile pair need not touch
        let spin = if body.spin == 0.0 {
            self.speed / columns.centred_rolling_radius()
        } else {
            body.spin
        };
        Ok(Box::new(WheelRail {
            name,
            wheelset: ws,
            wheelset_mass: body.mass,
            x: body.position[0],
            columns,
            mechanics: Arc::new(ContactMechanics::new(law, material)),
            material,
            friction,
            normal,
            speed: self.speed,
            spin,
            yq_limit,
            stop_on_lift_off: w.stop_on_lift_off.as_ref().is_none_or(|b| b.value),
            law_name: if creep_forces {
                law_name.to_string()
            } else {
                "no".to_string()
            },
            normal_damping: match &w.normal_damping {
                None => 0.0,
                Some(e) => {
                    let c = self.nonneg(s, e, "normal damping")?;
                    if c > 0.0 && matches!(normal, NormalContact::Track { .. }) {
                        // The track-following loads solve the wheelset's vertical balance; a
                        // damper on each wheel's approach adds vertical forces outside it (the
                        // approach also moves with the table's centre height, which the
                        // prescribed vertical does not follow) and unloads wheels.
                        return Err(Error::input(
                            e.loc.clone(),
                            "normal_damping acts on the elastic normal contact; with \
                             `normal: track` the wheel loads come from the wheelset's vertical \
                             equilibrium, which a damper on the approach would break (use \
                             `normal: elastic`, or leave normal_damping out)",
                        ));
                    }
                    c
                }
            },
            ndof: self.ndof,
            creep_forces,
            creep_scale: match &w.creep_scale {
                None => 1.0,
                Some(e) => self.positive(s, e, "creep_scale")?,
            },
        }))
    }

    /// Parse a force law now (so errors point at the file) and return a builder that lowers
    /// it on the element's deflection `d`, rate `v` and time `t`.
    fn force_law(
        &self,
        scope: ScopeId,
        src: &ExprSrc,
    ) -> Result<Arc<crate::mechanics::elements::LawBuilder>, Error> {
        let ast = grammar::parse_expression(&src.text).map_err(|e| {
            Error::input(
                src.sub_location(e.offset, e.offset + 1),
                format!("in force law '{}': {}", src.text, e.message),
            )
        })?;
        let mut ids = Vec::new();
        ast.identifiers(&mut ids);
        let mut params: HashMap<String, f64> = HashMap::new();
        for (name, span) in ids {
            if matches!(name, "d" | "v" | "t" | "pi") || params.contains_key(name) {
                continue;
            }
            match self.scopes.param(scope, name)? {
                Some(v) => {
                    params.insert(name.to_string(), v);
                }
                None => {
                    return Err(Error::input(
                        src.sub_location(span.0, span.1),
                        format!(
                            "unknown name '{name}' in force law (use d [m], v [m/s], t [s] or a parameter)"
                        ),
                    ));
                }
            }
        }
        // check functions and arities now, on a scratch graph
        let mut scratch = Graph::new();
        let check = lower(&mut scratch, &ast, &mut |n, g| match n {
            "d" => Some(g.var(0)),
            "v" => Some(g.var(1)),
            "t" => Some(g.time()),
            _ => params.get(n).map(|v| g.constant(*v)),
        });
        if let Err(e) = check {
            return Err(Error::input(
                src.sub_location(e.span.0, e.span.1),
                e.message,
            ));
        }
        let loc: Location = src.loc.clone();
        Ok(Arc::new(move |g: &mut Graph, d, v| {
            lower(g, &ast, &mut |n, g| match n {
                "d" => Some(d),
                "v" => Some(v),
                "t" => Some(g.time()),
                _ => params.get(n).map(|x| g.constant(*x)),
            })
            .map_err(|e| Error::input(loc.clone(), e.message))
        }))
    }
}
