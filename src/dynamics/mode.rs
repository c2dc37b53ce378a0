//! The discrete state of the Filippov system: which side of each switching boundary the
//! trajectory is on, or which sliding mode it is in; the boundaries themselves; and the
//! names of the events logged when a trajectory passes from one mode to another.

use crate::model::Sign;
use serde::Serialize;

/// The two frictional contacts of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactId {
    /// Bit friction T_f(w), relative velocity w (6.5).
    Bit,
    /// Rotor–wall friction F_bT, relative velocity v_rel (6.2–6.3).
    Wall,
}

/// The friction state of one contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Friction {
    /// The relative velocity has this sign; friction from the slip law.
    Slipping(Sign),
    /// Sliding mode: the friction is whatever keeps the relative velocity's rate at zero.
    /// At the bit this is *stick* (w = 0); at the wall it is *pure rolling* (v_rel = 0).
    /// In the switch model it is the stick band |v| < η.
    Sticking,
    /// Switch model only: inside the band |v| < η with the friction at its bound ±,
    /// because holding the velocity would need more than the bound.
    Saturated(Sign),
}

/// The wall state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wall {
    /// r < R_c: no contact force.
    Free,
    /// r > R_c: F_bN = k_b (r − R_c) and the friction state of the contact.
    Contact(Friction),
}

/// A mode of the Filippov system: a smooth vector field. `None` where the form lacks that
/// contact (no bit in the Whirl Model, no wall in the Stick-slip Model).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Mode {
    pub bit: Option<Friction>,
    pub wall: Option<Wall>,
}

impl Mode {
    /// The friction state of a contact, if the contact is closed.
    pub fn friction(&self, c: ContactId) -> Option<Friction> {
        match c {
            ContactId::Bit => self.bit,
            ContactId::Wall => match self.wall {
                Some(Wall::Contact(f)) => Some(f),
                _ => None,
            },
        }
    }

    /// The same mode with contact `c` in friction state `f` (the wall in contact).
    pub fn with(mut self, c: ContactId, f: Friction) -> Mode {
        match c {
            ContactId::Bit => self.bit = Some(f),
            ContactId::Wall => self.wall = Some(Wall::Contact(f)),
        }
        self
    }

    /// Rotor in contact with the wall.
    pub fn in_contact(&self) -> bool {
        matches!(self.wall, Some(Wall::Contact(_)))
    }

    /// The rotor sticks at the bit (w = 0).
    pub fn stick(&self) -> bool {
        self.bit == Some(Friction::Sticking)
    }

    /// The rotor rolls over the wall without slip (v_rel = 0).
    pub fn pure_rolling(&self) -> bool {
        self.wall == Some(Wall::Contact(Friction::Sticking))
    }

    /// A short name for logs: e.g. `bit slip+ | wall rolling`.
    pub fn describe(&self) -> String {
        fn fr(f: Friction, stick: &str) -> String {
            match f {
                Friction::Slipping(Sign::Pos) => "slip+".into(),
                Friction::Slipping(Sign::Neg) => "slip-".into(),
                Friction::Sticking => stick.into(),
                Friction::Saturated(Sign::Pos) => "band(+T)".into(),
                Friction::Saturated(Sign::Neg) => "band(-T)".into(),
            }
        }
        let mut parts = Vec::new();
        if let Some(b) = self.bit {
            parts.push(format!("bit {}", fr(b, "stick")));
        }
        match self.wall {
            Some(Wall::Free) => parts.push("wall free".into()),
            Some(Wall::Contact(f)) => parts.push(format!("wall {}", fr(f, "rolling"))),
            None => {}
        }
        parts.join(" | ")
    }
}

/// What kind of switching boundary a surface is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SurfaceKind {
    /// r = R_c (wall only).
    Gap,
    /// The relative velocity reaches 0 (exact) or the band edge ±η (switch).
    SlipZero,
    /// The sticking friction reaches its bound with this sign: λ = σ b (sliding exit).
    StickLimit(Sign),
    /// Switch model, saturated: the relative velocity leaves the band.
    BandEdge,
    /// Switch model, saturated: holding the velocity becomes possible again.
    Unsaturate,
}

/// A switching surface h(z) = 0 of a mode; h > 0 inside the mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Surface {
    pub contact: ContactId,
    pub kind: SurfaceKind,
}

impl Surface {
    /// The boundary, in the paper's terms, that this surface stands for.
    pub fn boundary(&self) -> Boundary {
        match (self.contact, self.kind) {
            (_, SurfaceKind::Gap) => Boundary::Clearance,
            (ContactId::Bit, SurfaceKind::SlipZero) => Boundary::RotorSpeedZero,
            (ContactId::Wall, SurfaceKind::SlipZero) => Boundary::RelativeVelocityZero,
            (ContactId::Bit, SurfaceKind::StickLimit(_)) => Boundary::StickLimit,
            (ContactId::Wall, SurfaceKind::StickLimit(_)) => Boundary::RollLimit,
            (ContactId::Bit, _) => Boundary::BitBand,
            (ContactId::Wall, _) => Boundary::WallBand,
        }
    }
}

