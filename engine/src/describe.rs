//! Human-readable descriptions of a compiled model, for `engine check` and
//! `engine equations`.

use std::fmt::Write as _;

use crate::compile::body_ref_name;
use crate::expr::print::print_equations;
use crate::mechanics::elements::fmt3;
use crate::model::{CoordKind, Model};

/// Bodies, the DOF table and the elements.
pub fn check_text(model: &Model) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "model '{}' ({})", model.name, model.path.display());
    if let Some(d) = &model.description {
        let _ = writeln!(s, "  {}", d.trim());
    }
    let _ = writeln!(
        s,
        "gravity {} m/s^2, speed {} m/s ({:.1} km/h)",
        model.gravity,
        model.speed,
        model.speed * 3.6
    );
    let _ = writeln!(s, "\n{} bodies:", model.bodies.len());
    for b in &model.bodies {
        let j = b.inertia;
        let _ = write!(
            s,
            "  {:<24} mass {:>10.2} kg  inertia [{}, {}, {}] kg m^2  at {} m",
            b.name,
            b.mass,
            j[0][0],
            j[1][1],
            j[2][2],
            fmt3(b.position)
        );
        if b.spin != 0.0 {
            let _ = write!(s, "  spin {:.4} rad/s", b.spin);
        }
        s.push('\n');
        let mut pres = Vec::new();
        for (k, c) in b.coords.iter().enumerate() {
            if let CoordKind::Prescribed { text, .. } = c {
                pres.push(format!("{} = {text}", crate::spec::Coord::ALL[k].name()));
            }
        }
        if !pres.is_empty() {
            let _ = writeln!(s, "  {:<24} prescribed: {}", "", pres.join("; "));
        }
    }
    let _ = writeln!(s, "\n{} degrees of freedom:", model.ndof());
    for (i, d) in model.dofs.iter().enumerate() {
        let _ = writeln!(s, "  {:>3}  {:<32} [{}]", i, d.name, d.unit());
    }
    if !model.internal.is_empty() {
        let _ = writeln!(s, "\n{} internal states:", model.internal.len());
        for st in &model.internal {
            let _ = writeln!(s, "       {}", st.name);
        }
    }
    let _ = writeln!(s, "\n{} elements:", model.elements.len());
    for e in &model.elements {
        let (from, to) = e.element.attachments();
        let _ = writeln!(
            s,
            "  {:<28} {:<20} {} -> {}: {}",
            e.element.name(),
            e.element.type_name(),
            body_ref_name(model, from.body),
            body_ref_name(model, to.body),
            e.element.describe()
        );
    }
    let _ = writeln!(s, "\n{} output channels:", model.channels.len());
    for c in &model.channels {
        let _ = writeln!(s, "  {}", c.header());
    }
    let _ = writeln!(
        s,
        "\n{} degrees of freedom, {} states, Jacobian {}x{} with {} non-zeros",
        model.ndof(),
        model.nstates(),
        model.nstates(),
        model.nstates(),
        model.jac_pattern.nnz()
    );
    s
}

/// The assembled equations of motion in readable form, and the Jacobian's size.
pub fn equations_text(model: &Model) -> String {
    let n = model.ndof();
    let names: Vec<String> = (0..model.nstates()).map(|i| model.state_name(i)).collect();
    let var = |i: u32| names[i as usize].clone();
    let mut eqs = Vec::new();
    for i in n..model.nstates() {
        let lhs = if i < 2 * n {
            format!("d²/dt² {}", model.dofs[i - n].name)
        } else {
            format!("d/dt {}", model.state_name(i))
        };
        eqs.push((lhs, model.rhs[i]));
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "equations of motion of '{}' (first-order small rotations, track frame; d/dt q = v for every degree of freedom):\n",
        model.name
    );
    s.push_str(&print_equations(&model.graph, &eqs, &var));
    let _ = writeln!(
        s,
        "\nJacobian: {} x {} with {} non-zeros ({:.1}% dense); {} graph nodes, rhs tape {} instructions in {} runs, Jacobian tape {} instructions in {} runs",
        model.nstates(),
        model.nstates(),
        model.jac_pattern.nnz(),
        100.0 * model.jac_pattern.nnz() as f64 / (model.nstates() * model.nstates()).max(1) as f64,
        model.graph.len(),
        model.rhs_tape.len(),
        model.rhs_tape.runs(),
        model.jac_tape.len(),
        model.jac_tape.runs()
    );
    s
}
