//! What kind of motion a measured window shows, decided from its event structure and its
//! state, by rules a reader can check by hand (they are listed in the [module
//! docs](super) and in the README).
//!
//! The rules work on [`Measures`], the numbers a window of integration leaves behind, not on
//! the trajectory itself: that keeps them testable on hand-made cases, and keeps the class
//! a pure function of what the YAML file reports.

use serde::{Deserialize, Serialize};

/// The motion classes of issue 5, by the paper's names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionClass {
    /// Torsional stick-slip with the rotor centred (P1).
    StickSlip,
    /// Whirl without wall contact, the rotor whirling forward (E2, P6).
    ForwardWhirl,
    /// Backward whirl rolling over the wall without slip (E4).
    BackwardRollingWhirl,
    /// Whirl with slipping wall contact, no stick at the bit (P4, P5, E3).
    WhirlWithSlip,
    /// Stick-slip with a whirling rotor (P2, P3).
    StickSlipWhirl,
    /// A whirling motion that returns to no finite set of points on the section.
    QuasiPeriodicOrChaotic,
    /// Steady concentric rotation: r ≈ 0, constant rotor speed, no events (E1).
    Equilibrium,
    /// An oscillation about the centre, no stick, that grows through the window (at least
    /// [`GROWING`]-fold, last quarter to first): leaving an unstable equilibrium, not
    /// settled yet.
    GrowingOscillation,
}

impl MotionClass {
    /// Every class, in declaration order.
    pub const ALL: [MotionClass; 8] = [
        MotionClass::StickSlip,
        MotionClass::ForwardWhirl,
        MotionClass::BackwardRollingWhirl,
        MotionClass::WhirlWithSlip,
        MotionClass::StickSlipWhirl,
        MotionClass::QuasiPeriodicOrChaotic,
        MotionClass::Equilibrium,
        MotionClass::GrowingOscillation,
    ];

    /// The snake_case name used in YAML files and summaries.
    pub fn name(self) -> &'static str {
        match self {
            MotionClass::StickSlip => "stick_slip",
            MotionClass::ForwardWhirl => "forward_whirl",
            MotionClass::BackwardRollingWhirl => "backward_rolling_whirl",
            MotionClass::WhirlWithSlip => "whirl_with_slip",
            MotionClass::StickSlipWhirl => "stick_slip_whirl",
            MotionClass::QuasiPeriodicOrChaotic => "quasi_periodic_or_chaotic",
            MotionClass::Equilibrium => "equilibrium",
            MotionClass::GrowingOscillation => "growing_oscillation",
        }
    }
}

/// How the window's motion recurs on the Poincaré section φ̇ = 0 (downward).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "returns")]
pub enum Recurrence {
    /// No events and (r, w) constant to the tolerance: an equilibrium of the polar form.
    Steady,
    /// The section points repeat after this many returns (1 = period one).
    Periodic(u32),
    /// Enough section points, and none of the periods up to [`MAX_PERIOD`] fits.
    Aperiodic,
    /// Too few section points to tell (fewer than the period test needs).
    #[default]
    Undetermined,
}

/// The longest period (in returns to the section) the periodicity test tries.
pub const MAX_PERIOD: usize = 8;

