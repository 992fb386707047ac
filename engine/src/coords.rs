//! The coordinates of a body and the quantities an output channel measures: the vocabulary
//! the specification ([`crate::spec`], which re-exports it), the mechanics and the compiler
//! share, kept apart so that the mechanics do not depend on the specification.

/// The six coordinates of a body, in the order of the DOF table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Coord {
    X,
    Y,
    Z,
    Roll,
    Pitch,
    Yaw,
}

impl Coord {
    pub const ALL: [Coord; 6] = [
        Coord::X,
        Coord::Y,
        Coord::Z,
        Coord::Roll,
        Coord::Pitch,
        Coord::Yaw,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        match self {
            Coord::X => "x",
            Coord::Y => "y",
            Coord::Z => "z",
            Coord::Roll => "roll",
            Coord::Pitch => "pitch",
            Coord::Yaw => "yaw",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "x" => Some(Coord::X),
            "y" => Some(Coord::Y),
            "z" => Some(Coord::Z),
            "roll" | "phi" => Some(Coord::Roll),
            "pitch" | "theta" => Some(Coord::Pitch),
            "yaw" | "psi" => Some(Coord::Yaw),
            _ => None,
        }
    }

    pub fn is_rotation(self) -> bool {
        self.index() >= 3
    }
}

/// What an output channel measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Displacement,
    Velocity,
    Acceleration,
    Force,
    Deflection,
}

impl Quantity {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "displacement" | "position" => Some(Quantity::Displacement),
            "velocity" => Some(Quantity::Velocity),
            "acceleration" => Some(Quantity::Acceleration),
            "force" => Some(Quantity::Force),
            "deflection" => Some(Quantity::Deflection),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Displacement => "displacement",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
            Quantity::Force => "force",
            Quantity::Deflection => "deflection",
        }
    }
}
