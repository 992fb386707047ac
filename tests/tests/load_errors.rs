//! The bad-input catalogue: every kind of bad model file ends with
//! `file:line:col: message` pointing at the offending line, and never panics.

use engine_tests::compile_text;

const BASE: &str = "name: m
parameters:
  k: 1e5
bodies:
  - name: a
    mass: 100
    free: [z]
elements:
  - {name: s, type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]}
";

/// (description, model text, expected line, expected words in the message)
fn cases() -> Vec<(&'static str, String, usize, &'static str)> {
    vec![
        ("YAML syntax error", "name: m\nbodies: [\n  {name: a, mass: 1\n".into(), 0, ""),
        ("unknown key", BASE.replace("    free: [z]", "    free: [z]\n    colour: red"), 8, "unknown field 'colour'"),
        ("wrong type", BASE.replace("mass: 100", "mass: true"), 6, "wrong type"),
        ("wrong type (list for a number)", BASE.replace("mass: 100", "mass: [1, 2]"), 6, "wrong type"),
        ("missing field", BASE.replace("    mass: 100\n", ""), 5, "missing field 'mass'"),
        ("unknown body", BASE.replace("to: a,", "to: b,"), 9, "unknown body 'b'"),
        ("unknown parameter", BASE.replace("[0, 0, k]", "[0, 0, 2 * k_primary]"), 9, "unknown name 'k_primary'"),
        ("duplicate body", format!("{BASE}  - {{name: s2, type: spring_damper, from: ground, to: a, stiffness: [0, 0, 1]}}\n").replace("    free: [z]\n", "    free: [z]\n  - name: a\n    mass: 3\n"), 8, "body 'a' is defined twice"),
        ("duplicate element", format!("{BASE}  - {{name: s, type: spring_damper, from: ground, to: a, stiffness: [0, 0, 1]}}\n"), 10, "element 's' is defined twice"),
        ("duplicate parameter key", BASE.replace("  k: 1e5\n", "  k: 1e5\n  k: 2e5\n"), 4, "duplicate"),
        ("non-positive mass", BASE.replace("mass: 100", "mass: -100"), 6, "must be positive"),
        ("zero mass", BASE.replace("mass: 100", "mass: k - 1e5"), 6, "must be positive"),
        ("inertia not positive definite", BASE.replace("    free: [z]", "    inertia: [1, -2, 3]\n    free: [z, roll]"), 7, "not positive definite"),
        ("inertia tensor not positive definite", BASE.replace("    free: [z]", "    inertia: {xx: 1, yy: 1, zz: 1, xy: 5}\n    free: [z, roll]"), 7, "not positive definite"),
        ("rotating body without inertia", BASE.replace("free: [z]", "free: [z, yaw]"), 5, "needs an 'inertia'"),
        ("prescribed coordinate without an input", BASE.replace("    free: [z]", "    free: [z]\n    prescribed: {y: }"), 8, "empty value"),
        ("prescribed coordinate with an empty input", BASE.replace("    free: [z]", "    free: [z]\n    prescribed: {y: \"\"}"), 8, "empty expression"),
        ("prescribed motion depending on the state", BASE.replace("    free: [z]", "    free: [z]\n    prescribed: {y: \"k * z\"}"), 8, "unknown name 'z'"),
        ("expression that does not parse", BASE.replace("k: 1e5", "k: \"2 * * 3\""), 3, "expected"),
        ("unknown function", BASE.replace("k: 1e5", "k: \"sine(2)\""), 3, "unknown function 'sine'"),
        ("parameter cycle", BASE.replace("k: 1e5", "k: 2 * j\n  j: k + 1"), 3, "depends on itself"),
        ("unknown coordinate", BASE.replace("free: [z]", "free: [z, w]"), 7, "unknown coordinate 'w'"),
        ("unknown element type", BASE.replace("type: spring_damper", "type: spring"), 9, "unknown element type 'spring'"),
        ("field of another element type", BASE.replace("stiffness: [0, 0, k]", "stiffness: [0, 0, k], clearance: 0.1"), 9, "'clearance' is not a field of a spring_damper"),
        ("unknown template", format!("{BASE}instances:\n  - {{name: f, template: bogy}}\n"), 11, "unknown template 'bogy'"),
        ("unknown output element", format!("{BASE}outputs:\n  - {{element: q, quantity: force, direction: z}}\n"), 11, "unknown element 'q'"),
        ("unknown output quantity", format!("{BASE}outputs:\n  - {{body: a, quantity: jerk, direction: z}}\n"), 11, "unknown quantity 'jerk'"),
        ("initial condition on a fixed coordinate", format!("{BASE}initial:\n  a.x: 0.1\n"), 11, "not a free coordinate"),
        ("unknown integrator", format!("{BASE}simulation:\n  integrator: euler\n"), 11, "unknown integrator 'euler'"),
        ("negative duration", format!("{BASE}simulation:\n  duration: -1\n"), 11, "must be positive"),
        ("force law with an unknown name", BASE.replace("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: force_law, from: ground, to: a, direction: z, force: \"k * x\""), 9, "unknown name 'x'"),
        ("zero direction", BASE.replace("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: force_law, from: ground, to: a, direction: [0, 0, 0], force: \"k * d\""), 9, "non-zero vector"),
        ("reserved parameter name", BASE.replace("k: 1e5", "k: 1e5\n  t: 3"), 4, "reserved"),
        ("empty file", String::new(), 0, "empty"),
    ]
}