/// The numbers a measured window leaves behind (the class is decided from these alone).
/// The default is an empty window: all zero, recurrence undetermined.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// Length of the window \[s\].
    pub duration: f64,
    /// Time mean of r \[m\] (the counterpart of the rig's mean bending moment).
    pub r_mean: f64,
    pub r_min: f64,
    pub r_max: f64,
    /// Rotor speed w = ω + φ̇ [rad/s].
    pub w_min: f64,
    pub w_max: f64,
    /// Time mean of the bit friction torque T_f [N m].
    pub torque_mean: f64,
    /// Fractions of the window spent sticking at the bit, in wall contact, and rolling over
    /// the wall without slip.
    pub stick_fraction: f64,
    pub contact_fraction: f64,
    pub rolling_fraction: f64,
    /// Time mean of the lateral angular momentum per mass, x ẏ − y ẋ = r² Ω [m²/s]:
    /// positive for forward whirl, negative for backward whirl, free of the polar
    /// singularity at r = 0.
    pub whirl_mean: f64,
    /// Events in the window: stick starts at the bit, reversals of the rotor through w = 0
    /// (a slip into backward rotation or out of it; above ω ≈ 1.84 the stick-slip cycle
    /// P1 has no stick phase but reverses twice a period), contact starts, rolling starts.
    pub stick_events: u32,
    pub reversal_events: u32,
    pub contact_events: u32,
    pub rolling_events: u32,
    /// Events of any kind in the window.
    pub events: u32,
    pub recurrence: Recurrence,
    /// The period of a periodic window [s]: the time of the returns of its recurrence,
    /// at the end of the window (absent unless the recurrence is periodic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    /// How much the motion grew over the window: the larger of the ratios, last quarter to
    /// first, of the spread of w and of the largest r (each at least the steady test's
    /// tolerance). About 1 for a settled motion, below 1 for a transient dying out; 0
    /// where not measured (files written before it).
    #[serde(default)]
    pub growth: f64,
}

/// The thresholds of the rules, in the model's units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Thresholds {
    /// r at or above this counts as whirl \[m\] (default: 10 % of the clearance R_c, ten
    /// times the default imperfection, so that a decaying seed is not taken for whirl).
    pub r_whirl: f64,
}

impl Thresholds {
    /// The defaults for a clearance R_c.
    pub fn for_clearance(r_c: f64) -> Thresholds {
        Thresholds { r_whirl: 0.1 * r_c }
    }
}

/// The class of a window, by the rules of the module docs, applied in this order:
///
/// 1. steady (no events, r and w constant): r below the whirl threshold → `equilibrium`;
///    in contact rolling → `backward_rolling_whirl`; in contact slipping →
///    `whirl_with_slip`; free → `forward_whirl`;
/// 2. whirling (r_max at or above the threshold) and aperiodic on the section →
///    `quasi_periodic_or_chaotic`;
/// 3. any stick, or a reversal of the rotor through w = 0 in a window without wall contact
///    → `stick_slip` if the rotor stays below the whirl threshold, else `stick_slip_whirl`;
/// 4. no stick and below the whirl threshold: growing at least [`GROWING`]-fold over the
///    window → `growing_oscillation` (leaving an unstable equilibrium); else `equilibrium`
///    (concentric rotation, a torsional transient dying out);
/// 5. no stick, whirling, in contact: rolling for all of the contact time and whirling
///    backward → `backward_rolling_whirl`, else `whirl_with_slip`;
/// 6. no stick, whirling, never in contact → `forward_whirl`.
pub fn classify(m: &Measures, th: &Thresholds) -> MotionClass {
    use MotionClass::*;
    let whirling = m.r_max >= th.r_whirl;
    let contact = m.contact_fraction > 0.0 || m.contact_events > 0;
    // The bit comes to a standstill: a stick phase, or — without wall contact — a reversal
    // through w = 0. With contact, reversals are driven by the wall's friction torque
    // F_bT R (the oscillatory whirl of P4), so there only a stick phase counts.
    let stick = m.stick_fraction > 0.0 || m.stick_events > 0 || (m.reversal_events > 0 && !contact);
    // Rolling all the time it is in contact (to the rounding of summed step lengths).
    let rolling_only = contact && m.rolling_fraction >= m.contact_fraction * (1.0 - 1e-9);
    if m.recurrence == Recurrence::Steady {
        return if m.r_mean < th.r_whirl {
            Equilibrium
        } else if contact && rolling_only {
            BackwardRollingWhirl
        } else if contact {
            WhirlWithSlip
        } else {
            ForwardWhirl
        };
    }
    if whirling && m.recurrence == Recurrence::Aperiodic {
        return QuasiPeriodicOrChaotic;
    }
    match (stick, whirling, contact) {
        (true, false, _) => StickSlip,
        (true, true, _) => StickSlipWhirl,
        (false, false, _) if m.growth >= GROWING => GrowingOscillation,
        (false, false, _) => Equilibrium,
        (false, true, true) if rolling_only && m.whirl_mean < 0.0 => BackwardRollingWhirl,
        (false, true, true) => WhirlWithSlip,
        (false, true, false) => ForwardWhirl,
    }
}

