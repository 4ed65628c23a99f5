//! Which ring extrema make the set theta_P is the mean of: the paper's rule and the robust
//! rule of the ring criterion ([`crate::tip::criterion`]; `propagation.ring_rule`), and
//! the per-ring verdict `path.json` records.
//!
//! # The paper's rule (`largest`, the default)
//! Each ring takes its best extremum (the largest sigma_norm maximum, the smallest
//! admissible SED minimum; of equal ones the last in angle order) and every ring that has
//! one is kept. This is the rule of the two paper cases' stored paths.
//!
//! # The robust rule (`robust`; per kind: the sigma_norm maxima, the admissible SED minima)
//! Each ring offers its local extrema, refined ([`crate::tip::criterion`], "Local extrema").
//!
//! 1. *Comparable extrema.* On one ring, an extremum is comparable to the best one if its
//!    value is within [`COMPARABLE_FRACTION`] of the ring's value range (largest minus
//!    smallest sample) of the best. A ring with more than one comparable extremum is
//!    *ambiguous*: which of them is "the" extremum is decided by the other rings.
//! 2. *Reference angle.* The median of every ring's best extremum (a majority of the
//!    rings decides; measured: with the unambiguous rings only, one corrupted ring that
//!    happened to be the only unambiguous one set the reference 31 deg off,
//!    `tests/direction_robust_rings.rs`).
//! 3. *Pick.* An unambiguous ring takes its extremum; an ambiguous ring the comparable one
//!    nearest the reference (reason: "several comparable extrema").
//! 4. *Consistency.* With three rings or more, the median of the picks is taken again, and
//!    a pick more than [`AGREE_TOL_DEG`] from it is rejected (reason: "off the other rings
//!    by ..."). With two rings that disagree by more than that, both are kept (there is no
//!    majority) and the verdict says so; one ring is kept as it is.
//!
//! theta_P is the mean of the kept picks (paper eq. 5 over the kept set).
//!
//! # Why these numbers (measured)
//! The rings of a resolved mesh drift with their radius, not at random: on the beam's first
//! kink the sigma_norm maxima of the rings 5.6, 8.4, 11.2 mm are -13.75, -16.06, -18.40 deg
//! (2.34 deg either side of their median), and on the inclined crack at 45 deg the rings of
//! 4-20 tip sizes spread over 2.2-3.7 deg (README, issue 5). A tolerance under that would
//! reject good rings, so [`AGREE_TOL_DEG`] is 5 deg; the failures the rule is for are far
//! larger (an SED minimum at -28 deg where the other rings and Sih's closed form say -48 to
//! -53 deg: issue 16). `tests/direction_robust_rings.rs` measures the rule on Williams
//! fields with injected noise.

use serde::{Deserialize, Serialize};

use crate::case::RingRule;

/// Tolerance of the consistency step \[deg\] (module doc, "Why these numbers").
pub const AGREE_TOL_DEG: f64 = 5.0;

/// An extremum is comparable to a ring's best if within this fraction of the ring's value
/// range of it \[-\] (module doc).
pub const COMPARABLE_FRACTION: f64 = 0.05;

/// One ring's local extrema of one kind: (angle \[deg\], value) with the value oriented so
/// that larger is better (sigma_norm; -SED), and the ring's value range (largest minus
/// smallest sample of the oriented value).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RingExtrema {
    pub candidates: Vec<(f64, f64)>,
    pub range: f64,
}

/// What became of one ring's extremum of one kind (`path.json`, `rings`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RingPick {
    /// The extremum the rule picked on this ring \[deg\]; null where the ring had none.
    pub theta_deg: Option<f64>,
    /// Whether it is in the set theta_P is the mean of.
    pub kept: bool,
    /// Local extrema found on the ring \[-\].
    pub candidates: usize,
    /// Why it was rejected, or how it was picked when that was not plain; null otherwise.
    pub reason: Option<String>,
}

/// One ring of one direction step (`path.json`, `rings`): its radius and the verdict on
/// its sigma_norm maximum and its SED minimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RingReport {
    /// Ring radius \[m\].
    pub radius_m: f64,
    pub sigma_norm: RingPick,
    pub sed: RingPick,
}

