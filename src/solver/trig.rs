//! sin and cos together for the modal step, in plain arithmetic: musl's argument reduction
//! (Cody–Waite with π/2 in three parts) and its kernel polynomials on [−π/4, π/4], both
//! accurate to < 1 ulp.
//!
//! Why not `f64::sin_cos`: it calls the platform's libm, one call per function, ~130 instructions
//! each on glibc; this one is some 50, inlines, and gives the same bits on every platform (no FMA,
//! no table). Beyond |x| ≈ 1.6e6 rad, where the three-part reduction ends, it defers to libm.

// The constants as fdlibm/musl publish them (more digits than a double holds; each rounds to
// the intended double).
#![allow(clippy::excessive_precision)]

/// π/2 in three parts of 33 bits and their tails (musl `__rem_pio2`).
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;
/// 2/π (musl's `invpio2`, the same double).
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5 · 2⁵²: adding and subtracting it rounds to an integer.
const TO_INT: f64 = 6_755_399_441_055_744.0;
/// |x| below which the medium reduction applies (2²⁰ π/2).
const MEDIUM_LIMIT: f64 = 1_647_099.3;

/// (sin x, cos x).
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= std::f64::consts::FRAC_PI_4 {
        return (sin_kernel(x, 0.0), cos_kernel(x, 0.0));
    }
    if ax.is_nan() || ax >= MEDIUM_LIMIT {
        return x.sin_cos();
    }
    let (n, y0, y1) = reduce(x);
    let (s, c) = (sin_kernel(y0, y1), cos_kernel(y0, y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// x = n π/2 + y0 + y1, |y0 + y1| ≤ π/4 (about), for |x| < [`MEDIUM_LIMIT`].
#[inline(always)]
fn reduce(x: f64) -> (i64, f64, f64) {
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    let f = x * INV_PIO2 + TO_INT - TO_INT;
    let n = f as i64;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // cancellation: a second round, good to 118 bits
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // a third, good to 151 bits
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (n, y0, y1)
}

/// sin(x + y) on [−π/4, π/4], y the tail of x (musl `__sin`).
#[inline(always)]
fn sin_kernel(x: f64, y: f64) -> f64 {
    const S1: f64 = -1.666_666_666_666_663_243_48e-01;
    const S2: f64 = 8.333_333_333_322_489_461_24e-03;
    const S3: f64 = -1.984_126_982_985_794_931_34e-04;
    const S4: f64 = 2.755_731_370_707_006_767_89e-06;
    const S5: f64 = -2.505_076_025_340_686_341_95e-08;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) on [−π/4, π/4], y the tail of x (musl `__cos`).
#[inline(always)]
fn cos_kernel(x: f64, y: f64) -> f64 {
    const C1: f64 = 4.166_666_666_666_660_190_37e-02;
    const C2: f64 = -1.388_888_888_887_410_957_49e-03;
    const C3: f64 = 2.480_158_728_947_672_941_78e-05;
    const C4: f64 = -2.755_731_435_139_066_330_35e-07;
    const C5: f64 = 2.087_572_321_298_174_827_90e-09;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}
