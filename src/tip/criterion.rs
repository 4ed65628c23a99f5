//! The direction criterion (paper eqs. 3-5; `docs/method.md`, "Direction"). The
//! closed-form LEFM kink angles it is verified against are in [`crate::tip::lefm`].
//!
//! # Ring sampling
//! Around the tip x_tip, with the current crack direction at angle phi_c, the recovered
//! (continuous, [`crate::tip::recovery`]) stress and strain energy density are sampled on rings of
//! radii r_1 < ... < r_n at angles
//!
//! ```text
//!   theta_j = -Theta + j dtheta,  j = 0..N,  N = round(2 Theta / dtheta_asked),
//!   dtheta = 2 Theta / N                      (theta from the crack direction, CCW > 0)
//!   x_j = x_tip + r (cos phi_j, sin phi_j),   phi_j = phi_c + theta_j
//!   sigma_norm = n . sigma . n,  n = (-sin phi_j, cos phi_j)            [Pa]
//!              = s_xx sin^2 phi - 2 s_xy sin phi cos phi + s_yy cos^2 phi
//!   SED        = W, the stored energy density at x_j                    [J/m^3]
//! ```
//!
//! # Local extrema (paper: "only local maxima and minima were considered")
//! On each ring a sample is a local maximum of sigma_norm if it is larger than its left
//! neighbour and not smaller than its right one; both neighbours must be samples inside the
//! body. Samples outside the body (the ring crosses a free surface or a hole, `eval` is
//! `None`) are skipped and split the ring into runs; the ends of the range and of each run
//! are never extrema. The peak is refined by the least-squares parabola
//! v ~ c0 + c1 x + c2 x^2 through the samples within +-10 deg
//! ([`REFINE_HALF_WINDOW_RAD`], at least one sample each side) of the discrete extremum in
//! the same run: theta* = theta_j + dtheta (-c1 / (2 c2)). The extremum is kept only if the
//! parabola has the right curvature and its vertex lies inside the window; this discards
//! wiggles of a monotone curve. Why a window rather than the three samples: linear
//! triangles interpolate the recovered field piecewise linearly, so a ring's curve has a
//! kink at every element edge it crosses, and a three-point parabola locks onto a kink
//! (errors up to about one element's angular width h / r were measured on unstructured
//! meshes). On the exact Williams field, the +-10 deg window shifts the extremum by at most
//! 0.07 deg (MTS and SED, all mixities).
//!
//! - several local maxima of sigma_norm on one ring: the largest is taken, unless others
//!   are comparable to it; then the robust rule of [`crate::tip::rings`] picks among them
//!   by the other rings, and rejects a ring that disagrees with the others;
//! - local minima of SED are admissible only where sigma_norm > 0 at the sample (the radial
//!   plane is in tension and can open). This is the sampled form of the closed-form rule
//!   "the SED minimum on the side opposite the sign of K_II"
//!   ([`crate::tip::lefm::min_sed_angle`]): the
//!   second (spurious) SED minimum of the Williams field always lies where sigma_norm < 0
//!   (checked for K_II/K_I from 0 to infinity). Among admissible minima the smallest is
//!   taken, with the same robust rule;
//! - a ring without an (admissible) extremum contributes nothing to the set.
//!
//! theta_P is the mean of the kept set (paper eq. 5): sigma_norm maxima and SED minima
//! together ([`Criterion::Mean`]; if only one kind was found, the mean of that kind), or one
//! kind only ([`Criterion::SigmaNorm`], [`Criterion::Sed`]); the K-based criteria
//! ([`crate::tip::kink`]) record this mean of both kinds and take their own angle. If the
//! set is empty, theta_P = 0 (straight ahead) and [`Direction::fallback`] says why. Every
//! ring's verdict (kept, rejected, why) is in [`Direction::rings`].
//!
//! # Finite strain
//! The direction is taken in the reference configuration, where the mesh lives: the rings
//! are drawn around the reference tip, and at each reference point the caller's element
//! values are used as given (for the neo-Hookean solver: the Cauchy stress and the stored
//! energy W per reference volume). n is the reference normal, so sigma_norm is not exactly
//! the traction on the deformed radial plane; the two agree to the order of the local
//! rotation and stretch of the radial direction, which are small at the sampling radii
//! for the gelatin case before tearing (the tip opens but the material ahead of the tip is
//! stretched mostly along the loading axis, normal to the crack). The increment is then
//! added in the reference configuration, which is what the next mesh needs.
//!
//! # Trigger
//! [`trigger_value`] is the largest sigma_norm over the innermost ring's samples (not only
//! local maxima). It reads only a [`TipPatch`]: the triangles within the outermost ring,
//! whose nodal values are recovered from the elements around them only.

