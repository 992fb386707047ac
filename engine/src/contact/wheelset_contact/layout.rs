//! The layout of [`WheelsetContactFn`](super::WheelsetContactFn): its inputs and outputs,
//! the constants its kernels share, and the rows of partials a caller asks for.

/// Inputs of [`WheelsetContactFn`]: the wheelset's motion relative to the track (`y − y_a`,
/// `z − z_v`, `φ − φ_t` and their rates), its yaw, its absolute longitudinal, pitch and yaw
/// rates, and the vertical load the rails carry (track-following normal contact; unused by
/// the elastic one).
pub mod input {
    pub const Y: usize = 0;
    pub const Z: usize = 1;
    pub const ROLL: usize = 2;
    pub const YAW: usize = 3;
    pub const Y_DOT: usize = 4;
    pub const Z_DOT: usize = 5;
    pub const ROLL_DOT: usize = 6;
    pub const X_DOT: usize = 7;
    pub const PITCH_DOT: usize = 8;
    pub const YAW_DOT: usize = 9;
    pub const LOAD: usize = 10;
    pub const COUNT: usize = 11;
}

/// Outputs of [`WheelsetContactFn`].
pub mod output {
    /// Generalised forces on the wheelset, x, y, z, roll, pitch, yaw (track frame, at its
    /// centre: both wheels' forces, their moments and the spin moments).
    pub const GENERALISED: usize = 0;
    /// The first of each wheel's quantities ([`super::WHEEL_QUANTITIES`]), left then right.
    pub const WHEEL: usize = 6;
    pub const SUM_Y: usize = WHEEL + 2 * super::WHEEL_QUANTITIES.len();
    /// The table's wheelset roll and height at the lateral displacement.
    pub const ROLL_TABLE: usize = SUM_Y + 1;
    pub const Z_TABLE: usize = SUM_Y + 2;
    /// Hertz constants K_H of the two wheels [N/m^{3/2}].
    pub const HERTZ_CONSTANT: usize = SUM_Y + 3;
    pub const COUNT: usize = SUM_Y + 5;
}

/// Per wheel, in output order: name and unit.
pub const WHEEL_QUANTITIES: [(&str, &str); 16] = [
    ("N", "N"),
    ("Fx", "N"),
    ("Fy", "N"),
    ("Mz", "N m"),
    ("xi_x", "-"),
    ("xi_y", "-"),
    ("spin", "1/m"),
    ("Y", "N"),
    ("Q", "N"),
    ("YQ", "-"),
    ("radius", "m"),
    ("gamma", "rad"),
    ("contact_y", "m"),
    ("a", "m"),
    ("b", "m"),
    ("approach", "m"),
];

/// Index of wheel `i`'s quantity `name` among the outputs.
pub fn wheel_output(i: usize, name: &str) -> usize {
    let k = WHEEL_QUANTITIES
        .iter()
        .position(|(n, _)| *n == name)
        .expect("a wheel quantity");
    output::WHEEL + i * WHEEL_QUANTITIES.len() + k
}

pub(super) const NIN: usize = input::COUNT;
pub(super) const NOUT: usize = output::COUNT;

/// The smallest relative lateral curvature B [1/m] passed to Hertz: near-conformal contact
/// (B → 0) is outside Hertz theory; the contact is then treated as a very elongated ellipse.
pub(super) const B_MIN: f64 = 1e-3;

/// A small positive load [N] below which Y/Q is not meaningful (its denominator is clamped).
pub(super) const Q_SMALL: f64 = 1.0;

/// The rows of partials [`WheelsetContactFn::hand_derived`](super::WheelsetContactFn) computes:
/// those of the generalised forces asked for (a model's Jacobian reads only those of its
/// wheelset's degrees of freedom), and those of every other output or none.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Rows {
    pub(super) forces: [bool; 6],
    pub(super) channels: bool,
}

impl Rows {
    pub(super) const ALL: Self = Self {
        forces: [true; 6],
        channels: true,
    };

    /// From a mask over every output (`ExternalFn::eval_rows`).
    pub(super) fn asked(rows: &[bool]) -> Self {
        Self {
            forces: std::array::from_fn(|k| rows[k]),
            // a model's Jacobian reads the generalised forces' rows only, unless other
            // outputs enter its right-hand side
            channels: rows[output::WHEEL..].iter().fold(false, |a, r| a | r),
        }
    }
}
