//! The URDF front end: bodies from a URDF file, everything else from a YAML side file.
//!
//! `urdf-rs` reads the links (mass, inertia, inertial origin) and joints (type, origin, axis);
//! `roxmltree` reads the same text again for the byte positions of `<link>` and `<joint>`
//! elements, so that errors point at `file:line:col`. The convention (docs/dsl.md, "URDF"):
//!
//! - The root link (the parent of joints that is no child) is the track frame T; it has no
//!   mass. Its axes are those of T (x forward, y left, z up, NOTATION.md).
//! - Every link with a positive mass is a body of the model, in file order. Its nominal
//!   centre of gravity is the composition of the joint origins from the root, plus its
//!   inertial origin; the inertia tensor is turned from the inertial frame into body axes.
//!   Links without mass are intermediate frames.
//! - The joints on the chain from a body up to the root say which of its coordinates are
//!   free: prismatic → the translation along its axis, revolute/continuous → the rotation
//!   about it, planar → the two translations in the plane and the rotation about its normal,
//!   spherical → the three rotations, floating → all six, fixed → none. Axes must lie along
//!   an axis of T. The engine has no kinematic constraints between bodies (bodies are
//!   connected by force elements), so that chain may pass only through massless links: a
//!   joint between two bodies is an error.
//! - Force elements, wheel–rail contact, outputs, initial conditions, simulation settings and
//!   the track come from the side file `<model>.urdf.yaml` beside it: an ordinary YAML model
//!   file (docs: the YAML format) whose bodies are added after the URDF's. Without a side file
//!   the model is the bodies alone, named after the robot.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::diag::{Error, Location, SourceFile, Span};
use crate::spec::{
    BodySpec, Coord, CoordMotion, CoordSpec, ExprSrc, InertiaSpec, Spanned, Spec, Vec3Src,
};

/// The side file of a URDF model: `vehicle.urdf` → `vehicle.urdf.yaml`.
pub fn side_file(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".yaml");
    PathBuf::from(s)
}

/// Read a URDF model file (and its side file, if there is one).
pub fn load(path: &Path) -> Result<Spec, Error> {
    let src = SourceFile::read(path)?;
    let side = side_file(path);
    let side = if side.exists() {
        Some(SourceFile::read(&side)?)
    } else {
        None
    };
    parse(&src, side.as_ref())
}

type Mat3 = [[f64; 3]; 3];