use serde::Serialize;

use crate::case::{Criterion, Propagation, RingRule};
use crate::fem::material::Lame;
use crate::fem::values::{linear_element_value, N_COMP};
use crate::mesh::locate::triangle_coords;
use crate::mesh::Mesh;
use crate::tip::kink::TipK;
use crate::tip::recovery::{solve3, RecoveredField, Recovery};
use crate::tip::rings::{self, RingExtrema, RingPick, RingReport};

/// Anything that gives `[s_xx, s_yy, s_xy, W]` at a point, `None` outside the body.
pub trait FieldSampler {
    /// The field at `p` \[m\], on side `side_hint` of a crack face (see [`crate::tip::recovery`]).
    fn sample(&self, p: [f64; 2], side_hint: i8) -> Option<[f64; N_COMP]>;
}

impl FieldSampler for RecoveredField<'_> {
    fn sample(&self, p: [f64; 2], side_hint: i8) -> Option<[f64; N_COMP]> {
        self.eval(p, side_hint)
    }
}

impl<F: Fn([f64; 2], i8) -> Option<[f64; N_COMP]>> FieldSampler for F {
    fn sample(&self, p: [f64; 2], side_hint: i8) -> Option<[f64; N_COMP]> {
        self(p, side_hint)
    }
}

/// The outcome of the direction criterion at one tip.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Direction {
    /// theta_P \[deg\], from the current crack direction, CCW positive.
    pub theta_p_deg: f64,
    /// Per radius: the sigma_norm maximum \[deg\], `None` where the ring had none.
    pub theta_norm_deg: Vec<Option<f64>>,
    /// Per radius: the admissible SED minimum \[deg\], `None` where the ring had none.
    pub theta_sed_deg: Vec<Option<f64>>,
    /// Largest sampled sigma_norm on the innermost ring \[Pa\] (the trigger value); NaN if
    /// no sample of that ring lies inside the body.
    pub sigma_norm_max_inner: f64,
    /// Why straight ahead was taken, when it was.
    pub fallback: Option<String>,
    /// Number of ring samples outside the body (all rings).
    pub samples_outside: usize,
    /// Per ring: the verdict of the robust rule on its extrema ([`crate::tip::rings`]).
    pub rings: Vec<RingReport>,
    /// The ring criteria's angles on the kept extrema \[deg\]: the mean of both kinds, of
    /// the sigma_norm maxima, of the SED minima; `None` where the set is empty.
    pub rings_mean_deg: Option<f64>,
    pub rings_sigma_norm_deg: Option<f64>,
    pub rings_sed_deg: Option<f64>,
    /// The K's, T and the K-based angles at the tip, where the state allows them (small
    /// strain, a domain clear of the boundary; [`crate::tip::kink`]); set by the direction
    /// step, not by the ring criterion.
    pub k: Option<TipK>,
    /// Why `k` is missing, when it is.
    pub k_note: Option<String>,
}

impl Direction {
    /// The unit vector of the new increment: `crack_dir` rotated by theta_P.
    pub fn rotate(&self, crack_dir: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.theta_p_deg.to_radians().sin_cos();
        [
            c * crack_dir[0] - s * crack_dir[1],
            s * crack_dir[0] + c * crack_dir[1],
        ]
    }
}

/// What the ring criterion reads of the case's `propagation` section: the rings, the
/// range and step of the sampling angles, and which extrema make the set (module doc).
/// Built once per run from the case ([`DirectionSettings::new`]; the trigger reads the
/// trigger ring only, [`DirectionSettings::trigger`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionSettings {
    /// Ring radii r_1 < ... < r_n \[m\]; the first is the one [`trigger_value`] reads.
    pub ring_radii: Vec<f64>,
    /// Half-range Theta of the sampling angles \[rad\].
    pub theta_range_rad: f64,
    /// Angle step asked for, dtheta_asked \[rad\].
    pub angle_step_rad: f64,
    /// Which extrema make the set theta_P is the mean of.
    pub criterion: Criterion,
    /// How each ring's extremum is picked and which rings are kept ([`crate::tip::rings`]).
    pub ring_rule: RingRule,
}