/// The median of `v` (not empty).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The comparable extrema of one ring, best first (module doc, step 1).
fn comparable(r: &RingExtrema) -> Vec<(f64, f64)> {
    let mut c = r.candidates.clone();
    c.sort_by(|a, b| b.1.total_cmp(&a.1));
    let Some(&(_, best)) = c.first() else {
        return c;
    };
    let floor = best - COMPARABLE_FRACTION * r.range.abs();
    c.retain(|e| e.1 >= floor);
    c
}

/// Apply `rule` (module doc) to the extrema of one kind on every ring, in ring order; a
/// ring that left the body is `None`. Returns one verdict per ring.
pub fn pick(rings: &[Option<RingExtrema>], rule: RingRule) -> Vec<RingPick> {
    match rule {
        RingRule::Largest => rings.iter().map(largest).collect(),
        RingRule::Robust => robust(rings),
    }
}

/// Why a ring offers nothing: it left the body, or has no (admissible) extremum.
fn nothing(r: &Option<RingExtrema>) -> RingPick {
    let reason = if r.is_none() {
        "the ring leaves the body"
    } else {
        "no local extremum on the ring"
    };
    RingPick {
        theta_deg: None,
        kept: false,
        candidates: r.as_ref().map_or(0, |r| r.candidates.len()),
        reason: Some(reason.into()),
    }
}

/// The paper's rule on one ring (module doc): its best extremum, kept.
fn largest(r: &Option<RingExtrema>) -> RingPick {
    let best = r.as_ref().and_then(|r| {
        r.candidates
            .iter()
            .copied()
            .max_by(|a, b| a.1.total_cmp(&b.1))
    });
    match best {
        Some((theta, _)) => RingPick {
            theta_deg: Some(theta),
            kept: true,
            candidates: r.as_ref().map_or(0, |r| r.candidates.len()),
            reason: None,
        },
        None => nothing(r),
    }
}

/// The robust rule (module doc, steps 1-4).
fn robust(rings: &[Option<RingExtrema>]) -> Vec<RingPick> {
    let comps: Vec<Option<Vec<(f64, f64)>>> =
        rings.iter().map(|r| r.as_ref().map(comparable)).collect();
    let mut bests: Vec<f64> = comps
        .iter()
        .flatten()
        .filter_map(|c| c.first().map(|e| e.0))
        .collect();
    let reference = (!bests.is_empty()).then(|| median(&mut bests));
    let mut out: Vec<RingPick> = rings
        .iter()
        .zip(&comps)
        .map(|(r, c)| {
            let n = r.as_ref().map_or(0, |r| r.candidates.len());
            let Some(c) = c.as_ref().filter(|c| !c.is_empty()) else {
                return nothing(r);
            };
            let (theta, reason) = match (c.len(), reference) {
                (1, _) | (_, None) => (c[0].0, None),
                (k, Some(rf)) => {
                    let near = c
                        .iter()
                        .map(|e| e.0)
                        .min_by(|a, b| (a - rf).abs().total_cmp(&(b - rf).abs()))
                        .unwrap_or(c[0].0);
                    let why = format!(
                        "{k} comparable extrema: the one nearest the other rings ({rf:.2} deg)"
                    );
                    (near, Some(why))
                }
            };
            RingPick {
                theta_deg: Some(theta),
                kept: true,
                candidates: n,
                reason,
            }
        })
        .collect();
    consistency(&mut out);
    out
}