fn rpy_matrix(rpy: [f64; 3]) -> Mat3 {
    // URDF: fixed-axis roll, pitch, yaw, R = Rz(yaw) Ry(pitch) Rx(roll) (as NOTATION.md)
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn apply(a: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn is_identity(a: &Mat3) -> bool {
    (0..3).all(|i| (0..3).all(|j| (a[i][j] - IDENTITY[i][j]).abs() < 1e-12))
}

/// The axis of T (0 = x, 1 = y, 2 = z) a direction lies along.
fn axis_index(v: [f64; 3]) -> Option<usize> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !(n > 0.0) || !n.is_finite() {
        return None;
    }
    (0..3).find(|&i| (v[i].abs() / n - 1.0).abs() < 1e-9)
}

/// A number as expression text that reads back to the same value.
fn num(v: f64) -> String {
    // `-0.0` and `0.0` alike are zero
    if v == 0.0 {
        "0".to_string()
    } else {
        format!("{v:?}")
    }
}

/// Parse URDF text (with an optional YAML side file) into a [`Spec`].
pub fn parse(src: &Arc<SourceFile>, side: Option<&Arc<SourceFile>>) -> Result<Spec, Error> {
    if src.text.trim().is_empty() {
        return Err(Error::input(
            Location::file(&src.path),
            "the model file is empty",
        ));
    }
    // positions of elements by (tag, name), and XML syntax errors with their position
    let doc = roxmltree::Document::parse(&src.text).map_err(|e| xml_error(src, &e))?;
    let root_el = doc.root_element();
    check_depth(src, root_el)?;
    if root_el.tag_name().name() != "robot" {
        return Err(Error::input(
            node_loc(src, root_el),
            format!(
                "a URDF file holds one <robot> element, found <{}>",
                root_el.tag_name().name()
            ),
        ));
    }
    let mut where_: HashMap<(String, String), roxmltree::Node<'_, '_>> = HashMap::new();
    for n in root_el.children().filter(roxmltree::Node::is_element) {
        let tag = n.tag_name().name();
        if (tag == "link" || tag == "joint")
            && let Some(name) = n.attribute("name")
        {
            where_
                .entry((tag.to_string(), name.to_string()))
                .or_insert(n);
        }
    }
    let loc_of = |tag: &str, name: &str| {
        where_
            .get(&(tag.to_string(), name.to_string()))
            .map_or_else(|| Location::file(&src.path), |n| node_loc(src, *n))
    };
    // the value of attribute `attr` of the first `child` element (a path of tags) of the link
    // or joint `name`, where the value to fix is written; the element itself otherwise
    let attr_loc = |tag: &str, name: &str, child: &[&str], attr: &str| {
        let Some(&n) = where_.get(&(tag.to_string(), name.to_string())) else {
            return Location::file(&src.path);
        };
        let mut at = Some(n);
        for c in child {
            at = at.and_then(|n| {
                n.children()
                    .find(|k| k.is_element() && k.tag_name().name() == *c)
            });
        }
        match at.and_then(|n| n.attribute_node(attr)) {
            Some(a) => {
                let r = a.range_value();
                Location::span(src, Span::new(r.start, r.end.max(r.start + 1)))
            }
            None => node_loc(src, n),
        }
    };
    let link_names: Vec<&str> = root_el
        .children()
        .filter(|n| n.tag_name().name() == "link")
        .filter_map(|n| n.attribute("name"))
        .collect();
    let suggest = |name: &str| {
        crate::diag::closest(name, &link_names)
            .map(|l| format!("; did you mean '{l}'?"))
            .unwrap_or_default()
    };
    // the third-party parser below gives no positions: what it would refuse most often (an
    // attribute that is not a number or a vector of three, a joint without its type, parent or
    // child) is found here first, with its position
    for n in root_el.descendants().filter(roxmltree::Node::is_element) {
        check_element(src, n)?;
    }
    // a third-party parser: a panic inside it is reported as bad input, never passed on
    let text = src.text.clone();
    let robot = std::panic::catch_unwind(move || urdf_rs::read_from_string(&text))
        .map_err(|_| {
            Error::input(
                Location::file(&src.path),
                "the URDF reader failed on this file",
            )
        })?
        .map_err(|e| Error::input(Location::file(&src.path), format!("invalid URDF: {e}")))?;

    // the tree: each child link's joint
    let mut joint_of: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
    for j in &robot.joints {
        if !robot.links.iter().any(|l| l.name == j.parent.link) {
            return Err(Error::input(
                attr_loc("joint", &j.name, &["parent"], "link"),
                format!(
                    "joint '{}': unknown parent link '{}'{}",
                    j.name,
                    j.parent.link,
                    suggest(&j.parent.link)
                ),
            ));
        }
        if !robot.links.iter().any(|l| l.name == j.child.link) {
            return Err(Error::input(
                attr_loc("joint", &j.name, &["child"], "link"),
                format!(
                    "joint '{}': unknown child link '{}'{}",
                    j.name,
                    j.child.link,
                    suggest(&j.child.link)
                ),
            ));
        }
        if joint_of.insert(j.child.link.as_str(), j).is_some() {
            return Err(Error::input(
                attr_loc("joint", &j.name, &["child"], "link"),
                format!("link '{}' is the child of two joints", j.child.link),
            ));
        }
    }
    let roots: Vec<&urdf_rs::Link> = robot
        .links
        .iter()
        .filter(|l| !joint_of.contains_key(l.name.as_str()))
        .collect();
    let [root] = roots.as_slice() else {
        let names: Vec<&str> = roots.iter().map(|l| l.name.as_str()).collect();
        // the first root is taken for the track frame: the next one is the link to attach
        let at = names
            .get(1)
            .map_or_else(|| Location::file(&src.path), |n| loc_of("link", n));
        return Err(Error::input(
            at,
            format!(
                "a URDF model has one root link (the track frame), found {}: {}",
                names.len(),
                names.join(", ")
            ),
        ));
    };
    if root.inertial.mass.value != 0.0 {
        return Err(Error::input(
            loc_of("link", &root.name),
            format!(
                "the root link '{}' is the track frame and has no mass: add a massless root link and a joint to it",
                root.name
            ),
        ));
    }

    let mut bodies = Vec::new();
    for link in &robot.links {
        let m = link.inertial.mass.value;
        if link.name == root.name || m == 0.0 {
            continue;
        }
        let lloc = loc_of("link", &link.name);
        if !(m > 0.0 && m.is_finite()) {
            return Err(Error::input(
                attr_loc("link", &link.name, &["inertial", "mass"], "value"),
                format!("link '{}': mass must be positive (found {m})", link.name),
            ));
        }
        // the chain of joints from the root down to this link
        let mut chain: Vec<&urdf_rs::Joint> = Vec::new();
        let mut at = link.name.as_str();
        while let Some(j) = joint_of.get(at) {
            if chain.len() > robot.joints.len() {
                return Err(Error::input(
                    loc_of("joint", &j.name),
                    format!("the joints above link '{}' form a cycle", link.name),
                ));
            }
            chain.push(j);
            at = j.parent.link.as_str();
            if at != root.name
                && let Some(parent) = robot.links.iter().find(|l| l.name == at)
                && parent.inertial.mass.value != 0.0
            {
                return Err(Error::input(
                    loc_of("joint", &j.name),
                    format!(
                        "joint '{}' connects link '{}' to the body '{at}': the engine has no kinematic constraints between bodies; join '{}' to the root through massless links and connect the bodies with force elements in the side file",
                        j.name, link.name, link.name
                    ),
                ));
            }
        }
        chain.reverse();
        // compose the frames from the root; collect the free coordinates
        let mut rot = IDENTITY;
        let mut pos = [0.0; 3];
        let mut free = [false; 6];
        for j in &chain {
            let jl = attr_loc("joint", &j.name, &["axis"], "xyz");
            let o = apply(&rot, j.origin.xyz.0);
            pos = [pos[0] + o[0], pos[1] + o[1], pos[2] + o[2]];
            rot = mul(&rot, &rpy_matrix(j.origin.rpy.0));
            let axis = || {
                axis_index(apply(&rot, j.axis.xyz.0)).ok_or_else(|| {
                    Error::input(
                        jl.clone(),
                        format!(
                            "joint '{}': its axis must lie along x, y or z of the track frame",
                            j.name
                        ),
                    )
                })
            };
            use urdf_rs::JointType as J;
            match j.joint_type {
                J::Fixed => {}
                J::Prismatic => free[axis()?] = true,
                J::Revolute | J::Continuous => free[3 + axis()?] = true,
                J::Planar => {
                    let n = axis()?;
                    for k in 0..3 {
                        if k != n {
                            free[k] = true;
                        }
                    }
                    free[3 + n] = true;
                }
                J::Spherical => free[3..].iter_mut().for_each(|f| *f = true),
                J::Floating => free.iter_mut().for_each(|f| *f = true),
            }
        }
        if !is_identity(&rot) {
            return Err(Error::input(
                lloc,
                format!(
                    "link '{}': its frame is rotated from the track frame; the engine's body axes are parallel to the track frame (rotate the inertial origin instead)",
                    link.name
                ),
            ));
        }
        let inertial = &link.inertial;
        let c = apply(&rot, inertial.origin.xyz.0);
        let cog = [pos[0] + c[0], pos[1] + c[1], pos[2] + c[2]];
        // inertia tensor from the inertial frame into body axes: J = R I Rᵀ
        let i = &inertial.inertia;
        let tensor = [
            [i.ixx, i.ixy, i.ixz],
            [i.ixy, i.iyy, i.iyz],
            [i.ixz, i.iyz, i.izz],
        ];
        let r = rpy_matrix(inertial.origin.rpy.0);
        let rt = [0, 1, 2].map(|a| [0, 1, 2].map(|b| r[b][a]));
        let j = mul(&mul(&r, &tensor), &rt);
        let all_zero = j.iter().flatten().all(|v| *v == 0.0);
        let e = |v: f64| ExprSrc {
            text: num(v),
            loc: lloc.clone(),
        };
        let inertia = if all_zero {
            None
        } else if j[0][1] == 0.0 && j[0][2] == 0.0 && j[1][2] == 0.0 {
            Some(Spanned::new(
                InertiaSpec::Principal([e(j[0][0]), e(j[1][1]), e(j[2][2])]),
                lloc.clone(),
            ))
        } else {
            // the specification takes products of inertia as ∫ x y dm = −J_xy (spec.rs);
            // URDF gives the tensor's own entries
            Some(Spanned::new(
                InertiaSpec::Tensor([
                    e(j[0][0]),
                    e(j[1][1]),
                    e(j[2][2]),
                    e(-j[0][1]),
                    e(-j[0][2]),
                    e(-j[1][2]),
                ]),
                lloc.clone(),
            ))
        };
        let coordinates = Coord::ALL
            .iter()
            .filter(|c| free[c.index()])
            .map(|&c| CoordSpec {
                coord: Spanned::new(c, lloc.clone()),
                motion: CoordMotion::Free,
            })
            .collect();
        let position: Vec3Src = Spanned::new(cog.map(e), lloc.clone());
        bodies.push(BodySpec {
            name: Spanned::new(link.name.clone(), lloc.clone()),
            mass: e(m),
            inertia,
            position: Some(position),
            coordinates,
            spin: None,
            loc: lloc,
        });
    }

    let mut spec = match side {
        Some(side) => super::yaml::parse(side)?,
        None => Spec {
            path: src.path.clone(),
            name: Spanned::new(robot.name.clone(), Location::file(&src.path)),
            description: None,
            parameters: Vec::new(),
            gravity: None,
            speed: None,
            bodies: Vec::new(),
            elements: Vec::new(),
            templates: Vec::new(),
            instances: Vec::new(),
            outputs: Vec::new(),
            simulation: crate::spec::SimulationSpec::default(),
            initial: Vec::new(),
            track: None,
            analysis: None,
            kinematics: crate::mechanics::Kinematics::default(),
            loc: Location::file(&src.path),
        },
    };
    bodies.append(&mut spec.bodies);
    spec.bodies = bodies;
    spec.path.clone_from(&src.path);
    spec.loc = Location::file(&src.path);
    Ok(spec)
}

/// Joint types urdf-rs reads.
const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// Numeric attributes of an element, and whether each is a vector of three.
fn numeric_attributes(tag: &str) -> &'static [(&'static str, bool)] {
    match tag {
        "origin" => &[("xyz", true), ("rpy", true)],
        "axis" => &[("xyz", true)],
        "mass" => &[("value", false)],
        "inertia" => &[
            ("ixx", false),
            ("ixy", false),
            ("ixz", false),
            ("iyy", false),
            ("iyz", false),
            ("izz", false),
        ],
        "limit" => &[
            ("lower", false),
            ("upper", false),
            ("effort", false),
            ("velocity", false),
        ],
        "dynamics" => &[("damping", false), ("friction", false)],
        _ => &[],
    }
}

