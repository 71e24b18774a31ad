//! The paper's claims, one by one, checked against what undex measured. Each verdict is
//! computed from the runs' key numbers with the criterion written next to it. The claims,
//! their thresholds with a phrase that says why each is what it is, and the reason a claim
//! fails (as docs/validation.md explains it, with that section as its details) come from
//! the study file; what each claim id compares is here.

use super::study::Claim;
use super::{artificial_slab, find, real_slab, water, Done};
use serde::{Deserialize, Serialize};

/// (R/a, peak pressure, arrival time) of the gauges the shock reached in the run.
fn gauges(d: &Done) -> Vec<(f64, f64, f64)> {
    let gauges = water(d).map(|k| k.gauges).unwrap_or_default();
    gauges
        .iter()
        .filter_map(|g| Some((g.r_over_a, g.peak_pressure_pa?, g.arrival_time_s.unwrap_or(f64::NAN))))
        .collect()
}

/// Ratios p_m(real)/p_m(artificial) at the gauges both runs measured: (R/a, ratio).
pub fn ratios(done: &[Done], study: &str) -> Vec<(f64, f64)> {
    let (Some(r), Some(a)) = (find(done, study, "real"), find(done, study, "artificial")) else {
        return Vec::new();
    };
    let ga = gauges(a);
    gauges(r).iter().filter_map(|x| ga.iter().find(|y| (y.0 - x.0).abs() < 1e-9).map(|y| (x.0, x.1 / y.1))).collect()
}

/// Smallest R/a beyond which every gauge has |ratio − 1| < tol.
pub fn agreement_distance(ratios: &[(f64, f64)], tol: f64) -> Option<f64> {
    let mut d = None;
    for (k, &(ra, _)) in ratios.iter().enumerate() {
        if ratios[k..].iter().all(|&(_, q)| (q - 1.0).abs() < tol) {
            d = Some(ra);
            break;
        }
    }
    d
}

/// A claim checked: what the paper says, the criterion, what undex measured, and the
/// verdict; where it does not hold, why (from the study file). The fields in alphabetical
/// order, as the study's summary.json has always had them.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checked {
    pub claim: String,
    pub criterion: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub details: Option<String>,
    pub measured: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    pub verdict: String,
}

/// `claim` with its reason and details (from the study file) added where its verdict is
/// not "holds".
fn with_reason(mut claim: Checked, c: &Claim) -> Checked {
    let text = match claim.verdict.as_str() {
        "holds" => return claim,
        "not measured" => "The runs did not give the number this criterion needs.",
        _ => c.reason.as_str(),
    };
    claim.reason = Some(text.to_string());
    claim.details = Some(c.details.clone());
    claim
}

fn verdict(ok: Option<bool>) -> &'static str {
    match ok {
        Some(true) => "holds",
        Some(false) => "does not hold",
        None => "not measured",
    }
}

/// A number as the study file writes it: 5, 2.5, 1e-4, 8.3759e9.
pub(crate) fn num(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-2 || x.abs() >= 1e5) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Evaluate the study's claims, in its order, against the runs (a claim whose runs are
/// not among `done` is left out).
pub fn evaluate(done: &[Done], claims: &[Claim]) -> Vec<Checked> {
    claims.iter().filter_map(|c| evaluate_one(done, c).map(|v| with_reason(v, c))).collect()
}