#[test]
fn bad_input_catalogue_reports_file_line_and_column() {
    for (what, text, line, words) in cases() {
        let result = std::panic::catch_unwind(|| compile_text(&text));
        let Ok(result) = result else {
            panic!("{what}: the engine panicked");
        };
        let Err(e) = result else {
            panic!("{what}: the model was accepted");
        };
        let msg = e.to_string();
        assert_eq!(e.exit_code(), 2, "{what}: {msg}");
        assert!(msg.starts_with("model.yaml"), "{what}: {msg}");
        if line > 0 {
            let prefix = format!("model.yaml:{line}:");
            assert!(
                msg.starts_with(&prefix),
                "{what}: expected line {line}: {msg}"
            );
        } else if what.contains("syntax") {
            assert!(
                msg.starts_with("model.yaml:")
                    && msg
                        .split(':')
                        .nth(1)
                        .is_some_and(|l| l.parse::<usize>().is_ok()),
                "{what}: {msg}"
            );
        }
        assert!(msg.contains(words), "{what}: expected '{words}' in: {msg}");
        println!("{what}: {msg}");
    }
}

/// A profile name that is neither built in nor a file is reported at its value, with the
/// built-in names and the closest one, not as a file that cannot be read.
#[test]
fn an_unknown_profile_name_lists_the_built_in_ones() {
    let model = include_str!("../../models/examples/suspended_wheelset_s1002.yaml");
    let (line, col) = model
        .lines()
        .enumerate()
        .find_map(|(i, l)| {
            l.find("wheel: S1002")
                .map(|c| (i + 1, c + "wheel: ".len() + 1))
        })
        .expect("the shipped model names its wheel");
    for (bad, hint) in [("S1003", "did you mean 'S1002'?"), ("UIC60", "")] {
        let text = model.replace("wheel: S1002", &format!("wheel: {bad}"));
        let e = compile_text(&text).expect_err("an unknown profile");
        let msg = e.to_string();
        assert_eq!(e.exit_code(), 2, "{msg}");
        assert!(
            msg.starts_with(&format!(
                "model.yaml:{line}:{col}: '{bad}' is neither a built-in wheel profile nor a file"
            )),
            "{msg}"
        );
        assert!(
            msg.contains("built-in wheel profiles: S1002, cone(λ)"),
            "{msg}"
        );
        assert!(msg.contains(hint), "{msg}");
    }
}
