//! `solver::trig::sin_cos` against the platform's libm (`f64::sin_cos`, glibc here: < 1 ulp):
//! both within 1 ulp of the truth, so within 2 ulp of each other, over the arguments the modal
//! step meets (ν h from ~1e-9 to ~1e6 rad) and beyond the reduction's range (handed to libm).

use gearbox::solver::trig::sin_cos;

fn ulps(a: f64, b: f64) -> f64 {
    let ulp = (b.abs().max(f64::MIN_POSITIVE) * f64::EPSILON).max(f64::MIN_POSITIVE);
    (a - b).abs() / ulp
}

#[test]
fn sin_cos_is_within_two_ulp_of_libm() {
    let mut worst = 0.0f64;
    let mut x = 1e-9;
    let mut count = 0;
    while x < 3e6 {
        for v in [x, -x, x * 1.000_000_7] {
            let (s, c) = sin_cos(v);
            let (rs, rc) = v.sin_cos();
            let e = ulps(s, rs).max(ulps(c, rc));
            worst = worst.max(e);
            assert!(
                e <= 2.0,
                "x = {v:e}: ({s:e}, {c:e}) vs libm ({rs:e}, {rc:e}), {e} ulp"
            );
            count += 1;
        }
        x *= 1.000_37;
    }
    // Multiples of π/2 and near them, where the reduction cancels most.
    for k in 1..200_000i64 {
        let v = k as f64 * std::f64::consts::FRAC_PI_2;
        let (s, c) = sin_cos(v);
        let (rs, rc) = v.sin_cos();
        let e = ulps(s, rs).max(ulps(c, rc));
        worst = worst.max(e);
        assert!(e <= 2.0, "x = {v:e} ({k} π/2): {e} ulp");
    }
    assert!(count > 50_000);
    println!("worst difference from libm: {worst} ulp over {count} + 2e5 arguments");
}

#[test]
fn branch_free_sin_cos_is_within_two_ulp_of_libm() {
    use gearbox::solver::trig::sin_cos_branch_free;
    let mut worst = 0.0f64;
    let mut count = 0;
    let mut x = 1e-9;
    // the range the modal step gives it: half angles below 1.6e6 rad
    while x < 1.6e6 {
        for v in [x, -x, x * 1.000_000_7] {
            let (s, c) = sin_cos_branch_free(v);
            let (rs, rc) = v.sin_cos();
            let e = ulps(s, rs).max(ulps(c, rc));
            worst = worst.max(e);
            assert!(
                e <= 2.0,
                "x = {v:e}: ({s:e}, {c:e}) vs libm ({rs:e}, {rc:e}), {e} ulp"
            );
            count += 1;
        }
        x *= 1.000_37;
    }
    // Multiples of π/2 and their neighbours, where the reduction cancels most (the third round).
    for k in 1..1_000_000i64 {
        let m = k as f64 * std::f64::consts::FRAC_PI_2;
        for v in [
            m,
            f64::from_bits(m.to_bits() + 1),
            f64::from_bits(m.to_bits() - 1),
        ] {
            let (s, c) = sin_cos_branch_free(v);
            let (rs, rc) = v.sin_cos();
            let e = ulps(s, rs).max(ulps(c, rc));
            worst = worst.max(e);
            assert!(e <= 2.0, "x = {v:e} (near {k} π/2): {e} ulp");
        }
    }
    assert_eq!(sin_cos_branch_free(0.0), (0.0, 1.0));
    assert!(count > 50_000);
    println!("branch-free sin_cos: worst {worst} ulp from libm");
}

#[test]
fn branch_free_exp_is_within_two_ulp_of_libm() {
    use gearbox::solver::trig::exp_branch_free;
    assert_eq!(exp_branch_free(0.0), 1.0);
    assert_eq!(exp_branch_free(-0.0), 1.0);
    let mut worst = 0.0f64;
    let mut x = -1e-300;
    while x > -708.0 {
        let (e, r) = (exp_branch_free(x), x.exp());
        let d = ulps(e, r);
        worst = worst.max(d);
        assert!(d <= 2.0, "x = {x:e}: {e:e} vs libm {r:e}, {d} ulp");
        x *= 1.000_37;
    }
    // Below −708 the result is e^{−708}: within 3e-308 of the truth.
    assert!((exp_branch_free(-1e6) - (-708.0f64).exp()).abs() <= 1e-320);
    println!("branch-free exp: worst {worst} ulp from libm");
}