impl DirectionSettings {
    /// The direction rings of `propagation` (`ring_radii`, `theta_range`, `angle_step`,
    /// `criterion`).
    pub fn new(propagation: &Propagation) -> Self {
        DirectionSettings {
            ring_radii: propagation.ring_radii.clone(),
            theta_range_rad: propagation.theta_range_rad,
            angle_step_rad: propagation.angle_step_rad,
            criterion: propagation.criterion,
            ring_rule: propagation.ring_rule,
        }
    }

    /// The trigger ring of `propagation` (`trigger_radius`) as the only ring, with the
    /// direction's range, step and criterion.
    pub fn trigger(propagation: &Propagation) -> Self {
        DirectionSettings {
            ring_radii: vec![propagation.trigger_radius],
            ..Self::new(propagation)
        }
    }
}

/// sigma_norm = n . sigma . n with n = (-sin phi, cos phi) \[Pa\].
#[inline]
pub fn sigma_norm(v: [f64; N_COMP], phi: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    v[0] * s * s - 2.0 * v[2] * s * c + v[1] * c * c
}

/// The sampling angles: N + 1 values from -Theta to Theta \[rad\] (module doc).
fn angle_grid(settings: &DirectionSettings) -> (usize, f64, f64) {
    let big_theta = settings.theta_range_rad.abs();
    let asked = settings.angle_step_rad.abs().max(1e-6);
    let n = ((2.0 * big_theta / asked).round() as usize).max(2);
    (n, -big_theta, 2.0 * big_theta / n as f64)
}

/// The largest sigma_norm over the innermost ring's samples \[Pa\] (the trigger value);
/// NaN if no sample of the ring is inside the body. No allocation.
pub fn trigger_value(
    field: &impl FieldSampler,
    tip: [f64; 2],
    crack_dir: [f64; 2],
    settings: &DirectionSettings,
) -> f64 {
    let Some(&r) = settings.ring_radii.first() else {
        return f64::NAN;
    };
    let phi_c = crack_dir[1].atan2(crack_dir[0]);
    let (n, theta0, dtheta) = angle_grid(settings);
    let mut best = f64::NAN;
    for j in 0..=n {
        let phi = phi_c + theta0 + j as f64 * dtheta;
        let p = [tip[0] + r * phi.cos(), tip[1] + r * phi.sin()];
        if let Some(v) = field.sample(p, 0) {
            let s = sigma_norm(v, phi);
            if !(s <= best) {
                best = s;
            }
        }
    }
    best
}

/// A local extremum on a ring: refined angle \[rad\], refined value, sample index.
#[derive(Debug, Clone, Copy)]
struct Extremum {
    theta: f64,
    value: f64,
    index: usize,
}

/// Half-width of the least-squares window that refines an extremum \[rad\] (module doc).
pub const REFINE_HALF_WINDOW_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// Local maxima of `v` (module doc): interior samples with both neighbours present,
/// v\[j\] > v\[j-1\] and v\[j\] >= v\[j+1\], refined by the least-squares parabola over the
/// samples within `w` samples of j (same run only); kept only if that parabola is concave
/// with its vertex inside the window.
fn local_maxima(v: &[Option<f64>], theta0: f64, dtheta: f64, w: usize, out: &mut Vec<Extremum>) {
    out.clear();
    for j in 1..v.len().saturating_sub(1) {
        let (Some(a), Some(b), Some(c)) = (v[j - 1], v[j], v[j + 1]) else {
            continue;
        };
        if !(b > a && b >= c) {
            continue;
        }
        // Window [lo, hi] within the run.
        let mut lo = j - 1;
        while lo > 0 && j - lo < w && v[lo - 1].is_some() {
            lo -= 1;
        }
        let mut hi = j + 1;
        while hi + 1 < v.len() && hi - j < w && v[hi + 1].is_some() {
            hi += 1;
        }
        // Normal equations of v - v_j = c0 + c1 x + c2 x^2, x = i - j (sample units).
        let mut sx = [0.0f64; 5];
        let mut sv = [0.0f64; 3];
        for (i, vi) in v.iter().enumerate().take(hi + 1).skip(lo) {
            let x = i as f64 - j as f64;
            let y = vi.unwrap_or(b) - b;
            let mut xp = 1.0;
            for k in 0..5 {
                sx[k] += xp;
                if k < 3 {
                    sv[k] += xp * y;
                }
                xp *= x;
            }
        }
        let m = [
            [sx[0], sx[1], sx[2]],
            [sx[1], sx[2], sx[3]],
            [sx[2], sx[3], sx[4]],
        ];
        let Some(coef) = solve3(m, sv, 1e-14) else {
            continue;
        };
        let (c0, c1, c2) = (coef[0], coef[1], coef[2]);
        if !(c2 < 0.0) {
            continue;
        }
        let x_star = -c1 / (2.0 * c2);
        if !(x_star >= lo as f64 - j as f64 && x_star <= hi as f64 - j as f64) {
            continue;
        }
        out.push(Extremum {
            theta: theta0 + (j as f64 + x_star) * dtheta,
            value: b + c0 + c1 * x_star + c2 * x_star * x_star,
            index: j,
        });
    }
}