/// One element's attributes and children as urdf-rs needs them, with their positions.
fn check_element(src: &Arc<SourceFile>, n: roxmltree::Node<'_, '_>) -> Result<(), Error> {
    let tag = n.tag_name().name();
    for &(name, vector) in numeric_attributes(tag) {
        let Some(a) = n.attribute_node(name) else {
            continue;
        };
        let r = a.range_value();
        let at = || Location::span(src, Span::new(r.start, r.end.max(r.start + 1)));
        let parts: Vec<&str> = a.value().split_whitespace().collect();
        if let Some(bad) = parts.iter().find(|p| p.parse::<f64>().is_err()) {
            return Err(Error::input(
                at(),
                format!("<{tag} {name}>: '{bad}' is not a number"),
            ));
        }
        let want = if vector { 3 } else { 1 };
        if parts.len() != want {
            return Err(Error::input(
                at(),
                format!(
                    "<{tag} {name}> needs {want} number(s), found {}",
                    parts.len()
                ),
            ));
        }
    }
    // what the third-party reader requires
    let required: &[&str] = match tag {
        "mass" => &["value"],
        "inertia" => &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
        "limit" => &["velocity"],
        "link" | "joint" if n.parent().is_some_and(|p| p.tag_name().name() == "robot") => &["name"],
        _ => &[],
    };
    if let Some(a) = required.iter().find(|a| n.attribute(**a).is_none()) {
        return Err(Error::input(
            node_loc(src, n),
            format!("<{tag}> needs the attribute '{a}'"),
        ));
    }
    if tag == "inertial" {
        for child in ["mass", "inertia"] {
            if !n.children().any(|c| c.tag_name().name() == child) {
                return Err(Error::input(
                    node_loc(src, n),
                    format!("<inertial> lacks its <{child}> element"),
                ));
            }
        }
    }
    if tag == "joint" && n.parent().is_some_and(|p| p.tag_name().name() == "robot") {
        match n.attribute_node("type") {
            Some(t) if JOINT_TYPES.contains(&t.value()) => {}
            Some(t) => {
                let r = t.range_value();
                return Err(Error::input(
                    Location::span(src, Span::new(r.start, r.end.max(r.start + 1))),
                    format!(
                        "unknown joint type '{}' (expected one of {}){}",
                        t.value(),
                        JOINT_TYPES.join(", "),
                        crate::diag::closest(t.value(), JOINT_TYPES)
                            .map(|c| format!("; did you mean '{c}'?"))
                            .unwrap_or_default()
                    ),
                ));
            }
            None => {
                return Err(Error::input(node_loc(src, n), "a joint needs a 'type'"));
            }
        }
        for child in ["parent", "child"] {
            let link = n
                .children()
                .find(|c| c.tag_name().name() == child)
                .and_then(|c| c.attribute("link"));
            if link.is_none() {
                return Err(Error::input(
                    node_loc(src, n),
                    format!("a joint needs a <{child} link=\"...\"/>"),
                ));
            }
        }
    }
    Ok(())
}