/// The growth ([`Measures::growth`]) from which a motion about the centre without stick is
/// `growing_oscillation`: doubling over the three quarters of a window between its first
/// and last quarter (over the default 100 s, an e-folding time under ~110 s). A settled
/// motion has about 1 (the default sweep: 0.99–1.00 on every step not quasi-periodic), a
/// transient dying out less; the torsional growth away from the unstable E1 of `stable-e3`
/// at ω = 1.95 and 2.0 (sweep down) 2.4–2.5.
pub const GROWING: f64 = 2.0;

/// The recurrence of a sequence of section points (each a vector of rotation-invariant
/// coordinates, already scaled so that `tol` is an absolute tolerance on each component).
///
/// Periodic with period k if every point of the second half lies within `tol` of the one
/// k returns later, for the smallest such k ≤ [`MAX_PERIOD`]; the first half is left to
/// the transient. At least k + 2 pairs are needed for a period to be accepted (so that a
/// period-k orbit is seen to repeat at least twice); with fewer points than that for k = 1
/// the result is [`Recurrence::Undetermined`].
pub fn recurrence(points: &[[f64; 4]], tol: f64) -> Recurrence {
    let tail = &points[points.len() / 2..];
    let mut tested = false;
    for k in 1..=MAX_PERIOD {
        if tail.len() < 2 * k + 2 {
            break;
        }
        tested = true;
        let repeats = tail
            .windows(k + 1)
            .all(|w| w[0].iter().zip(&w[k]).all(|(a, b)| (a - b).abs() <= tol));
        if repeats {
            return Recurrence::Periodic(k as u32);
        }
    }
    if tested {
        Recurrence::Aperiodic
    } else {
        Recurrence::Undetermined
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use MotionClass::*;

    const TH: Thresholds = Thresholds { r_whirl: 0.1 };

    /// A window with nothing in it; each case below changes what makes it that case.
    fn base() -> Measures {
        Measures {
            duration: 100.0,
            w_min: 1.0,
            w_max: 1.0,
            torque_mean: -0.15,
            recurrence: Recurrence::Steady,
            ..Measures::default()
        }
    }

    #[test]
    fn each_rule_gives_its_class() {
        let centred = base();
        assert_eq!(classify(&centred, &TH), Equilibrium);

        let rolling = Measures {
            r_mean: 1.05,
            r_min: 1.05,
            r_max: 1.05,
            contact_fraction: 1.0,
            rolling_fraction: 1.0,
            whirl_mean: -2.0,
            ..base()
        };
        assert_eq!(classify(&rolling, &TH), BackwardRollingWhirl);
        let slipping_contact = Measures {
            rolling_fraction: 0.0,
            ..rolling.clone()
        };
        assert_eq!(classify(&slipping_contact, &TH), WhirlWithSlip);
        let free_whirl = Measures {
            r_mean: 0.5,
            r_max: 0.5,
            whirl_mean: 0.3,
            ..base()
        };
        assert_eq!(classify(&free_whirl, &TH), ForwardWhirl);

        let stick_slip = Measures {
            r_max: 0.01,
            w_min: 0.0,
            w_max: 3.0,
            stick_fraction: 0.3,
            stick_events: 10,
            events: 20,
            recurrence: Recurrence::Periodic(1),
            ..base()
        };
        assert_eq!(classify(&stick_slip, &TH), StickSlip);
        // Above ω ≈ 1.84 P1 has no stick phase, only reversals through w = 0.
        let reversing = Measures {
            stick_fraction: 0.0,
            stick_events: 0,
            reversal_events: 20,
            w_min: -0.4,
            ..stick_slip.clone()
        };
        assert_eq!(classify(&reversing, &TH), StickSlip);
        let reversing_whirl = Measures {
            r_mean: 0.5,
            r_max: 0.9,
            ..reversing.clone()
        };
        assert_eq!(classify(&reversing_whirl, &TH), StickSlipWhirl);
        // With wall contact, reversals without a stick phase are P4's oscillatory whirl.
        let reversing_in_contact = Measures {
            r_max: 1.3,
            contact_fraction: 0.35,
            contact_events: 10,
            rolling_fraction: 0.13,
            ..reversing_whirl.clone()
        };
        assert_eq!(classify(&reversing_in_contact, &TH), WhirlWithSlip);
        let sticking_in_contact = Measures {
            stick_fraction: 0.01,
            stick_events: 3,
            ..reversing_in_contact.clone()
        };
        assert_eq!(classify(&sticking_in_contact, &TH), StickSlipWhirl);
        let stick_slip_whirl = Measures {
            r_mean: 0.5,
            r_max: 0.9,
            ..stick_slip.clone()
        };
        assert_eq!(classify(&stick_slip_whirl, &TH), StickSlipWhirl);
        let aperiodic = Measures {
            recurrence: Recurrence::Aperiodic,
            ..stick_slip_whirl.clone()
        };
        assert_eq!(classify(&aperiodic, &TH), QuasiPeriodicOrChaotic);
        // Aperiodic at r = 0 is the torsion of a stick-slip cycle with a seed decaying.
        let aperiodic_centred = Measures {
            recurrence: Recurrence::Aperiodic,
            ..stick_slip.clone()
        };
        assert_eq!(classify(&aperiodic_centred, &TH), StickSlip);

        let oscillating_rolling = Measures {
            recurrence: Recurrence::Periodic(1),
            events: 2,
            rolling_events: 2,
            w_min: 2.0,
            w_max: 3.0,
            ..rolling.clone()
        };
        assert_eq!(classify(&oscillating_rolling, &TH), BackwardRollingWhirl);
        let rolling_and_slipping = Measures {
            rolling_fraction: 0.6,
            ..oscillating_rolling.clone()
        };
        assert_eq!(classify(&rolling_and_slipping, &TH), WhirlWithSlip);
        let oscillating_free = Measures {
            recurrence: Recurrence::Periodic(1),
            r_min: 0.2,
            ..free_whirl.clone()
        };
        assert_eq!(classify(&oscillating_free, &TH), ForwardWhirl);
        let torsional_transient = Measures {
            recurrence: Recurrence::Undetermined,
            w_min: 0.9,
            ..base()
        };
        assert_eq!(classify(&torsional_transient, &TH), Equilibrium);
        let dying_out = Measures {
            recurrence: Recurrence::Aperiodic,
            growth: 0.4,
            ..torsional_transient.clone()
        };
        assert_eq!(classify(&dying_out, &TH), Equilibrium);
        let growing = Measures {
            growth: GROWING,
            ..dying_out.clone()
        };
        assert_eq!(classify(&growing, &TH), GrowingOscillation);
    }

    #[test]
    fn every_class_has_a_distinct_name() {
        let names: std::collections::BTreeSet<_> =
            MotionClass::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(names.len(), MotionClass::ALL.len());
        for c in MotionClass::ALL {
            let yaml = yaml_serde::to_string(&c).unwrap();
            assert_eq!(yaml.trim(), c.name());
        }
    }

    #[test]
    fn recurrence_finds_the_period_of_a_cycle_of_points() {
        let cycle = |n: usize, k: usize| -> Vec<[f64; 4]> {
            (0..n).map(|i| [(i % k) as f64, 0.0, 0.0, 0.0]).collect()
        };
        assert_eq!(recurrence(&cycle(20, 1), 1e-3), Recurrence::Periodic(1));
        assert_eq!(recurrence(&cycle(20, 3), 1e-3), Recurrence::Periodic(3));
        // A rotation by an irrational angle never repeats.
        let golden: Vec<[f64; 4]> = (0..60)
            .map(|i| {
                let a = i as f64 * std::f64::consts::PI * (5f64.sqrt() - 1.0);
                [a.cos(), a.sin(), 0.0, 0.0]
            })
            .collect();
        assert_eq!(recurrence(&golden, 1e-3), Recurrence::Aperiodic);
        assert_eq!(recurrence(&cycle(3, 1), 1e-3), Recurrence::Undetermined);
        // A transient in the first half does not matter.
        let mut settling = cycle(20, 2);
        settling[0][0] = 7.0;
        assert_eq!(recurrence(&settling, 1e-3), Recurrence::Periodic(2));
    }
}
