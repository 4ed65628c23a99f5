//! The verdict on a run that went to its end (issue 12, item 6): a run can finish and still
//! be wrong. What [`judge`] reads in the records, and what it does:
//!
//! | finding                                              | warning | status / exit         |
//! |------------------------------------------------------|---------|-----------------------|
//! | energy balance error above [`ENERGY_WARN`] at a sample | yes   |                       |
//! | ... above [`ENERGY_FAIL`]                            | yes     | `failed`, exit 5      |
//! | no increment                                         | yes     |                       |
//! | every direction fell back (straight ahead)           | yes     |                       |
//! | explicit: fewer than [`MIN_SAMPLES`] history samples before the first trigger | yes | |
//!
//! The balance error is the larger of the sampled largest and the last one of `history.csv` (`(W_ext - U - K - D_coh - D_damp) /
//! W_ext`, samples whose external work is under 1e-3 of the run's peak left out). The
//! paper cases stay within 1.2% (beam, explicit) and 0.6% (gelatin, explicit); quasi-static
//! runs within 1e-15.

use super::records::RunSummary;
use super::{Method, Run};
use crate::Error;

/// Energy balance error above which a run is warned about \[-\].
pub const ENERGY_WARN: f64 = 0.02;
/// Energy balance error above which a run that went to its end is `failed` \[-\].
pub const ENERGY_FAIL: f64 = 0.10;
/// Fewest history samples the load rise to the first trigger should have \[-\]: fewer
/// and the sampled peak load and energies miss the load's shape (issue 12: end_time 1e300
/// gave one row and a peak load 2e4 times too small).
pub const MIN_SAMPLES: usize = 10;

/// What the run's end says about the answer: warnings (sentences), and the error that
/// makes it `failed` if the balance error is above [`ENERGY_FAIL`].
pub(super) fn judge(
    s: &RunSummary,
    fallbacks: usize,
    samples: usize,
) -> (Vec<String>, Option<Error>) {
    let mut w = Vec::new();
    // the sampled largest and the last (a run of one sample has only the last); NaN counts
    // as over every limit
    let (largest, last) = (s.max_energy_balance_error, s.energy_balance_error);
    let e = if largest.is_nan() || last.is_nan() {
        f64::INFINITY
    } else {
        largest.max(last)
    };
    if e > ENERGY_WARN {
        w.push(format!(
            "the energy balance error reached {:.1}% (above {:.0}%): energy is created or lost \
             outside the physics; {}",
            100.0 * e,
            100.0 * ENERGY_WARN,
            if e > ENERGY_FAIL {
                "the run is marked failed"
            } else {
                "treat loads and energies with care"
            }
        ));
    }
    if s.increments == 0 {
        w.push(
            "no increment: the crack never reached the trigger by solver.end_time (loads too \
             small or too short, or a trigger too high?)"
                .into(),
        );
    } else if fallbacks == s.increments {
        w.push(format!(
            "every direction ({} of {}) fell back to straight ahead: the rings found no \
             criterion extremum (rings too large or too small for the mesh?); the path is not \
             a prediction",
            fallbacks, s.increments
        ));
    }
    if s.method == Method::Explicit && samples < MIN_SAMPLES {
        w.push(format!(
            "the load rise to the first trigger is sampled {samples} time(s) in history.csv \
             (fewer than {MIN_SAMPLES}): the peak load and energies miss its shape; lower \
             solver.output_interval or solver.end_time"
        ));
    }
    let fail = (e > ENERGY_FAIL).then_some(Error::EnergyBalance {
        max_error: e,
        limit: ENERGY_FAIL,
    });
    (w, fail)
}

impl Run<'_> {
    /// Judge the run ([`judge`]): its warnings into the summary and to the observer; the
    /// error that fails it, if any.
    pub(super) fn verdict(&mut self) -> Option<Error> {
        let fallbacks = self
            .rec
            .path
            .increments
            .iter()
            .filter(|i| i.fallback.is_some())
            .count();
        let samples = self
            .rec
            .summary
            .samples_before_first_trigger
            .unwrap_or(self.rec.balance.len());
        let (warnings, fail) = judge(&self.rec.summary, fallbacks, samples);
        let note = self.remesh_energy_note();
        for mut w in warnings {
            if let (true, Some(n)) = (w.starts_with("the energy balance error"), &note) {
                w = format!("{w}; {n}");
            }
            self.warn(w);
        }
        fail
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(method: Method, increments: usize, energy: f64) -> RunSummary {
        let case = crate::case::warnings::tests::square_case(0.01);
        let mut s = RunSummary::new(&case);
        s.method = method;
        s.increments = increments;
        s.max_energy_balance_error = energy;
        s
    }

    #[test]
    fn a_sound_run_gets_no_remark() {
        let (w, fail) = judge(&summary(Method::Explicit, 10, 0.012), 2, 200);
        assert!(w.is_empty() && fail.is_none(), "{w:?}");
    }

    #[test]
    fn the_energy_balance_warns_above_two_percent_and_fails_above_ten() {
        let (w, fail) = judge(&summary(Method::Explicit, 10, 0.05), 0, 200);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("5.0%") && fail.is_none());
        let (w, fail) = judge(&summary(Method::QuasiStatic, 10, 0.95), 0, 3);
        assert!(w[0].contains("95.0%") && w[0].contains("failed"), "{w:?}");
        let e = fail.expect("fails");
        assert_eq!(e.exit_code(), 5);
        assert!(e.to_string().contains("95.0%"), "{e}");
        // only the last balance says so (one sample), or it is NaN
        let mut s = summary(Method::Explicit, 9, 0.0);
        s.energy_balance_error = 0.9509;
        assert!(judge(&s, 0, 200).1.is_some());
        s.energy_balance_error = f64::NAN;
        assert!(judge(&s, 0, 200).1.is_some());
    }

    #[test]
    fn no_increment_all_fallbacks_and_coarse_sampling_are_named() {
        let (w, _) = judge(&summary(Method::QuasiStatic, 0, 0.0), 0, 0);
        assert!(w.len() == 1 && w[0].contains("no increment"), "{w:?}");
        let (w, _) = judge(&summary(Method::QuasiStatic, 4, 0.0), 4, 0);
        assert!(w.len() == 1 && w[0].contains("every direction"), "{w:?}");
        let (w, _) = judge(&summary(Method::Explicit, 4, 0.0), 1, 1);
        assert!(w.len() == 1 && w[0].contains("sampled 1 time"), "{w:?}");
    }
}