/// A syntax error of the XML parser at its position; one found at the end of the text (an
/// element never closed) at the end of the file, where the closing tag is missing.
fn xml_error(src: &Arc<SourceFile>, e: &roxmltree::Error) -> Error {
    use roxmltree::Error as X;
    let loc = match e {
        X::UnclosedRootNode | X::UnexpectedEndOfStream => {
            let text = &src.text;
            let last = text.rfind('\n').map_or(0, |i| i + 1);
            let line = text.matches('\n').count() + 1;
            Location::line_col(&src.path, line, text[last..].chars().count() + 1)
        }
        X::NoRootNode => Location::file(&src.path),
        X::DtdDetected => {
            let at = src.text.find("<!DOCTYPE").unwrap_or(0);
            Location::span(src, Span::new(at, at + 1))
        }
        _ => {
            let p = e.pos();
            Location::line_col(&src.path, p.row as usize, p.col as usize)
        }
    };
    // the parser's text ends with its own position, which the location already gives
    let msg = e.to_string();
    let msg = match msg.rsplit_once(" at ") {
        Some((m, pos)) if pos.split(':').all(|n| n.parse::<u32>().is_ok()) => m.to_string(),
        _ => msg,
    };
    Error::input(loc, format!("not a well-formed URDF (XML) file: {msg}"))
}