/// Step 4 of the rule (module doc): reject the picks far from the median of the picks.
fn consistency(out: &mut [RingPick]) {
    let mut picks: Vec<f64> = out.iter().filter_map(|p| p.theta_deg).collect();
    match picks.len() {
        0 | 1 => {}
        2 => {
            let gap = (picks[0] - picks[1]).abs();
            if gap > AGREE_TOL_DEG {
                for p in out.iter_mut().filter(|p| p.theta_deg.is_some()) {
                    let note = format!(
                        "the two rings disagree by {gap:.2} deg (> {AGREE_TOL_DEG} deg) and \
                         neither has a majority: both kept"
                    );
                    p.reason = Some(match p.reason.take() {
                        Some(r) => format!("{r}; {note}"),
                        None => note,
                    });
                }
            }
        }
        _ => {
            let m = median(&mut picks);
            for p in out.iter_mut() {
                let Some(t) = p.theta_deg else { continue };
                if (t - m).abs() > AGREE_TOL_DEG {
                    p.kept = false;
                    p.reason = Some(format!(
                        "off the other rings by {:.2} deg (median {m:.2} deg, tolerance \
                         {AGREE_TOL_DEG} deg)",
                        t - m
                    ));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(c: &[(f64, f64)]) -> Option<RingExtrema> {
        Some(RingExtrema {
            candidates: c.to_vec(),
            range: 1.0,
        })
    }

    #[test]
    fn an_outlying_ring_is_rejected_and_the_others_kept() {
        // The case: SED minima -28 deg on one ring, -48 and -53 on the others.
        let p = robust(&[
            ring(&[(-28.0, 0.9)]),
            ring(&[(-48.0, 0.9)]),
            ring(&[(-53.0, 0.9)]),
        ]);
        assert_eq!(
            p.iter().map(|p| p.kept).collect::<Vec<_>>(),
            [false, true, true]
        );
        assert!(p[0]
            .reason
            .as_deref()
            .unwrap()
            .contains("off the other rings"));
        assert!(p[1].reason.is_none() && p[2].reason.is_none());
    }

    #[test]
    fn an_ambiguous_ring_takes_the_extremum_nearest_the_others() {
        // Ring 1 has two maxima of almost the same value, the larger one spurious.
        let p = robust(&[
            ring(&[(-20.0, 0.9)]),
            ring(&[(35.0, 0.905), (-21.0, 0.9)]),
            ring(&[(-22.0, 0.9)]),
        ]);
        assert_eq!(p[1].theta_deg, Some(-21.0));
        assert!(p.iter().all(|p| p.kept));
        assert!(p[1].reason.as_deref().unwrap().contains("comparable"));
        // A clearly smaller second extremum is not comparable: the best is taken.
        let q = robust(&[ring(&[(10.0, 0.9), (-30.0, 0.5)])]);
        assert_eq!(q[0].theta_deg, Some(10.0));
        assert!(q[0].reason.is_none());
    }

    #[test]
    fn drifting_rings_within_the_tolerance_are_all_kept() {
        // The beam's first kink (module doc): -13.75, -16.06, -18.40 deg.
        let p = robust(&[
            ring(&[(-13.75, 1.0)]),
            ring(&[(-16.06, 1.0)]),
            ring(&[(-18.40, 1.0)]),
        ]);
        assert!(p.iter().all(|p| p.kept && p.reason.is_none()));
        // Two rings that disagree: both kept, and said so.
        let two = robust(&[ring(&[(-10.0, 1.0)]), ring(&[(-30.0, 1.0)])]);
        assert!(two.iter().all(|p| p.kept));
        assert!(two[0].reason.as_deref().unwrap().contains("disagree"));
        // Rings without extrema or outside the body.
        let none = robust(&[None, ring(&[])]);
        assert!(none.iter().all(|p| !p.kept && p.theta_deg.is_none()));
        assert!(none[0]
            .reason
            .as_deref()
            .unwrap()
            .contains("leaves the body"));
    }

    #[test]
    fn the_paper_rule_takes_every_rings_best_and_keeps_all() {
        let rings = [
            ring(&[(-28.0, 0.9)]),
            ring(&[(35.0, 0.905), (-21.0, 0.9)]),
            ring(&[(-53.0, 0.9)]),
            None,
        ];
        let p = pick(&rings, RingRule::Largest);
        let theta: Vec<_> = p.iter().map(|p| p.theta_deg).collect();
        assert_eq!(theta, [Some(-28.0), Some(35.0), Some(-53.0), None]);
        assert_eq!(
            p.iter().map(|p| p.kept).collect::<Vec<_>>(),
            [true, true, true, false]
        );
        // Of equal extrema the last, as the paper rule's max_by always took.
        let tie = pick(&[ring(&[(1.0, 0.5), (2.0, 0.5)])], RingRule::Largest);
        assert_eq!(tie[0].theta_deg, Some(2.0));
    }
}