/// One ring's extrema for the robust rule ([`crate::tip::rings`]): the refined extrema of
/// `ext` that pass `keep`, in degrees, and the range of the ring's samples `v`.
fn ring_extrema(
    ext: &[Extremum],
    v: &[Option<f64>],
    keep: impl Fn(&Extremum) -> bool,
) -> RingExtrema {
    let (lo, hi) = v
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    RingExtrema {
        candidates: ext
            .iter()
            .filter(|e| keep(e))
            .map(|e| (e.theta.to_degrees(), e.value))
            .collect(),
        range: if hi > lo { hi - lo } else { 0.0 },
    }
}

/// Choose the direction theta_P at one tip (module doc). `tip` \[m\]; `crack_dir` a unit
/// vector along the last crack segment pointing out of the crack; the rings, the range,
/// the step and the criterion come from `settings`.
pub fn choose_direction(
    field: &impl FieldSampler,
    tip: [f64; 2],
    crack_dir: [f64; 2],
    settings: &DirectionSettings,
) -> Direction {
    let phi_c = crack_dir[1].atan2(crack_dir[0]);
    let (n, theta0, dtheta) = angle_grid(settings);
    let mut sn: Vec<Option<f64>> = vec![None; n + 1];
    let mut neg_sed: Vec<Option<f64>> = vec![None; n + 1];
    let mut ext = Vec::new();
    let w = ((REFINE_HALF_WINDOW_RAD / dtheta).round() as usize).max(1);
    let mut out = Direction {
        theta_p_deg: 0.0,
        theta_norm_deg: Vec::with_capacity(settings.ring_radii.len()),
        theta_sed_deg: Vec::with_capacity(settings.ring_radii.len()),
        sigma_norm_max_inner: f64::NAN,
        fallback: None,
        samples_outside: 0,
        rings: Vec::with_capacity(settings.ring_radii.len()),
        rings_mean_deg: None,
        rings_sigma_norm_deg: None,
        rings_sed_deg: None,
        k: None,
        k_note: None,
    };
    let (mut norm_rings, mut sed_rings) = (Vec::new(), Vec::new());
    for (k, &r) in settings.ring_radii.iter().enumerate() {
        let outside_before = out.samples_outside;
        for j in 0..=n {
            let phi = phi_c + theta0 + j as f64 * dtheta;
            let p = [tip[0] + r * phi.cos(), tip[1] + r * phi.sin()];
            match field.sample(p, 0) {
                Some(v) => {
                    let s = sigma_norm(v, phi);
                    sn[j] = Some(s);
                    neg_sed[j] = Some(-v[3]);
                    if k == 0 && !(s <= out.sigma_norm_max_inner) {
                        out.sigma_norm_max_inner = s;
                    }
                }
                None => {
                    sn[j] = None;
                    neg_sed[j] = None;
                    out.samples_outside += 1;
                }
            }
        }
        if out.samples_outside > outside_before {
            // The ring leaves the body (a free surface or a hole is nearer than r): its
            // extrema would be those of a cut ring, dominated by the surface. Not used.
            norm_rings.push(None);
            sed_rings.push(None);
            continue;
        }
        local_maxima(&sn, theta0, dtheta, w, &mut ext);
        norm_rings.push(Some(ring_extrema(&ext, &sn, |_| true)));
        local_maxima(&neg_sed, theta0, dtheta, w, &mut ext);
        let admissible = |e: &Extremum| sn[e.index].is_some_and(|s| s > 0.0);
        sed_rings.push(Some(ring_extrema(&ext, &neg_sed, admissible)));
    }
    let rule = settings.ring_rule;
    let (norm_picks, sed_picks) = (
        rings::pick(&norm_rings, rule),
        rings::pick(&sed_rings, rule),
    );
    out.theta_norm_deg = norm_picks.iter().map(|p| p.theta_deg).collect();
    out.theta_sed_deg = sed_picks.iter().map(|p| p.theta_deg).collect();
    let kept = |picks: &[RingPick]| -> Vec<f64> {
        picks
            .iter()
            .filter(|p| p.kept)
            .filter_map(|p| p.theta_deg)
            .collect()
    };
    let (norm, sed) = (kept(&norm_picks), kept(&sed_picks));
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let both: Vec<f64> = norm.iter().chain(sed.iter()).copied().collect();
    out.rings_mean_deg = mean(&both);
    out.rings_sigma_norm_deg = mean(&norm);
    out.rings_sed_deg = mean(&sed);
    out.rings = settings
        .ring_radii
        .iter()
        .zip(norm_picks.into_iter().zip(sed_picks))
        .map(|(&radius_m, (sigma_norm, sed))| RingReport {
            radius_m,
            sigma_norm,
            sed,
        })
        .collect();
    let set: Vec<f64> = match settings.criterion {
        Criterion::SigmaNorm => norm,
        Criterion::Sed => sed,
        // The K-based criteria take their angle from the K's ([`crate::tip::kink`]); the
        // rings' mean is recorded beside it.
        _ => both,
    };
    if set.is_empty() {
        let what = match settings.criterion {
            Criterion::SigmaNorm => "no local maximum of sigma_norm",
            Criterion::Sed => "no admissible local minimum of SED (sigma_norm > 0)",
            _ => "no local maximum of sigma_norm and no admissible local minimum of SED",
        };
        let radii: Vec<String> = settings
            .ring_radii
            .iter()
            .map(|r| format!("{r:.3e}"))
            .collect();
        out.fallback = Some(format!(
            "{what} on any ring (radii [{}] m, theta within +-{:.1} deg, {} of {} samples \
             outside the body): straight ahead",
            radii.join(", "),
            settings.theta_range_rad.to_degrees(),
            out.samples_outside,
            (n + 1) * settings.ring_radii.len()
        ));
    } else {
        out.theta_p_deg = set.iter().sum::<f64>() / set.len() as f64;
    }
    out
}