/// Deepest element nesting of a URDF file: far beyond any robot (robot, link, inertial,
/// origin), well within the stack of the third-party reader's recursive descent.
pub const MAX_XML_DEPTH: usize = 64;

/// Refuse elements nested deeper than [`MAX_XML_DEPTH`] (the root element is at depth 1),
/// at the first one too deep.
fn check_depth(src: &Arc<SourceFile>, root: roxmltree::Node<'_, '_>) -> Result<(), Error> {
    let mut stack = vec![(root, 1usize)];
    while let Some((n, depth)) = stack.pop() {
        if depth > MAX_XML_DEPTH {
            return Err(Error::input(
                node_loc(src, n),
                format!("elements nested deeper than {MAX_XML_DEPTH} levels"),
            ));
        }
        // in reverse, so that the first child is visited first
        let children: Vec<_> = n.children().filter(roxmltree::Node::is_element).collect();
        stack.extend(children.into_iter().rev().map(|c| (c, depth + 1)));
    }
    Ok(())
}

fn node_loc(src: &Arc<SourceFile>, n: roxmltree::Node<'_, '_>) -> Location {
    let r = n.range();
    Location::span(src, Span::new(r.start, r.end.max(r.start + 1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_text(text: &str) -> Result<Spec, Error> {
        parse(&SourceFile::new("m.urdf", text.to_string()), None)
    }

    const CAR: &str = r#"<?xml version="1.0"?>
<robot name="car">
  <link name="world"/>
  <link name="body_z"/>
  <link name="body">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="100"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/>
    </inertial>
  </link>
  <joint name="bounce" type="prismatic">
    <origin xyz="0 0 1.5"/>
    <parent link="world"/><child link="body_z"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="pitch" type="revolute">
    <parent link="body_z"/><child link="body"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
"#;

    #[test]
    fn links_and_joints_become_bodies_and_free_coordinates() {
        let s = parse_text(CAR).unwrap_or_else(|e| panic!("{}", e.render()));
        assert_eq!(s.name.value, "car");
        assert_eq!(s.bodies.len(), 1);
        let b = &s.bodies[0];
        assert_eq!(b.name.value, "body");
        assert_eq!(b.mass.text, "100.0");
        let p: Vec<&str> = b
            .position
            .as_ref()
            .unwrap()
            .value
            .iter()
            .map(|e| e.text.as_str())
            .collect();
        assert_eq!(p, ["0.5", "0", "1.5"]);
        let free: Vec<Coord> = b.coordinates.iter().map(|c| c.coord.value).collect();
        assert_eq!(free, [Coord::Z, Coord::Pitch]);
        assert!(matches!(
            b.inertia.as_ref().unwrap().value,
            InertiaSpec::Principal(_)
        ));
        assert_eq!(b.name.loc.prefix().unwrap(), "m.urdf:5:3");
    }

    #[test]
    fn bad_urdf_is_reported_with_a_position() {
        let cases = [
            (CAR.replace("</robot>", ""), "m.urdf:", "well-formed"),
            (
                CAR.replace("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 1 1\"/>"),
                // the attribute's value
                "m.urdf:19:16",
                "axis must lie along",
            ),
            (
                CAR.replace("<link name=\"body_z\"/>", "<link name=\"body_z\"><inertial><mass value=\"5\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"),
                "m.urdf:17:3",
                "no kinematic constraints",
            ),
            (
                CAR.replace("<link name=\"world\"/>", "<link name=\"world\"><inertial><mass value=\"5\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"),
                "m.urdf:3:3",
                "track frame",
            ),
            (CAR.replace("parent link=\"world\"", "parent link=\"wrld\""), "m.urdf:14:19", "unknown parent link 'wrld'"),
            ("<robot name=\"x\"><link name=\"a\"/><link name=\"b\"/></robot>".into(), "m.urdf", "one root link"),
        ];
        for (text, prefix, words) in cases {
            let e = parse_text(&text).unwrap_err().to_string();
            assert!(e.starts_with(prefix), "{e}");
            assert!(e.contains(words), "{e}");
        }
    }
}
