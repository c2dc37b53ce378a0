//! `stickwhirl analytics` (the closed forms of a parameter set) and `stickwhirl check`
//! (the closed forms against the continuation).

use crate::check::{check, whirl_parameters};
use crate::session::{Session, write_atomically};
use anyhow::{Context, bail};
use clap::Args;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;
use stickwhirl_analytics as an;

/// Print the closed-form results of Sections 7.2–7.4 for the session's parameters.
///
/// Keys: omega_c, omega_ca, omega_cb, omega_b, omega_d, omega_d_approx, omega_f,
/// drs_domega_f, each with its equation and assumption, and r_p (7.22) over an ω grid.
#[derive(Clone, Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct AnalyticsArgs {
    /// YAML file of the values.
    #[arg(long, value_name = "FILE")]
    pub yaml: Option<PathBuf>,
    /// The r_p table: first ω [rad/s].
    #[arg(long, default_value_t = 0.5)]
    pub omega_from: f64,
    /// The r_p table: last ω [rad/s].
    #[arg(long, default_value_t = 6.0)]
    pub omega_to: f64,
    /// The r_p table: ω step [rad/s].
    #[arg(long, default_value_t = 0.5)]
    pub omega_step: f64,
}

/// Compare every closed form with its numerical counterpart; exit non-zero on a failure.
#[derive(Clone, Debug, Args)]
pub struct CheckArgs {
    /// YAML file of the table.
    #[arg(long, value_name = "FILE")]
    pub yaml: Option<PathBuf>,
}

#[derive(Serialize)]
struct Entry {
    value: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    undefined: Option<String>,
    equation: &'static str,
    assumption: &'static str,
}

#[derive(Serialize)]
struct RpRow {
    omega: f64,
    r_p: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    undefined: Option<String>,
}

/// `stickwhirl analytics`.
pub fn analytics(session: &Session, a: &AnalyticsArgs) -> anyhow::Result<()> {
    for (flag, v) in [
        ("--omega-from", a.omega_from),
        ("--omega-to", a.omega_to),
        ("--omega-step", a.omega_step),
    ] {
        if !v.is_finite() || v < 0.0 {
            bail!("{flag} = {v} is out of range: it must be a finite number >= 0");
        }
    }
    if a.omega_step <= 0.0
        || a.omega_to < a.omega_from
        || (a.omega_to - a.omega_from) / a.omega_step > 1e5
    {
        bail!(
            "--omega-step = {} must be > 0, with --omega-to >= --omega-from and at most 1e5 rows",
            a.omega_step
        );
    }
    super::check_outputs(&[("--yaml", a.yaml.as_deref())])?;
    let w = whirl_parameters(&session.params);
    let forms = an::closed_forms(&w);
    let mut out = super::out::stdout();
    let _ = writeln!(out, "closed forms for session `{}`:", session.name);
    let mut map = serde_yaml_map();
    for f in &forms {
        let shown = match &f.value {
            Ok(v) => format!("{v:.12}"),
            Err(e) => format!("undefined: {e}"),
        };
        let _ = writeln!(
            out,
            "  {:<15} {:>22}   ({}; {})",
            f.key, shown, f.equation, f.assumption
        );
        map.push((
            f.key.to_string(),
            Entry {
                value: f.value.as_ref().ok().copied(),
                undefined: f.value.as_ref().err().map(|e| e.to_string()),
                equation: f.equation,
                assumption: f.assumption,
            },
        ));
    }
    let n = ((a.omega_to - a.omega_from) / a.omega_step).floor() as usize;
    let omegas: Vec<f64> = (0..=n)
        .map(|i| a.omega_from + i as f64 * a.omega_step)
        .collect();
    let table: Vec<RpRow> = an::r_p_table(&w, &omegas)
        .into_iter()
        .map(|(omega, r)| RpRow {
            omega,
            r_p: r.as_ref().ok().copied(),
            undefined: r.err().map(|e| e.to_string()),
        })
        .collect();
    let _ = writeln!(out, "  r_p (7.22, B1 = 0):");
    for row in &table {
        let shown = row
            .r_p
            .map(|r| format!("{r:.9}"))
            .unwrap_or_else(|| format!("undefined: {}", row.undefined.as_deref().unwrap_or("")));
        let _ = writeln!(out, "    omega = {:>8.4}  r_p = {shown}", row.omega);
    }
    if let Some(path) = &a.yaml {
        #[derive(Serialize)]
        struct Doc<'a> {
            session: &'a str,
            #[serde(flatten)]
            values: Ordered<Entry>,
            r_p: Vec<RpRow>,
        }
        let doc = Doc {
            session: &session.name,
            values: Ordered(map),
            r_p: table,
        };
        let text = yaml_serde::to_string(&doc).context("serialising the closed forms")?;
        write_atomically(path, text.as_bytes())
            .with_context(|| format!("--yaml: cannot write {}", path.display()))?;
        let _ = writeln!(out, "wrote {}", path.display());
    }
    Ok(())
}

fn serde_yaml_map() -> Vec<(String, Entry)> {
    Vec::new()
}

/// Key–value pairs serialised as a map in their order.
struct Ordered<T>(Vec<(String, T)>);

impl<T: Serialize> Serialize for Ordered<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// `stickwhirl check`.
pub fn check_command(session: &Session, a: &CheckArgs) -> anyhow::Result<()> {
    super::check_outputs(&[("--yaml", a.yaml.as_deref())])?;
    let rows = check(&session.params).context("the cross-validation could not run")?;
    let mut out = super::out::stdout();
    let _ = writeln!(
        out,
        "{:<15} {:>18} {:>18} {:>10} {:>6}  {:<6} assumption / method",
        "key", "closed form", "numerical", "rel diff", "order", "result"
    );
    for r in &rows {
        let order = r
            .observed_order
            .map(|o| format!("{o:.2}"))
            .unwrap_or_else(|| "-".into());
        let _ = writeln!(
            out,
            "{:<15} {:>18.12} {:>18.12} {:>10.2e} {:>6}  {:<6} {} — {}",
            r.key,
            r.closed_form,
            r.numerical,
            r.relative_difference,
            order,
            if r.pass { "pass" } else { "FAIL" },
            r.assumption,
            r.method
        );
    }
    if let Some(path) = &a.yaml {
        let text = yaml_serde::to_string(&rows).context("serialising the check table")?;
        write_atomically(path, text.as_bytes())
            .with_context(|| format!("--yaml: cannot write {}", path.display()))?;
        let _ = writeln!(out, "wrote {}", path.display());
    }
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| !r.pass)
        .map(|r| r.key.as_str())
        .collect();
    if !failed.is_empty() {
        bail!("{} check(s) failed: {}", failed.len(), failed.join(", "));
    }
    Ok(())
}
