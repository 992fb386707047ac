//! The compiler: a [`Spec`] becomes a [`Model`].
//!
//! Stages, in order:
//! 1. [`flatten`]: templates placed, parameters scoped, body references resolved;
//! 2. bodies and the DOF table (topology): masses, inertias, free / fixed / prescribed
//!    coordinates, in file order and x, y, z, roll, pitch, yaw within a body;
//! 3. assembly: each force element emits its generalised forces as graph nodes
//!    ([`crate::mechanics::Assembly`]); gravity and the gyroscopic terms of spinning bodies
//!    are added; accelerations follow from the constant mass matrix;
//! 4. symbolic differentiation: the Jacobian of the right-hand side, its sparsity pattern and
//!    values, compiled into tapes with the output channels and energies.
//!
//! Every value is checked where it is evaluated, and errors point at the model file.

mod elements;
pub mod flatten;
mod plausibility;
pub mod scope;
mod track;

use std::collections::HashMap;

use nalgebra::{DMatrix, Matrix3};
use solvers::{Method, SparsityPattern};

use crate::diag::{Diagnostic, Error, Location};
use crate::expr::{Graph, NodeId, Tape};
use crate::mechanics::elements::Emitted;
use crate::mechanics::track_input::TrackNodes;
use crate::mechanics::{Assembly, BodyId, BodyMotion, BodyRef, DofId, ElementId};
use crate::model::{Body, Channel, CoordKind, Dof, ElementEntry, Energy, Model, Settings};
use crate::spec::{
    BodySpec, Coord, CoordMotion, InertiaSpec, OutputSpec, OutputTarget, OutputWhat, Quantity,
    Spec, StartKind,
};

use flatten::{Flat, FlatBody, closest, flatten};
use scope::{ScopeId, Scopes};

/// Standard gravity [m/s²] (ISO 80000-3 / CGPM 1901), used when the model gives none.
pub const STANDARD_GRAVITY: f64 = 9.80665;