/// What claim `c` checks, by its id (the ids and the thresholds each needs are listed in
/// `study::CLAIM_KINDS`, which checked them when the study was read).
fn evaluate_one(done: &[Done], c: &Claim) -> Option<Checked> {
    let model = c.model.as_deref().unwrap_or("real");
    Some(match c.id.as_str() {
        "cj_convergence" => {
            let tol = c.threshold("tolerance_percent");
            let d = find(done, &c.job, model)?;
            let k = real_slab(d);
            let q = k.as_ref().and_then(|k| k.final_peak_over_cj);
            let first = k.as_ref().and_then(|k| k.fronts.first()).map(|f| f.peak_over_cj);
            Checked {
                claim: c.claim.clone(),
                criterion: format!(
                    "front peak pressure within {t} % of p_CJ by {end} µs ({} particles; {t} %: {})",
                    k.as_ref().map_or("null".to_string(), |k| k.particles_in_charge.to_string()),
                    tol.why,
                    t = num(tol.value),
                    end = crate::figure_units::number(d.case.spec.time.end_s * 1e6)
                ),
                measured: match (first, q) {
                    (Some(a), Some(b)) => format!(
                        "front peak / p_CJ = {a:.3} at 1 µs, {b:.3} at {:.0} µs",
                        k.as_ref().map_or(0.0, |k| k.final_time_s) * 1e6
                    ),
                    _ => "no front found".into(),
                },
                verdict: verdict(q.map(|q| (q - 1.0).abs() <= tol.value / 100.0)).to_string(),
                reason: None,
                details: None,
            }
        }
        "artificial_initial_pressure" => {
            let tol = c.threshold("relative_tolerance");
            let p0 = c.reference_pa.expect("checked when the study was read");
            let k = artificial_slab(find(done, &c.job, model)?);
            let (lo, hi) = (
                k.as_ref().and_then(|k| k.initial_pressure_min_pa),
                k.as_ref().and_then(|k| k.initial_pressure_max_pa),
            );
            Checked {
                claim: c.claim.clone(),
                criterion: format!(
                    "every charge particle within {t} of {p} Pa at t = 0, at rest ({t}: {})",
                    tol.why,
                    t = num(tol.value),
                    p = num(p0)
                ),
                measured: format!(
                    "{}, max speed {} m/s",
                    match (lo, hi) {
                        (Some(a), Some(b)) if (a - b).abs() <= 1e-9 * b.abs() =>
                            format!("{a:.5e} Pa at every particle"),
                        (a, b) => format!("{:.5e} to {:.5e} Pa", a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN)),
                    },
                    crate::figure_units::number(k.as_ref().map_or(f64::NAN, |k| k.initial_max_speed_m_s))
                ),
                verdict: verdict(
                    lo.zip(hi).map(|(a, b)| (a / p0 - 1.0).abs() < tol.value && (b / p0 - 1.0).abs() < tol.value),
                )
                .to_string(),
                reason: None,
                details: None,
            }
        }
        "near_field_real_higher" => {
            let (r, m) = (c.threshold("r_over_a_max"), c.threshold("min_ratio"));
            let q = ratios(done, &c.job);
            let near: Vec<&(f64, f64)> = q.iter().filter(|(ra, _)| *ra <= r.value + 1e-9).collect();
            if near.is_empty() {
                return None;
            }
            let min = near.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
            let max = near.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
            Checked {
                claim: c.claim.clone(),
                criterion: format!(
                    "p_m(real) / p_m(artificial) > {mv} at every gauge with R/a <= {rv} (R/a <= {rv}: {}; > {mv}: {})",
                    r.why,
                    m.why,
                    rv = num(r.value),
                    mv = num(m.value)
                ),
                measured: format!("ratio {min:.2} to {max:.2} for R/a <= {}", num(r.value)),
                verdict: verdict(Some(min > m.value)).to_string(),
                reason: None,
                details: None,
            }
        }
        "earlier_arrival" => {
            let lead = c.threshold("min_lead_s");
            let ra = c.r_over_a.expect("checked when the study was read");
            let (r, a) = (find(done, &c.job, "real")?, find(done, &c.job, "artificial")?);
            let at = |d: &Done| gauges(d).into_iter().find(|g| (g.0 - ra).abs() < 1e-6).map(|g| g.2);
            let (tr, ta) = (at(r)?, at(a)?);
            Checked {
                claim: c.claim.clone(),
                criterion: if lead.value == 0.0 {
                    format!("arrival time (first half-peak crossing) real < artificial ({})", lead.why)
                } else {
                    let us = crate::figure_units::number(lead.value * 1e6);
                    format!("arrival time (first half-peak crossing) real earlier than artificial by more than {us} µs ({us} µs: {})", lead.why)
                },
                measured: format!(
                    "real {:.2} µs, artificial {:.2} µs (difference {:.2} µs)",
                    tr * 1e6,
                    ta * 1e6,
                    (ta - tr) * 1e6
                ),
                verdict: verdict(Some(tr + lead.value < ta)).to_string(),
                reason: None,
                details: None,
            }
        }
        "far_field_agreement" => {
            let (r, tol) = (c.threshold("r_over_a_min"), c.threshold("tolerance_percent"));
            let q = ratios(done, &c.job);
            if q.is_empty() {
                return None;
            }
            let far: Vec<&(f64, f64)> = q.iter().filter(|(ra, _)| *ra >= r.value - 1e-9).collect();
            let worst = far.iter().map(|x| (x.1 - 1.0).abs()).fold(0.0, f64::max);
            let d = agreement_distance(&q, tol.value / 100.0);
            let (rv, tv) = (num(r.value), num(tol.value));
            Checked {
                claim: c.claim.clone(),
                criterion: format!("|p_m(real)/p_m(artificial) − 1| < {tv} % at every gauge with R/a >= {rv} (R/a >= {rv}: {}; {tv} %: {})", r.why, tol.why),
                measured: format!("largest difference {:.1} % for R/a >= {rv}; within {tv} % for R/a >= {}", worst * 100.0, d.map(|d| format!("{d}")).unwrap_or("— (never)".into())),
                verdict: verdict(if far.is_empty() { None } else { Some(worst < tol.value / 100.0) }).to_string(),
                reason: None,
                details: None,
            }
        }
        "cole_agreement" => {
            let tol = c.threshold("tolerance_percent");
            let ra = c.r_over_a.expect("checked when the study was read");
            let g = water(find(done, &c.job, model)?).map(|k| k.gauges).unwrap_or_default();
            let cole: Vec<(f64, f64)> = g
                .iter()
                .filter(|x| x.r_over_a > ra)
                .filter_map(|x| {
                    let s = x.similitude.as_ref().filter(|s| s.cole_valid)?;
                    Some((x.r_over_a, s.cole.as_ref()?.peak_deviation))
                })
                .collect();
            let worst = cole.iter().map(|x| x.1.abs()).fold(0.0, f64::max);
            Checked {
                claim: c.claim.clone(),
                criterion: format!(
                    "|p_m / p_Cole − 1| <= {t} % at every gauge with R/a > {} inside Cole's validity range ({t} %: {})",
                    num(ra),
                    tol.why,
                    t = num(tol.value)
                ),
                measured: format!(
                    "deviation {} (largest {:.1} %)",
                    cole.iter().map(|(ra, dv)| format!("{:+.1} % at {ra}", dv * 100.0)).collect::<Vec<_>>().join(", "),
                    worst * 100.0
                ),
                verdict: verdict(if cole.is_empty() { None } else { Some(worst <= tol.value / 100.0) }).to_string(),
                reason: None,
                details: None,
            }
        }
        "penney_dasgupta_above" => {
            let m = c.threshold("min_ratio");
            let g = water(find(done, &c.job, model)?).map(|k| k.gauges).unwrap_or_default();
            let pd: Vec<(f64, f64)> = g
                .iter()
                .filter_map(|x| Some((x.r_over_a, x.similitude.as_ref()?.peak_over_penney_dasgupta?)))
                .collect();
            let below: Vec<String> = pd.iter().filter(|x| x.1 <= m.value).map(|x| format!("{}", x.0)).collect();
            Checked {
                claim: c.claim.clone(),
                criterion: format!("p_m / p_PD > {} at every gauge ({})", num(m.value), m.why),
                measured: format!(
                    "p_m/p_PD from {:.2} to {:.2}{}",
                    pd.iter().map(|x| x.1).fold(f64::INFINITY, f64::min),
                    pd.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max),
                    if below.is_empty() { String::new() } else { format!("; below at R/a = {}", below.join(", ")) }
                ),
                verdict: verdict(if pd.is_empty() { None } else { Some(below.is_empty()) }).to_string(),
                reason: None,
                details: None,
            }
        }
        other => unreachable!("claim id {other} was checked when the study was read"),
    })
}
