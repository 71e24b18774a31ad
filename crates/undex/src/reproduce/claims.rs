//! The paper's claims, one by one, checked against what undex measured. Each verdict is
//! computed from the runs' key numbers with the criterion written next to it. The claims,
//! their thresholds with a phrase that says why each is what it is, and the reason a claim
//! fails (as docs/validation.md explains it, with that section as its details) come from
//! the study file; what each claim id compares is here.

use super::study::Claim;
use super::{find, key, Done};
use serde_json::{json, Value};

/// (R/a, peak pressure, arrival time) of the gauges the shock reached in the run.
fn gauges(d: &Done) -> Vec<(f64, f64, f64)> {
    key(d)["gauges"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|g| {
                    Some((
                        g["r_over_a"].as_f64()?,
                        g["peak_pressure_pa"].as_f64()?,
                        g["arrival_time_s"].as_f64().unwrap_or(f64::NAN),
                    ))
                })
                .collect()
        })
        .unwrap_or_default()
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

/// `claim` with its reason and details (from the study file) added where its verdict is
/// not "holds".
fn with_reason(mut claim: Value, c: &Claim) -> Value {
    let text = match claim["verdict"].as_str() {
        Some("holds") => return claim,
        Some("not measured") => "The runs did not give the number this criterion needs.",
        _ => c.reason.as_str(),
    };
    claim["reason"] = json!(text);
    claim["details"] = json!(c.details);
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
pub fn evaluate(done: &[Done], claims: &[Claim]) -> Vec<Value> {
    claims.iter().filter_map(|c| evaluate_one(done, c).map(|v| with_reason(v, c))).collect()
}

/// What claim `c` checks, by its id (the ids and the thresholds each needs are listed in
/// `study::CLAIM_KINDS`, which checked them when the study was read).
fn evaluate_one(done: &[Done], c: &Claim) -> Option<Value> {
    let model = c.model.as_deref().unwrap_or("real");
    Some(match c.id.as_str() {
        "cj_convergence" => {
            let tol = c.threshold("tolerance_percent");
            let d = find(done, &c.job, model)?;
            let k = key(d);
            let q = k["final_peak_over_cj"].as_f64();
            let first = k["fronts"].as_array().and_then(|f| f.first()).and_then(|f| f["peak_over_cj"].as_f64());
            json!({
                "claim": c.claim,
                "criterion": format!(
                    "front peak pressure within {t} % of p_CJ by {end} µs ({} particles; {t} %: {})",
                    k["particles_in_charge"],
                    tol.why,
                    t = num(tol.value),
                    end = crate::figure_units::number(d.case.spec.time.end_s * 1e6)
                ),
                "measured": match (first, q) {
                    (Some(a), Some(b)) => format!("front peak / p_CJ = {a:.3} at 1 µs, {b:.3} at {:.0} µs", k["final_time_s"].as_f64().unwrap_or(0.0) * 1e6),
                    _ => "no front found".into(),
                },
                "verdict": verdict(q.map(|q| (q - 1.0).abs() <= tol.value / 100.0)),
            })
        }
        "artificial_initial_pressure" => {
            let tol = c.threshold("relative_tolerance");
            let p0 = c.reference_pa.expect("checked when the study was read");
            let k = key(find(done, &c.job, model)?);
            let (lo, hi) = (k["initial_pressure_min_pa"].as_f64(), k["initial_pressure_max_pa"].as_f64());
            json!({
                "claim": c.claim,
                "criterion": format!(
                    "every charge particle within {t} of {p} Pa at t = 0, at rest ({t}: {})",
                    tol.why,
                    t = num(tol.value),
                    p = num(p0)
                ),
                "measured": format!(
                    "{}, max speed {} m/s",
                    match (lo, hi) {
                        (Some(a), Some(b)) if (a - b).abs() <= 1e-9 * b.abs() => format!("{a:.5e} Pa at every particle"),
                        (a, b) => format!("{:.5e} to {:.5e} Pa", a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN)),
                    },
                    crate::figure_units::number(k["initial_max_speed_m_s"].as_f64().unwrap_or(f64::NAN))
                ),
                "verdict": verdict(lo.zip(hi).map(|(a, b)| (a / p0 - 1.0).abs() < tol.value && (b / p0 - 1.0).abs() < tol.value)),
            })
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
            json!({
                "claim": c.claim,
                "criterion": format!(
                    "p_m(real) / p_m(artificial) > {mv} at every gauge with R/a <= {rv} (R/a <= {rv}: {}; > {mv}: {})",
                    r.why,
                    m.why,
                    rv = num(r.value),
                    mv = num(m.value)
                ),
                "measured": format!("ratio {min:.2} to {max:.2} for R/a <= {}", num(r.value)),
                "verdict": verdict(Some(min > m.value)),
            })
        }
        "earlier_arrival" => {
            let lead = c.threshold("min_lead_s");
            let ra = c.r_over_a.expect("checked when the study was read");
            let (r, a) = (find(done, &c.job, "real")?, find(done, &c.job, "artificial")?);
            let at = |d: &Done| gauges(d).into_iter().find(|g| (g.0 - ra).abs() < 1e-6).map(|g| g.2);
            let (tr, ta) = (at(r)?, at(a)?);
            json!({
                "claim": c.claim,
                "criterion": if lead.value == 0.0 {
                    format!("arrival time (first half-peak crossing) real < artificial ({})", lead.why)
                } else {
                    let us = crate::figure_units::number(lead.value * 1e6);
                    format!("arrival time (first half-peak crossing) real earlier than artificial by more than {us} µs ({us} µs: {})", lead.why)
                },
                "measured": format!("real {:.2} µs, artificial {:.2} µs (difference {:.2} µs)", tr * 1e6, ta * 1e6, (ta - tr) * 1e6),
                "verdict": verdict(Some(tr + lead.value < ta)),
            })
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
            json!({
                "claim": c.claim,
                "criterion": format!("|p_m(real)/p_m(artificial) − 1| < {tv} % at every gauge with R/a >= {rv} (R/a >= {rv}: {}; {tv} %: {})", r.why, tol.why),
                "measured": format!("largest difference {:.1} % for R/a >= {rv}; within {tv} % for R/a >= {}", worst * 100.0, d.map(|d| format!("{d}")).unwrap_or("— (never)".into())),
                "verdict": verdict(if far.is_empty() { None } else { Some(worst < tol.value / 100.0) }),
            })
        }
        "cole_agreement" => {
            let tol = c.threshold("tolerance_percent");
            let ra = c.r_over_a.expect("checked when the study was read");
            let g = key(find(done, &c.job, model)?)["gauges"].as_array().cloned().unwrap_or_default();
            let cole: Vec<(f64, f64)> = g
                .iter()
                .filter(|x| x["r_over_a"].as_f64().unwrap_or(0.0) > ra && x["cole_valid"].as_bool() == Some(true))
                .filter_map(|x| Some((x["r_over_a"].as_f64()?, x["cole"]["peak_deviation"].as_f64()?)))
                .collect();
            let worst = cole.iter().map(|x| x.1.abs()).fold(0.0, f64::max);
            json!({
                "claim": c.claim,
                "criterion": format!("|p_m / p_Cole − 1| <= {t} % at every gauge with R/a > {} inside Cole's validity range ({t} %: {})", num(ra), tol.why, t = num(tol.value)),
                "measured": format!("deviation {} (largest {:.1} %)", cole.iter().map(|(ra, dv)| format!("{:+.1} % at {ra}", dv * 100.0)).collect::<Vec<_>>().join(", "), worst * 100.0),
                "verdict": verdict(if cole.is_empty() { None } else { Some(worst <= tol.value / 100.0) }),
            })
        }
        "penney_dasgupta_above" => {
            let m = c.threshold("min_ratio");
            let g = key(find(done, &c.job, model)?)["gauges"].as_array().cloned().unwrap_or_default();
            let pd: Vec<(f64, f64)> = g
                .iter()
                .filter_map(|x| Some((x["r_over_a"].as_f64()?, x["peak_over_penney_dasgupta"].as_f64()?)))
                .collect();
            let below: Vec<String> = pd.iter().filter(|x| x.1 <= m.value).map(|x| format!("{}", x.0)).collect();
            json!({
                "claim": c.claim,
                "criterion": format!("p_m / p_PD > {} at every gauge ({})", num(m.value), m.why),
                "measured": format!("p_m/p_PD from {:.2} to {:.2}{}", pd.iter().map(|x| x.1).fold(f64::INFINITY, f64::min), pd.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max), if below.is_empty() { String::new() } else { format!("; below at R/a = {}", below.join(", ")) }),
                "verdict": verdict(if pd.is_empty() { None } else { Some(below.is_empty()) }),
            })
        }
        other => unreachable!("claim id {other} was checked when the study was read"),
    })
}