thread_local! {
    static COMPILATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// How many times [`compile`] has run on this thread: the pipeline reports the difference
/// over a run, so a test can hold `engine run` to one compilation of its model.
pub fn compilations_on_this_thread() -> usize {
    COMPILATIONS.with(std::cell::Cell::get)
}

/// Compile a specification into a model.
pub fn compile(spec: &Spec) -> Result<Model, Error> {
    COMPILATIONS.with(|c| c.set(c.get() + 1));
    // every value comes from the model file: a check that knows no finer place names it
    compile_located(spec).map_err(|e| locate(e, &spec.loc))
}

fn compile_located(spec: &Spec) -> Result<Model, Error> {
    let Flat {
        scopes,
        bodies: flat_bodies,
        elements: flat_elements,
    } = flatten(spec)?;
    let root = scopes.root();
    let gravity = scopes.eval_or(root, spec.gravity.as_ref(), STANDARD_GRAVITY)?;
    let speed = scopes.param(root, flatten::SPEED)?.unwrap_or(0.0);

    let model_dir = spec.path.parent().map_or_else(
        || std::path::PathBuf::from("."),
        std::path::Path::to_path_buf,
    );

    // ---- the track
    let mut g = Graph::new();
    let track = track::build(spec, &scopes, &model_dir, speed, &mut g)?;
    let track_tables = track.tables().to_vec();

    // ---- bodies and the DOF table
    let mut bodies = Vec::with_capacity(flat_bodies.len());
    let mut dofs = Vec::new();
    for (i, fb) in flat_bodies.iter().enumerate() {
        let id = BodyId(u32::try_from(i).expect("body count fits u32"));
        bodies.push(build_body(&mut g, &scopes, fb, id, &mut dofs, &track)?);
    }
    let ndof = dofs.len();
    let body_ids: HashMap<String, BodyId> = bodies.iter().map(|b| (b.name.clone(), b.id)).collect();

    // coordinate nodes: positions y[0..n], velocities y[n..2n]
    let motion: Vec<BodyMotion> = bodies
        .iter()
        .map(|b| {
            let mut pos = [g.zero(); 6];
            let mut vel = [g.zero(); 6];
            for (k, c) in b.coords.iter().enumerate() {
                match c {
                    CoordKind::Fixed => {}
                    CoordKind::Free(d) => {
                        pos[k] = g.var(d.index());
                        vel[k] = g.var(ndof + d.index());
                    }
                    CoordKind::Prescribed { pos: p, vel: v, .. } => {
                        pos[k] = *p;
                        vel[k] = *v;
                    }
                }
            }
            BodyMotion { pos, vel }
        })
        .collect();

    // ---- force elements
    let ectx = elements::Ctx {
        scopes: &scopes,
        body_ids: &body_ids,
        bodies: &bodies,
        speed,
        ndof,
        model_dir,
        tables: std::cell::RefCell::new(HashMap::new()),
    };
    let built = flat_elements
        .iter()
        .map(|fe| ectx.build(fe))
        .collect::<Result<Vec<_>, _>>()?;
    drop(ectx);
    // a wheelset without a given spin rolls at V / r of its wheel–rail contact, r the rolling
    // radius of the centred contact
    for el in &built {
        if let Some((b, spin)) = el.spins_body()
            && bodies[b.index()].spin == 0.0
        {
            bodies[b.index()].spin = spin;
        }
    }
    let rolled: std::collections::HashSet<usize> = built
        .iter()
        .filter_map(|el| el.spins_body())
        .map(|(b, _)| b.index())
        .collect();
    let mut warnings = plausibility::body_warnings(&bodies, &flat_bodies, &rolled);
    let spinning: Vec<bool> = bodies.iter().map(|b| b.spin != 0.0).collect();
    let mut asm = Assembly::new(&mut g, &motion, &spinning, spec.kinematics, 2 * ndof, track);
    // gravity along −z, and the gyroscopic moments of spinning bodies (NOTATION.md):
    // M_roll += I_yy Ω ψ̇, M_yaw −= I_yy Ω φ̇; applied first, so that elements which balance
    // the other forces on a body (track-following wheel–rail contact) see them
    let mut gravity_potential = Vec::new();
    for b in &bodies {
        let w = asm.g.constant(-b.mass * gravity);
        asm.apply_generalized(b.id, Coord::Z.index(), w);
        gravity_potential.push(asm.g.scale(b.mass * gravity, motion[b.id.index()].pos[2]));
        if b.spin != 0.0 {
            asm.apply_gyroscopic(b.id, b.inertia[1][1] * b.spin);
        }
    }
    let mut emitted: Vec<Option<Emitted>> = (0..built.len()).map(|_| None).collect();
    for last in [false, true] {
        for (i, el) in built.iter().enumerate() {
            if el.emit_last() == last {
                asm.begin_element(ElementId(u32::try_from(i).expect("element count fits u32")));
                // an element's own checks do not know where it is written
                emitted[i] = Some(
                    el.emit(&mut asm)
                        .map_err(|e| locate(e, &flat_elements[i].spec.loc))?,
                );
            }
        }
    }
    let emitted: Vec<Emitted> = emitted
        .into_iter()
        .map(|e| e.expect("every element emitted"))
        .collect();
    // every point that reads the track is placed: the run-in starts at the leading one
    let run_in_passed_s = asm.track().finish();
    let (q, internal) = asm.finish();
    let nstates = 2 * ndof + internal.len();

    // ---- accelerations from the constant mass matrix: M_ff a_f = Q_f − M_fp a_p
    let mut acc = vec![g.zero(); ndof];
    let mut body_acc: Vec<[NodeId; 6]> = Vec::with_capacity(bodies.len());
    for b in &bodies {
        let m6 = mass_matrix(b);
        let free: Vec<usize> = (0..6)
            .filter(|&k| matches!(b.coords[k], CoordKind::Free(_)))
            .collect();
        let mut a6 = [g.zero(); 6];
        for k in 0..6 {
            if let CoordKind::Prescribed { acc: a, .. } = b.coords[k] {
                a6[k] = a;
            }
        }
        if !free.is_empty() {
            let nf = free.len();
            let mff = DMatrix::from_fn(nf, nf, |i, j| m6[(free[i], free[j])]);
            let inv = mff.clone().try_inverse().ok_or_else(|| {
                let fb = &flat_bodies[b.id.index()];
                Error::input(
                    fb.spec.inertia.as_ref().map_or_else(|| fb.spec.loc.clone(), |i| i.loc.clone()),
                    format!(
                        "the mass matrix of body '{}' is singular: a free coordinate has no mass or inertia",
                        b.name
                    ),
                )
            })?;
            // right-hand side per free coordinate
            let rhs_f: Vec<NodeId> = free
                .iter()
                .map(|&i| {
                    let mut terms = vec![(1.0, q[b.id.index()][i])];
                    for k in 0..6 {
                        if matches!(b.coords[k], CoordKind::Prescribed { .. }) && m6[(i, k)] != 0.0
                        {
                            terms.push((-m6[(i, k)], a6[k]));
                        }
                    }
                    g.linear_combination(&terms)
                })
                .collect();
            for (r, &i) in free.iter().enumerate() {
                let terms: Vec<(f64, NodeId)> = (0..nf)
                    .map(|c| (inv[(r, c)], rhs_f[c]))
                    .filter(|(c, _)| *c != 0.0)
                    .collect();
                let a = g.linear_combination(&terms);
                a6[i] = a;
                if let CoordKind::Free(d) = b.coords[i] {
                    acc[d.index()] = a;
                }
            }
        }
        body_acc.push(a6);
    }

    // ---- right-hand side y' = [v; a; internal rates]
    let mut rhs: Vec<NodeId> = (0..ndof).map(|i| g.var(ndof + i)).collect();
    rhs.extend(acc.iter().copied());
    for s in &internal {
        rhs.push(s.rate.unwrap_or_else(|| g.zero()));
    }

    // ---- exact Jacobian and its sparsity pattern
    let mut entries: Vec<(usize, usize, NodeId)> = Vec::new();
    for (i, &f) in rhs.iter().enumerate() {
        let vars = g.deps(f).vars.clone();
        for j in vars {
            let d = g
                .diff(f, j as usize)
                .map_err(|e| Error::Numerical(e.to_string()))?;
            if !g.is_const(d, 0.0) {
                entries.push((i, j as usize, d));
            }
        }
    }
    let pairs: Vec<(usize, usize)> = entries.iter().map(|&(r, c, _)| (r, c)).collect();
    let jac_pattern = SparsityPattern::from_entries(nstates, &pairs);
    let mut jac_nodes = vec![g.zero(); jac_pattern.nnz()];
    for &(r, c, d) in &entries {
        let k = jac_pattern.index_of(r, c).expect("entry is in the pattern");
        jac_nodes[k] = d;
    }

    // ---- energies
    let mut kinetic_terms = Vec::new();
    for b in &bodies {
        let v = motion[b.id.index()].vel;
        let m6 = mass_matrix(b);
        for i in 0..6 {
            for j in 0..6 {
                if m6[(i, j)] != 0.0 {
                    let vv = g.mul(v[i], v[j]);
                    kinetic_terms.push((0.5 * m6[(i, j)], vv));
                }
            }
        }
    }
    let kinetic = g.linear_combination(&kinetic_terms);
    let mut pot = gravity_potential;
    pot.extend(emitted.iter().map(|e| e.potential));
    let potential = g.sum(&pot);
    let absorbed: Vec<NodeId> = emitted.iter().map(|e| e.absorbed_power).collect();
    let absorbed_power = g.sum(&absorbed);
    let energy = Energy {
        kinetic,
        potential,
        absorbed_power,
    };

    let events: Vec<crate::model::ModelEvent> = built
        .iter()
        .zip(&emitted)
        .flat_map(|(el, em)| {
            em.events.iter().map(|e| crate::model::ModelEvent {
                element: el.name().to_string(),
                name: e.name.clone(),
                node: e.value,
            })
        })
        .collect();
    let guesses: Vec<(usize, NodeId)> = emitted
        .iter()
        .flat_map(|em| em.guesses.iter().copied())
        .filter_map(|(b, k, node)| match bodies[b.index()].coords[k] {
            CoordKind::Free(d) => Some((d.index(), node)),
            _ => None,
        })
        .collect();
    let element_entries: Vec<ElementEntry> = built
        .into_iter()
        .zip(emitted)
        .zip(&flat_elements)
        .map(|((element, emitted), fe)| ElementEntry {
            element: element.into(),
            emitted,
            loc: fe.spec.name.loc.clone(),
        })
        .collect();

    // ---- output channels
    let channels = build_channels(
        spec,
        &mut g,
        &scopes,
        &bodies,
        &dofs,
        &motion,
        &body_acc,
        &element_entries,
    )?;

    // ---- settings and initial offsets
    let settings = build_settings(spec, &scopes)?;
    let initial = build_initial(spec, &scopes, &bodies, ndof, &body_ids)?;

    let event_nodes: Vec<NodeId> = events.iter().map(|e| e.node).collect();
    // The right-hand side also yields the event functions (after the derivatives): they share
    // most of its work (the contact), and an integrator whose last stage is the accepted state
    // (DOPRI5's FSAL) then checks the events without evaluating them again (`Model::eval_rhs`).
    let rhs_outputs: Vec<NodeId> = rhs.iter().chain(&event_nodes).copied().collect();
    let rhs_tape = Tape::new(&g, &rhs_outputs);
    let jac_tape = Tape::new(&g, &jac_nodes);
    let channel_nodes: Vec<NodeId> = channels.iter().map(|c| c.node).collect();
    let channel_tape = Tape::new(&g, &channel_nodes);
    let energy_tape = Tape::new(&g, &[kinetic, potential, absorbed_power]);
    let event_tape = Tape::new(&g, &event_nodes);
    let guess_nodes: Vec<NodeId> = guesses.iter().map(|(_, n)| *n).collect();
    let guess_tape = Tape::new(&g, &guess_nodes);

    // the analysis may only name channels the model writes
    let analysis = match &spec.analysis {
        None => None,
        Some(a) => {
            for (name, what) in a.value.channel_references() {
                if !channels.iter().any(|c| c.name == name) {
                    let known: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
                    let hint = crate::diag::closest(name, &known)
                        .map(|c| format!("; did you mean '{c}'?"))
                        .unwrap_or_default();
                    return Err(Error::input(
                        a.loc.narrowed_to(name),
                        format!(
                            "analysis: {what} names channel '{name}', which the model does not write (its channels: {}){hint}",
                            known.join(", ")
                        ),
                    ));
                }
            }
            let mut cfg = a.value.clone();
            // Nadal's limit from the same friction and flange angle as the axle's contact:
            // the element whose channels the axle reads
            if let Some(sc) = cfg.safety.as_mut() {
                for axle in &mut sc.axles {
                    let owner = axle.y_left.rsplitn(3, '.').nth(2).unwrap_or_default();
                    axle.contact = element_entries
                        .iter()
                        .find(|e| e.element.name() == owner)
                        .and_then(|e| e.element.nadal_parameters())
                        .map(|(mu, beta)| (mu, beta.to_degrees()));
                }
            }
            if let Some(v) = cfg.run_in_s
                && !(v >= 0.0 && v.is_finite())
            {
                return Err(Error::input(
                    a.loc.narrowed_to("run_in_s"),
                    format!("analysis: run_in_s must be a non-negative time in s (found {v})"),
                ));
            }
            // by default the analyses leave out the time until the last wheelset is past the
            // track's run-in (the start transient, and irregularities not yet at full size)
            if cfg.run_in_s.is_none() {
                cfg.run_in_s = Some(run_in_passed_s.unwrap_or(0.0));
            }
            Some(cfg)
        }
    };

    // every expression is lowered: what no one used is unused (and must still be valid)
    for p in scopes.unused_globals()? {
        if p.name.value == flatten::SPEED {
            continue;
        }
        warnings.push(Diagnostic::new(
            p.name.loc.clone(),
            format!(
                "parameter '{}' is defined but not used by any expression",
                p.name.value
            ),
        ));
    }

    Ok(Model {
        warnings,
        name: spec.name.value.clone(),
        path: spec.path.clone(),
        description: spec.description.clone(),
        gravity,
        speed,
        bodies,
        dofs,
        internal,
        elements: element_entries,
        graph: g,
        rhs,
        rhs_tape,
        jac_pattern,
        jac_nodes,
        jac_tape,
        channels,
        channel_tape,
        energy,
        energy_tape,
        events,
        event_tape,
        guesses,
        guess_tape,
        settings,
        initial,
        analysis,
        track_tables,
    })
}

/// The 6×6 mass matrix of a body in its coordinates (x, y, z, roll, pitch, yaw).
fn mass_matrix(b: &Body) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(6, 6);
    for k in 0..3 {
        m[(k, k)] = b.mass;
        for j in 0..3 {
            m[(3 + k, 3 + j)] = b.inertia[k][j];
        }
    }
    m
}

