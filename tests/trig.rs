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