/// The switching surfaces of one mode (at most six: three per contact).
#[derive(Clone, Copy, Debug)]
pub struct Surfaces {
    items: [Surface; 6],
    len: usize,
}

impl Surfaces {
    pub(crate) fn new() -> Self {
        let s = Surface {
            contact: ContactId::Bit,
            kind: SurfaceKind::Gap,
        };
        Surfaces {
            items: [s; 6],
            len: 0,
        }
    }
    pub(crate) fn push(&mut self, s: Surface) {
        self.items[self.len] = s;
        self.len += 1;
    }
    /// The surfaces as a slice.
    pub fn as_slice(&self) -> &[Surface] {
        &self.items[..self.len]
    }
}

/// A switching boundary of the model, in the paper's terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Boundary {
    /// r = R_c.
    #[serde(rename = "r = R_c")]
    Clearance,
    /// w = 0.
    #[serde(rename = "w = 0")]
    RotorSpeedZero,
    /// v_rel = 0.
    #[serde(rename = "v_rel = 0")]
    RelativeVelocityZero,
    /// |T_f| = T_0 needed to hold w = 0.
    #[serde(rename = "|T_f| = T0")]
    StickLimit,
    /// |F_bT| = μ_b F_bN needed to hold v_rel = 0.
    #[serde(rename = "|F_bT| = mu_b F_bN")]
    RollLimit,
    /// Switch model band at the bit, |w| = η or its saturation limit.
    #[serde(rename = "|w| = eta")]
    BitBand,
    /// Switch model band at the wall, |v_rel| = η or its saturation limit.
    #[serde(rename = "|v_rel| = eta")]
    WallBand,
}

/// What happened at an event, per contact that changed state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    StickStart,
    StickEnd,
    ContactStart,
    ContactEnd,
    RollStart,
    RollEnd,
    /// A transversal crossing of w = 0 or v_rel = 0.
    Crossing,
    /// Switch model: entry into the band with saturated friction.
    BandEnter,
    /// Switch model: exit from the band.
    BandExit,
}

impl EventKind {
    /// Every kind, in declaration order.
    pub const ALL: [EventKind; 9] = [
        EventKind::StickStart,
        EventKind::StickEnd,
        EventKind::ContactStart,
        EventKind::ContactEnd,
        EventKind::RollStart,
        EventKind::RollEnd,
        EventKind::Crossing,
        EventKind::BandEnter,
        EventKind::BandExit,
    ];

    /// The snake_case name used in YAML files.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::StickStart => "stick_start",
            EventKind::StickEnd => "stick_end",
            EventKind::ContactStart => "contact_start",
            EventKind::ContactEnd => "contact_end",
            EventKind::RollStart => "roll_start",
            EventKind::RollEnd => "roll_end",
            EventKind::Crossing => "crossing",
            EventKind::BandEnter => "band_enter",
            EventKind::BandExit => "band_exit",
        }
    }
}

/// The event kinds that the change from `old` to `new` makes, in bit-then-wall order
/// (at most three: a contact start that goes straight into rolling, plus a bit change).
pub fn event_kinds(old: &Mode, new: &Mode) -> impl Iterator<Item = EventKind> {
    use EventKind::*;
    use Friction::*;
    fn friction_change(
        a: Friction,
        b: Friction,
        start: EventKind,
        end: EventKind,
    ) -> Option<EventKind> {
        match (a, b) {
            (Slipping(s), Slipping(t)) if s != t => Some(Crossing),
            (x, Sticking) if x != Sticking => Some(start),
            (Sticking, Slipping(_)) | (Sticking, Saturated(_)) => Some(end),
            (Slipping(_), Saturated(_)) => Some(BandEnter),
            (Saturated(_), Slipping(_)) => Some(BandExit),
            _ => None,
        }
    }
    let mut out = [None; 3];
    if let (Some(a), Some(b)) = (old.bit, new.bit) {
        out[0] = friction_change(a, b, StickStart, StickEnd);
    }
    match (old.wall, new.wall) {
        (Some(Wall::Free), Some(Wall::Contact(f))) => {
            out[1] = Some(ContactStart);
            out[2] = (f == Sticking).then_some(RollStart);
        }
        (Some(Wall::Contact(f)), Some(Wall::Free)) => {
            out[1] = (f == Sticking).then_some(RollEnd);
            out[2] = Some(ContactEnd);
        }
        (Some(Wall::Contact(a)), Some(Wall::Contact(b))) => {
            out[1] = friction_change(a, b, RollStart, RollEnd);
        }
        _ => {}
    }
    out.into_iter().flatten()
}
