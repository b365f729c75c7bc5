//! Brent's method for a root of a continuous function of one variable on a bracket.
//!
//! R. P. Brent, *Algorithms for Minimization without Derivatives* (1973), ch. 4: inverse quadratic
//! interpolation or secant steps, accepted only while they shrink the bracket fast enough, bisection
//! otherwise. The bracket `[a, b]` with `f(a) f(b) ≤ 0` is kept at every step, so the method
//! always converges, superlinearly near a simple root. This is the variant of SciPy's `brentq`
//! (the root finder CCBlade calls), with its stopping rule: the half-width of the bracket below
//! `(xtol + rtol |x|) / 2`, or an exact zero.
#![forbid(unsafe_code)]

/// A root found (or the best estimate when the evaluation cap was hit), with the data the
/// function returned beside its value there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root<T = ()> {
    /// The root estimate `x`.
    pub x: f64,
    /// `f(x)`.
    pub fx: f64,
    /// What the function returned beside `f(x)`.
    pub data: T,
    /// The other end `(x, f(x))` of the final bracket (equal to the root when `f(x) = 0` was
    /// hit at an end given): with the root, a secant slope of `f`.
    pub other: (f64, f64),
    /// Evaluations of `f` made by [`brent`] (the two end values passed in are not counted).
    pub evaluations: u32,
    /// Whether the stopping rule was met within the evaluation cap.
    pub converged: bool,
}

/// The end values passed to [`brent`] do not bracket a root: both have the same sign (or one
/// is not a number).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoBracket {
    /// `(a, f(a))`.
    pub a: (f64, f64),
    /// `(b, f(b))`.
    pub b: (f64, f64),
}

impl std::fmt::Display for NoBracket {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "no sign change on [{}, {}]: f = {} and {}",
            self.a.0, self.b.0, self.a.1, self.b.1
        )
    }
}

impl std::error::Error for NoBracket {}

/// Stopping tolerances of [`brent`]: the bracket half-width must fall below
/// `(xtol + rtol |x|) / 2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Absolute tolerance on `x` (> 0).
    pub xtol: f64,
    /// Relative tolerance on `x` (≥ 0; SciPy's default is `4 ε`).
    pub rtol: f64,
}

/// A point `x` with `f(x)` and the data `f` returned beside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point<T> {
    /// The abscissa.
    pub x: f64,
    /// `f(x)`.
    pub fx: f64,
    /// The data `f` returned beside `f(x)`.
    pub data: T,
}

/// Find a root of `f` in `[a, b]` given `fa = f(a)` and `fb = f(b)` of opposite signs (or one
/// of them zero), with at most `max_evaluations` further evaluations of `f`.
///
/// Returns `Err` when the end values do not bracket a root. When the cap is reached first, the
/// best estimate so far comes back with `converged = false`.
pub fn brent(
    mut f: impl FnMut(f64) -> f64,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    tol: Tolerance,
    max_evaluations: u32,
) -> Result<Root, NoBracket> {
    brent_with(
        |x| (f(x), ()),
        Point {
            x: a,
            fx: fa,
            data: (),
        },
        Point {
            x: b,
            fx: fb,
            data: (),
        },
        tol,
        max_evaluations,
    )
}