/// The recovered field over the triangles around one tip only (module doc, "Trigger").
///
/// Located triangles: those whose bounding box comes within 1.05 x the outermost ring
/// radius of the tip, which contain every ring sample. Recovery triangles: every triangle
/// touching a node of the located ones, so the nodal values are the same as those
/// recovered over the whole mesh. Build it once per mesh (O(triangles)); [`TipPatch::update`] then
/// costs only the patch.
#[derive(Debug, Clone)]
pub struct TipPatch<'a> {
    field: RecoveredField<'a>,
    /// Tip position \[m\].
    pub tip: [f64; 2],
}

impl<'a> TipPatch<'a> {
    /// The patch of the triangles within `1.05 max(ring_radii)` of `tip` \[m\].
    pub fn new(mesh: &'a Mesh, tip: [f64; 2], ring_radii: &[f64]) -> Self {
        let radius = 1.05 * ring_radii.iter().copied().fold(0.0, f64::max);
        let mut located = Vec::new();
        for t in 0..mesh.triangles.len() {
            let x = triangle_coords(mesh, t);
            let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for p in x {
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            let dx = (lo[0] - tip[0]).max(0.0).max(tip[0] - hi[0]);
            let dy = (lo[1] - tip[1]).max(0.0).max(tip[1] - hi[1]);
            if dx * dx + dy * dy <= radius * radius {
                located.push(t as u32);
            }
        }
        TipPatch {
            field: RecoveredField::subset(mesh, &located, Recovery::default()),
            tip,
        }
    }

    /// Recover the nodal values from `value(e) = [s_xx, s_yy, s_xy, W]` of triangle e,
    /// called only for the patch's recovery triangles ([`Self::recovery_triangles`]).
    pub fn update(&mut self, value: impl Fn(usize) -> [f64; N_COMP]) {
        self.field.recover(value);
    }

    /// [`Self::update`] with the small-strain linear elastic fields of `u` (flat) \[m\].
    pub fn update_linear(&mut self, u: &[f64], lame: Lame) {
        let mesh = self.field.locator().mesh();
        self.field
            .recover(|e| linear_element_value(mesh, lame, u, e));
    }

    /// The triangles whose element values [`Self::update`] reads.
    pub fn recovery_triangles(&self) -> &[u32] {
        self.field.recovery_triangles()
    }

    /// The recovered field of the patch.
    pub fn field(&self) -> &RecoveredField<'a> {
        &self.field
    }
}