fn build_body(
    g: &mut Graph,
    scopes: &Scopes,
    fb: &FlatBody,
    id: BodyId,
    dofs: &mut Vec<Dof>,
    track: &TrackNodes,
) -> Result<Body, Error> {
    let spec: &BodySpec = &fb.spec;
    let s = fb.scope;
    let mut position = [0.0; 3];
    if let Some(p) = &spec.position {
        for k in 0..3 {
            position[k] = scopes.eval(s, &p.value[k])?;
        }
    }
    for k in 0..3 {
        position[k] += fb.offset[k];
    }
    let mass = scopes.eval(s, &spec.mass)?;
    if mass <= 0.0 {
        return Err(Error::input(
            spec.mass.loc.clone(),
            format!(
                "mass of body '{}' must be positive (found {mass} kg)",
                fb.name
            ),
        ));
    }
    let mut coords: [CoordKind; 6] = std::array::from_fn(|_| CoordKind::Fixed);
    let mut seen: [Option<Location>; 6] = Default::default();
    for c in &spec.coordinates {
        let k = c.coord.value.index();
        if let Some(first) = &seen[k] {
            return Err(Error::input(
                c.coord.loc.clone(),
                format!(
                    "coordinate '{}' of body '{}' is given twice (first at {})",
                    c.coord.value.name(),
                    fb.name,
                    first.prefix().unwrap_or_default()
                ),
            ));
        }
        seen[k] = Some(c.coord.loc.clone());
        coords[k] = match &c.motion {
            CoordMotion::Free => CoordKind::Fixed, // numbered below, in coordinate order
            CoordMotion::Track(loc) => {
                let at = track.at(g, position[0]);
                let (pos, text) = match c.coord.value {
                    Coord::Z => (at.level, "track level"),
                    Coord::Y => (at.alignment, "track alignment"),
                    Coord::Roll => (at.roll, "track cross level"),
                    Coord::Yaw => (at.yaw, "track direction"),
                    other => {
                        return Err(Error::input(
                            loc.clone(),
                            format!(
                                "'{}' cannot follow the track (z, y, roll and yaw can)",
                                other.name()
                            ),
                        ));
                    }
                };
                let vel = g
                    .diff_time(pos)
                    .map_err(|e| Error::input(loc.clone(), e.to_string()))?;
                let acc = g
                    .diff_time(vel)
                    .map_err(|e| Error::input(loc.clone(), e.to_string()))?;
                CoordKind::Prescribed {
                    text: text.to_string(),
                    pos,
                    vel,
                    acc,
                }
            }
            CoordMotion::Prescribed(src) => {
                let pos = scopes.lower_with(g, s, src, &mut |name, g| {
                    Ok((name == "t").then(|| g.time()))
                })?;
                if !g.deps(pos).vars.is_empty() {
                    return Err(Error::input(
                        src.loc.clone(),
                        "a prescribed motion may depend on time 't' only",
                    ));
                }
                let vel = g
                    .diff_time(pos)
                    .map_err(|e| Error::input(src.loc.clone(), e.to_string()))?;
                let acc = g
                    .diff_time(vel)
                    .map_err(|e| Error::input(src.loc.clone(), e.to_string()))?;
                CoordKind::Prescribed {
                    text: src.text.clone(),
                    pos,
                    vel,
                    acc,
                }
            }
        };
    }
    // free coordinates get DOF numbers in coordinate order
    for c in &spec.coordinates {
        if matches!(c.motion, CoordMotion::Free) {
            let k = c.coord.value.index();
            coords[k] = CoordKind::Free(DofId(0));
        }
    }
    for (k, coord) in Coord::ALL.into_iter().enumerate() {
        if let CoordKind::Free(_) = coords[k] {
            let d = DofId(u32::try_from(dofs.len()).expect("dof count fits u32"));
            coords[k] = CoordKind::Free(d);
            dofs.push(Dof {
                body: id,
                coord,
                name: format!("{}.{}", fb.name, coord.name()),
            });
        }
    }
    let rotates = coords[3..].iter().any(|c| !matches!(c, CoordKind::Fixed));
    let inertia = match &spec.inertia {
        None if rotates => {
            return Err(Error::input(
                spec.loc.clone(),
                format!("body '{}' rotates and needs an 'inertia'", fb.name),
            ));
        }
        None => [[0.0; 3]; 3],
        Some(sp) => {
            let j = match &sp.value {
                InertiaSpec::Principal(p) => {
                    let mut j = [[0.0; 3]; 3];
                    for k in 0..3 {
                        j[k][k] = scopes.eval(s, &p[k])?;
                    }
                    j
                }
                InertiaSpec::Tensor(t) => {
                    let v: Vec<f64> = t
                        .iter()
                        .map(|e| scopes.eval(s, e))
                        .collect::<Result<_, _>>()?;
                    // products of inertia ∫xy dm enter the tensor with a minus sign
                    [
                        [v[0], -v[3], -v[4]],
                        [-v[3], v[1], -v[5]],
                        [-v[4], -v[5], v[2]],
                    ]
                }
            };
            let m = Matrix3::from_fn(|i, k| j[i][k]);
            if m.cholesky().is_none() {
                return Err(Error::input(
                    sp.loc.clone(),
                    format!("inertia of body '{}' is not positive definite", fb.name),
                ));
            }
            j
        }
    };
    // `spin: rolling` is the default written out: a wheelset's wheel–rail element sets it
    let spin = match &spec.spin {
        Some(e) if e.text.trim() == "rolling" => 0.0,
        other => scopes.eval_or(s, other.as_ref(), 0.0)?,
    };
    Ok(Body {
        id,
        name: fb.name.clone(),
        mass,
        inertia,
        position,
        spin,
        coords,
    })
}