/// [`brent`] for a function that returns data beside its value (e.g. the quantities the value
/// was computed from); the root comes back with the data of the evaluation there, so that
/// nothing has to be evaluated again.
pub fn brent_with<T: Copy>(
    mut f: impl FnMut(f64) -> (f64, T),
    a: Point<T>,
    b: Point<T>,
    tol: Tolerance,
    max_evaluations: u32,
) -> Result<Root<T>, NoBracket> {
    let done = |p: Point<T>, other, evaluations, converged| Root {
        x: p.x,
        fx: p.fx,
        data: p.data,
        other,
        evaluations,
        converged,
    };
    if a.fx == 0.0 {
        return Ok(done(a, (a.x, a.fx), 0, true));
    }
    if b.fx == 0.0 {
        return Ok(done(b, (b.x, b.fx), 0, true));
    }
    // Both must be numbers of opposite sign (a NaN fails this test).
    let opposite = a.fx * b.fx < 0.0;
    if !opposite {
        return Err(NoBracket {
            a: (a.x, a.fx),
            b: (b.x, b.fx),
        });
    }
    // cur: the best estimate; blk: the other end of the bracket; pre: the previous estimate.
    // Their data live in three slots and move by index: (x, f(x)) are copied, T is not.
    let mut data = [a.data, b.data, a.data];
    let (mut xpre, mut fpre, mut ipre) = (a.x, a.fx, 0);
    let (mut xcur, mut fcur, mut icur) = (b.x, b.fx, 1);
    let (mut xblk, mut fblk, mut iblk) = (a.x, a.fx, 0);
    let (mut spre, mut scur) = (0.0_f64, 0.0_f64);
    let mut evaluations = 0;
    loop {
        if fpre != 0.0 && fcur != 0.0 && (fpre < 0.0) != (fcur < 0.0) {
            (xblk, fblk, iblk) = (xpre, fpre, ipre);
            spre = xcur - xpre;
            scur = spre;
        }
        if fblk.abs() < fcur.abs() {
            (xpre, fpre, ipre) = (xcur, fcur, icur);
            (xcur, fcur, icur) = (xblk, fblk, iblk);
            (xblk, fblk, iblk) = (xpre, fpre, ipre);
        }
        let delta = 0.5 * (tol.xtol + tol.rtol * xcur.abs());
        let sbis = 0.5 * (xblk - xcur);
        let converged = fcur == 0.0 || sbis.abs() < delta;
        if converged || evaluations >= max_evaluations {
            let root = Point {
                x: xcur,
                fx: fcur,
                data: data[icur],
            };
            return Ok(done(root, (xblk, fblk), evaluations, converged));
        }
        if spre.abs() > delta && fcur.abs() < fpre.abs() {
            let stry = if xpre == xblk {
                // secant (linear interpolation)
                -fcur * (xcur - xpre) / (fcur - fpre)
            } else {
                // inverse quadratic interpolation
                let dpre = (fpre - fcur) / (xpre - xcur);
                let dblk = (fblk - fcur) / (xblk - xcur);
                -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            };
            if 2.0 * stry.abs() < spre.abs().min(3.0 * sbis.abs() - delta) {
                // accept the interpolation
                spre = scur;
                scur = stry;
            } else {
                // bisect
                spre = sbis;
                scur = sbis;
            }
        } else {
            spre = sbis;
            scur = sbis;
        }
        (xpre, fpre, ipre) = (xcur, fcur, icur);
        xcur = if scur.abs() > delta {
            xcur + scur
        } else {
            xcur + delta.copysign(sbis)
        };
        // The slot neither pre (the old cur) nor blk uses; they differ here, as blk and cur
        // always hold different points after the swap above.
        icur = 3 - ipre - iblk;
        let (fx, d) = f(xcur);
        fcur = fx;
        data[icur] = d;
        evaluations += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: Tolerance = Tolerance {
        xtol: 1e-12,
        rtol: 4.0 * f64::EPSILON,
    };

    fn solve(f: impl Fn(f64) -> f64 + Copy, a: f64, b: f64) -> Root {
        brent(f, (a, f(a)), (b, f(b)), TOL, 1000).unwrap()
    }

    #[test]
    fn finds_closed_form_roots() {
        // sqrt(2), cos x = x (Dottie number), e^x = 3 (ln 3), a cubic with one real root.
        let r = solve(|x| x * x - 2.0, 0.0, 2.0);
        assert!((r.x - 2f64.sqrt()).abs() < 1e-12 && r.converged);
        let r = solve(|x: f64| x.cos() - x, 0.0, 1.0);
        assert!((r.x - 0.739_085_133_215_160_6).abs() < 1e-12);
        let r = solve(|x: f64| x.exp() - 3.0, -5.0, 5.0);
        assert!((r.x - 3f64.ln()).abs() < 1e-12);
        let r = solve(|x| x * x * x - 2.0 * x - 5.0, 2.0, 3.0);
        assert!((r.x - 2.094_551_481_542_327).abs() < 1e-12);
    }

    #[test]
    fn superlinear_on_smooth_functions_and_bounded_on_hard_ones() {
        // Bisection alone would take log2(2 / 1e-12) = 41 evaluations.
        let r = solve(|x: f64| x.cos() - x, 0.0, 2.0);
        assert!(r.evaluations <= 10, "{} evaluations", r.evaluations);
        // A root of multiplicity 3: interpolation is slow, bisection must take over; within a
        // few times the bisection count (SciPy's brentq: 123 calls with its two end values).
        let r = solve(|x: f64| (x - 0.3).powi(3), -1.0, 1.0);
        assert!((r.x - 0.3).abs() < 1e-11 && r.converged, "{r:?}");
        assert!(r.evaluations <= 3 * 41, "{} evaluations", r.evaluations);
        // A step function: the root is the jump, found to the tolerance.
        let r = solve(|x| if x < 0.123 { -1.0 } else { 1.0 }, 0.0, 1.0);
        assert!((r.x - 0.123).abs() < 1e-11, "{r:?}");
    }

    #[test]
    fn root_stays_inside_the_bracket_and_either_end_order_works() {
        let f = |x: f64| (x - 1.0).tanh();
        for (a, b) in [(-3.0, 4.0), (4.0, -3.0), (0.999, 100.0)] {
            let r = solve(f, a, b);
            assert!((r.x - 1.0).abs() < 1e-12, "[{a}, {b}]: {r:?}");
            assert!(r.x >= a.min(b) && r.x <= a.max(b));
        }
    }

    #[test]
    fn data_of_the_root_evaluation_comes_back_with_it() {
        let f = |x: f64| (x * x - 2.0, 10.0 * x);
        let p = |x: f64| Point {
            x,
            fx: f(x).0,
            data: f(x).1,
        };
        let r = brent_with(f, p(0.0), p(2.0), TOL, 100).unwrap();
        assert_eq!(r.data, 10.0 * r.x);
        assert_eq!(r.fx, r.x * r.x - 2.0);
        // The other end of the final bracket is within the tolerance and gives the slope 2 sqrt 2.
        let slope = (r.fx - r.other.1) / (r.x - r.other.0);
        assert!((slope - 2.0 * 2f64.sqrt()).abs() < 1e-3, "{slope}");
    }

    #[test]
    fn exact_zero_at_an_end_costs_nothing() {
        let r = brent(|_| panic!("not called"), (1.0, 0.0), (2.0, 5.0), TOL, 10).unwrap();
        assert_eq!((r.x, r.evaluations), (1.0, 0));
        let r = brent(|_| panic!("not called"), (1.0, -1.0), (2.0, 0.0), TOL, 10).unwrap();
        assert_eq!((r.x, r.evaluations), (2.0, 0));
    }

    #[test]
    fn no_bracket_and_nan_are_errors() {
        let e = brent(|x| x, (1.0, 1.0), (2.0, 2.0), TOL, 10).unwrap_err();
        assert!(e.to_string().contains("no sign change on [1, 2]"), "{e}");
        assert!(brent(|x| x, (1.0, f64::NAN), (2.0, 2.0), TOL, 10).is_err());
    }

    #[test]
    fn evaluation_cap_returns_best_estimate_not_converged() {
        let r = brent(|x| x * x - 2.0, (0.0, -2.0), (2.0, 2.0), TOL, 2).unwrap();
        assert!(!r.converged);
        assert_eq!(r.evaluations, 2);
        assert!((0.0..=2.0).contains(&r.x));
    }
}
