//! The parts of a session the notebook adds to the parameters: continuation settings,
//! notes and bookmarks that point at solutions of a figure, and the view state. All are
//! plain data so that the YAML stays readable by hand.

use serde::{Deserialize, Serialize};

/// Continuation settings exposed in the session (the rest are the library's defaults).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// The branches are followed up to this rotary speed ω [rad/s].
    #[serde(deserialize_with = "super::checked::omega_max")]
    pub omega_max: f64,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings { omega_max: 6.0 }
    }
}

impl Settings {
    pub fn validate(&self) -> Result<(), String> {
        use super::checked::{OMEGA_LIMIT, OMEGA_MAX_MIN};
        if self.omega_max.is_finite() && (OMEGA_MAX_MIN..=OMEGA_LIMIT).contains(&self.omega_max) {
            Ok(())
        } else {
            Err(format!(
                "continuation.omega_max = {} must be a finite number in [{OMEGA_MAX_MIN}, {OMEGA_LIMIT}]",
                self.omega_max
            ))
        }
    }
}

/// A solution of a figure: the branch by its label (stable across recomputation, unlike
/// an index into the branch list), the point by its index, and ω to find it again if the
/// branch was recomputed with other steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointRef {
    #[serde(deserialize_with = "super::checked::figure")]
    pub figure: u32,
    pub branch: String,
    #[serde(deserialize_with = "super::checked::point_index")]
    pub index: usize,
    #[serde(deserialize_with = "super::checked::point_omega")]
    pub omega: f64,
}

/// A timestamped note, attached to a point when the cursor was on one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Note {
    /// UTC, ISO 8601 (`2026-12-12T21:05:29Z`).
    pub time: String,
    pub text: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<PointRef>,
}

impl Note {
    pub fn validate(&self) -> Result<(), String> {
        match &self.point {
            Some(p) if !p.omega.is_finite() => Err(format!(
                "notes: the note of {} points at omega = {}, not a finite number",
                self.time, p.omega
            )),
            _ => Ok(()),
        }
    }
}

/// A bookmarked point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bookmark {
    pub time: String,
    pub point: PointRef,
}

/// What the vertical axis of the diagram shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Projection {
    /// The figure's own measure (r / r_max, or min ϕ̇ for Fig. 7b).
    #[default]
    Figure,
    /// r for equilibria, r_max for periodic solutions.
    Radius,
    /// min ϕ̇ over the solution.
    WMin,
    /// The period T of a periodic solution (equilibria are not drawn).
    Period,
    /// The twist φ of the state.
    Phi,
}

impl Projection {
    pub const ALL: [Projection; 5] = [
        Projection::Figure,
        Projection::Radius,
        Projection::WMin,
        Projection::Period,
        Projection::Phi,
    ];
}

/// Where the user was looking.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewState {
    /// The figure shown (6–12, or 5: the sweep).
    #[serde(deserialize_with = "super::checked::figure")]
    pub figure: u32,
    #[serde(default)]
    pub projection: Projection,
    /// A zoom window [ω0, ω1, y0, y1]; none: the whole figure.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zoom: Option<[f64; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cursor: Option<PointRef>,
}

impl Default for ViewState {
    fn default() -> ViewState {
        ViewState {
            figure: 6,
            projection: Projection::Figure,
            zoom: None,
            cursor: None,
        }
    }
}

impl ViewState {
    pub fn validate(&self) -> Result<(), String> {
        if !(5..=12).contains(&self.figure) {
            return Err(format!(
                "view.figure = {} must be the sweep (5) or one of the paper's diagrams, 6 to 12",
                self.figure
            ));
        }
        if let Some(z) = self.zoom
            && !(z.iter().all(|v| v.is_finite()) && z[0] < z[1] && z[2] < z[3])
        {
            return Err(format!(
                "view.zoom = {z:?} must be finite [omega0, omega1, y0, y1] with omega0 < omega1 and y0 < y1"
            ));
        }
        Ok(())
    }
}

/// The current time as UTC ISO 8601, without a date library: days since the epoch to a
/// civil date (H. Hinnant's algorithm).
pub fn now_utc() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    utc_string(secs)
}

pub(crate) fn utc_string(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn utc_dates() {
        assert_eq!(super::utc_string(0), "1970-01-01T00:00:00Z");
        assert_eq!(super::utc_string(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(super::utc_string(1_765_573_529), "2025-12-12T21:05:29Z");
    }
}