fn unit_of(q: Quantity, c: Coord) -> &'static str {
    let rot = c.is_rotation();
    match (q, rot) {
        (Quantity::Displacement | Quantity::Deflection, false) => "m",
        (Quantity::Displacement | Quantity::Deflection, true) => "rad",
        (Quantity::Velocity, false) => "m/s",
        (Quantity::Velocity, true) => "rad/s",
        (Quantity::Acceleration, false) => "m/s^2",
        (Quantity::Acceleration, true) => "rad/s^2",
        (Quantity::Force, false) => "N",
        (Quantity::Force, true) => "N m",
    }
}

#[allow(clippy::too_many_arguments)]
fn build_channels(
    spec: &Spec,
    g: &mut Graph,
    scopes: &Scopes,
    bodies: &[Body],
    dofs: &[Dof],
    motion: &[BodyMotion],
    body_acc: &[[NodeId; 6]],
    elements: &[ElementEntry],
) -> Result<Vec<Channel>, Error> {
    let root = scopes.root();
    let mut out: Vec<Channel> = Vec::new();
    if spec.outputs.is_empty() {
        // by default, every degree of freedom
        for d in dofs {
            let m = motion[d.body.index()];
            out.push(Channel {
                name: d.name.clone(),
                unit: d.unit().into(),
                node: m.pos[d.coord.index()],
            });
        }
        return Ok(out);
    }
    let mut names: HashMap<String, Location> = HashMap::new();
    for o in &spec.outputs {
        let ch = build_channel(o, g, scopes, root, bodies, motion, body_acc, elements)?;
        if let Some(first) = names.get(&ch.name) {
            return Err(Error::input(
                o.loc.clone(),
                format!(
                    "output '{}' is defined twice (first at {})",
                    ch.name,
                    first.prefix().unwrap_or_default()
                ),
            ));
        }
        names.insert(ch.name.clone(), o.loc.clone());
        out.push(ch);
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn build_channel(
    o: &OutputSpec,
    g: &mut Graph,
    scopes: &Scopes,
    root: ScopeId,
    bodies: &[Body],
    motion: &[BodyMotion],
    body_acc: &[[NodeId; 6]],
    elements: &[ElementEntry],
) -> Result<Channel, Error> {
    match &o.target {
        OutputTarget::Body { body, at } => {
            let OutputWhat::Component {
                quantity,
                direction,
            } = &o.what
            else {
                return Err(Error::input(
                    o.loc.clone(),
                    "a body output gives 'quantity' and 'direction' ('channel' is for elements)",
                ));
            };
            let (q, c) = (quantity.value, direction.value);
            let unit = unit_of(q, c).to_string();
            let Some(b) = bodies.iter().find(|b| b.name == body.value) else {
                let known: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
                let hint = closest(&body.value, &known)
                    .map(|s| format!("; did you mean '{s}'?"))
                    .unwrap_or_default();
                return Err(Error::input(
                    body.loc.clone(),
                    format!("unknown body '{}'{hint}", body.value),
                ));
            };
            if !matches!(
                q,
                Quantity::Displacement | Quantity::Velocity | Quantity::Acceleration
            ) {
                return Err(Error::input(
                    quantity.loc.clone(),
                    format!(
                        "a body output measures displacement, velocity or acceleration, not {}",
                        q.name()
                    ),
                ));
            }
            let mut r = [0.0; 3];
            if let Some(at) = at {
                for k in 0..3 {
                    r[k] = scopes.eval(root, &at.value[k])?;
                }
            }
            let m = motion[b.id.index()];
            let six = match q {
                Quantity::Displacement => m.pos,
                Quantity::Velocity => m.vel,
                _ => body_acc[b.id.index()],
            };
            let k = c.index();
            let node = if c.is_rotation() {
                six[k]
            } else {
                // translation of the point: u + θ × r
                let rot = [six[3], six[4], six[5]];
                let cross = match k {
                    0 => g.linear_combination(&[(r[2], rot[1]), (-r[1], rot[2])]),
                    1 => g.linear_combination(&[(r[0], rot[2]), (-r[2], rot[0])]),
                    _ => g.linear_combination(&[(r[1], rot[0]), (-r[0], rot[1])]),
                };
                g.add(six[k], cross)
            };
            let name = if let Some(n) = &o.name {
                n.value.clone()
            } else {
                let base = match q {
                    Quantity::Displacement => format!("{}.{}", b.name, c.name()),
                    _ => format!("{}.{}.{}", b.name, c.name(), q.name()),
                };
                if r == [0.0; 3] {
                    base
                } else {
                    format!("{base}@[{},{},{}]", r[0], r[1], r[2])
                }
            };
            Ok(Channel { name, unit, node })
        }
        OutputTarget::Element(name) => {
            let Some(e) = elements.iter().find(|e| e.element.name() == name.value) else {
                let known: Vec<&str> = elements.iter().map(|e| e.element.name()).collect();
                let hint = closest(&name.value, &known)
                    .map(|s| format!("; did you mean '{s}'?"))
                    .unwrap_or_default();
                return Err(Error::input(
                    name.loc.clone(),
                    format!("unknown element '{}'{hint}", name.value),
                ));
            };
            let wanted = match &o.what {
                OutputWhat::Component {
                    quantity,
                    direction,
                } => {
                    format!("{}.{}", quantity.value.name(), direction.value.name())
                }
                OutputWhat::Channel(c) => c.value.clone(),
            };
            let Some(ch) = e.emitted.channels.iter().find(|ch| ch.name == wanted) else {
                let avail: Vec<&str> = e
                    .emitted
                    .channels
                    .iter()
                    .map(|ch| ch.name.as_str())
                    .collect();
                return Err(Error::input(
                    o.loc.clone(),
                    format!(
                        "element '{}' has no output '{wanted}' (it has: {})",
                        name.value,
                        avail.join(", ")
                    ),
                ));
            };
            let cname = o
                .name
                .as_ref()
                .map_or_else(|| format!("{}.{wanted}", name.value), |n| n.value.clone());
            let unit = ch.unit.clone();
            Ok(Channel {
                name: cname,
                unit,
                node: ch.node,
            })
        }
    }
}

fn build_settings(spec: &Spec, scopes: &Scopes) -> Result<Settings, Error> {
    let s = &spec.simulation;
    let root = scopes.root();
    let positive =
        |e: Option<&crate::spec::ExprSrc>, default: f64, what: &str| -> Result<f64, Error> {
            match e {
                None => Ok(default),
                Some(e) => {
                    let v = scopes.eval(root, e)?;
                    if !(v > 0.0 && v.is_finite()) {
                        return Err(Error::input(
                            e.loc.clone(),
                            format!("{what} must be a positive number (found {v})"),
                        ));
                    }
                    Ok(v)
                }
            }
        };
    let method = match &s.integrator {
        None => Method::Bdf,
        Some(n) => crate::ode::parse_method(&n.value).map_err(|e| match e {
            Error::Input(mut d) => {
                d.location = n.loc.clone();
                Error::Input(d)
            }
            other => other,
        })?,
    };
    let duration = positive(s.duration.as_ref(), 10.0, "duration")?;
    let output_rate = positive(s.output_rate.as_ref(), 100.0, "output_rate")?;
    if let Err(m) = crate::model::check_output_rows(duration, output_rate) {
        // the larger of the two is the one typed wrong, most likely
        let at = match (&s.duration, &s.output_rate) {
            (Some(d), Some(r)) => {
                if duration > output_rate {
                    d
                } else {
                    r
                }
            }
            (Some(e), None) | (None, Some(e)) => e,
            (None, None) => unreachable!("the defaults give 1001 rows"),
        };
        return Err(Error::input(at.loc.clone(), m));
    }
    Ok(Settings {
        duration,
        output_rate,
        method,
        rtol: positive(s.rtol.as_ref(), 1e-6, "rtol")?,
        atol: positive(s.atol.as_ref(), 1e-9, "atol")?,
        max_step: match &s.max_step {
            None => None,
            Some(e) => Some(positive(Some(e), 0.0, "max_step")?),
        },
        start: s.start.as_ref().map_or(StartKind::Equilibrium, |k| k.value),
    })
}

fn build_initial(
    spec: &Spec,
    scopes: &Scopes,
    bodies: &[Body],
    ndof: usize,
    body_ids: &HashMap<String, BodyId>,
) -> Result<Vec<(usize, f64)>, Error> {
    let root = scopes.root();
    let mut out = Vec::new();
    for i in &spec.initial {
        let Some(&b) = body_ids.get(&i.body.value) else {
            let known: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
            let hint = closest(&i.body.value, &known)
                .map(|s| format!("; did you mean '{s}'?"))
                .unwrap_or_default();
            return Err(Error::input(
                i.body.loc.clone(),
                format!("unknown body '{}'{hint}", i.body.value),
            ));
        };
        let CoordKind::Free(d) = bodies[b.index()].coords[i.coord.value.index()] else {
            return Err(Error::input(
                i.loc.clone(),
                format!(
                    "'{}.{}' is not a free coordinate: only free coordinates take initial conditions",
                    i.body.value,
                    i.coord.value.name()
                ),
            ));
        };
        if let Some(v) = &i.value {
            out.push((d.index(), scopes.eval(root, v)?));
        }
        if let Some(v) = &i.velocity {
            out.push((ndof + d.index(), scopes.eval(root, v)?));
        }
    }
    Ok(out)
}

/// An input error without a location is given `loc` (the model-file item it came from).
fn locate(e: Error, loc: &Location) -> Error {
    match e {
        Error::Input(mut d) if matches!(d.location, Location::None) => {
            d.location = loc.clone();
            Error::Input(d)
        }
        other => other,
    }
}

/// Where the ground is, for messages: a body reference's name.
pub fn body_ref_name(model: &Model, b: BodyRef) -> &str {
    match b {
        BodyRef::Ground => flatten::GROUND,
        BodyRef::Body(id) => &model.bodies[id.index()].name,
    }
}