impl FieldSampler for TipPatch<'_> {
    fn sample(&self, p: [f64; 2], side_hint: i8) -> Option<[f64; N_COMP]> {
        self.field.eval(p, side_hint)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{DirectionState, OnCut, Propagation, RingRule, Trigger};

    fn settings(criterion: Criterion, range_deg: f64) -> DirectionSettings {
        DirectionSettings {
            criterion,
            theta_range_rad: range_deg.to_radians(),
            ring_radii: vec![1.0, 2.0],
            angle_step_rad: 0.5f64.to_radians(),
            ring_rule: RingRule::Largest,
        }
    }

    #[test]
    fn settings_from_the_case_take_its_rings_or_the_trigger_ring() {
        let p = Propagation {
            increment_length: 1e-3,
            criterion: Criterion::Sed,
            theta_range_rad: 1.2,
            ring_radii: vec![1.0, 2.0],
            angle_step_rad: 0.01,
            trigger: Trigger::Stress(1.0),
            trigger_radius: 0.5,
            max_increments: 10,
            on_cut: OnCut::Stop,
            trigger_tie: crate::solve::quasi_static::TIE,
            direction_state: DirectionState::Explicit,
            critical_distance: 1e-3,
            rings_from_critical_distance: false,
            ring_rule: RingRule::Largest,
        };
        let d = DirectionSettings::new(&p);
        assert_eq!(d.ring_radii, vec![1.0, 2.0]);
        assert_eq!((d.theta_range_rad, d.angle_step_rad), (1.2, 0.01));
        assert_eq!(d.criterion, Criterion::Sed);
        let t = DirectionSettings::trigger(&p);
        assert_eq!(t.ring_radii, vec![0.5]);
        assert_eq!(
            DirectionSettings {
                ring_radii: vec![1.0, 2.0],
                ..t
            },
            d
        );
    }

    #[test]
    fn ring_criterion_finds_an_analytic_peak_and_refines_it() {
        // Uniaxial stress s along the direction at angle a: n.sigma.n is largest at
        // theta where n is along that axis: phi = a - 90 deg... use a smooth field whose
        // sigma_norm peak is known: sigma = s e e^T, e = (cos b, sin b); n.e is largest
        // for phi = b - 90 deg, i.e. theta = b - 90 deg for a crack along +x.
        let b = (90.0f64 + 17.3).to_radians();
        let (c, s) = (b.cos(), b.sin());
        let field = |_p: [f64; 2], _h: i8| Some([c * c, s * s, c * s, 0.0]);
        let d = choose_direction(
            &field,
            [0.0, 0.0],
            [1.0, 0.0],
            &settings(Criterion::SigmaNorm, 70.5),
        );
        assert!((d.theta_p_deg - 17.3).abs() < 0.01, "{d:?}");
        assert!(d.fallback.is_none());
        assert!((d.sigma_norm_max_inner - 1.0).abs() < 1e-4);
    }

    #[test]
    fn range_end_maximum_is_not_local_and_falls_back_straight_ahead() {
        // sigma_norm peaks at theta = 80 deg, outside +-70.5: monotone on the range.
        let b = (90.0f64 + 80.0).to_radians();
        let (c, s) = (b.cos(), b.sin());
        let field = |_p: [f64; 2], _h: i8| Some([c * c, s * s, c * s, 1.0]);
        let d = choose_direction(
            &field,
            [0.0, 0.0],
            [1.0, 0.0],
            &settings(Criterion::Mean, 70.5),
        );
        assert_eq!(d.theta_p_deg, 0.0);
        assert!(
            d.fallback
                .as_deref()
                .is_some_and(|f| f.contains("straight ahead")),
            "{d:?}"
        );
        assert!(d.theta_norm_deg.iter().all(|t| t.is_none()));
    }

    #[test]
    fn samples_outside_split_the_ring() {
        // A hole at theta in (10, 30) deg: the peak at 20 deg is not found, the count of
        // outside samples is right.
        let b = (90.0f64 + 20.0).to_radians();
        let (c, s) = (b.cos(), b.sin());
        let field = |p: [f64; 2], _h: i8| {
            let th = p[1].atan2(p[0]).to_degrees();
            (!(10.0..=30.0).contains(&th)).then_some([c * c, s * s, c * s, 0.0])
        };
        let d = choose_direction(
            &field,
            [0.0, 0.0],
            [1.0, 0.0],
            &settings(Criterion::SigmaNorm, 70.5),
        );
        assert!(d.fallback.is_some());
        assert!(
            d.samples_outside >= 2 * 39 && d.samples_outside <= 2 * 41,
            "{}",
            d.samples_outside
        );
    }
}
