//! sin, cos and exp for the modal step, in plain arithmetic: musl's argument reduction
//! (Cody–Waite with π/2 in three parts) and its kernel polynomials on [−π/4, π/4], both
//! accurate to < 1 ulp, and e^x by reduction to r = x − k ln 2 and a Taylor polynomial.
//!
//! Why not `f64::sin_cos`: it calls the platform's libm, one call per function, ~130 instructions
//! each on glibc; this one is some 50, inlines, and gives the same bits on every platform (no FMA,
//! no table). Beyond |x| ≈ 1.6e6 rad, where the three-part reduction ends, it defers to libm.
//!
//! [`sin_cos_branch_free`] and [`exp_branch_free`] are the same arithmetic without a branch
//! (every reduction round taken, the quadrant chosen by bit masks, 2^k assembled from its bits),
//! so that a loop over several arguments compiles to vector instructions, two or four arguments
//! per instruction, and each element gets the bits a lone call gives on any kernel.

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

/// (sin x, cos x) without a branch, for |x| < 1 647 099 rad (2²⁰ π/2; beyond it, and for NaN,
/// the result is meaningless and the caller must use [`sin_cos`]).
///
/// The arithmetic of [`sin_cos`]: the second round of the reduction is always taken (where the
/// first does not cancel, |r| ≫ f · PIO2_2 and the round is exact algebra: it splits the same
/// π/2 differently), the third is computed always and chosen where the second leaves
/// |y0| < 2⁻⁴⁹ |x| (musl: where the exponents differ by more than 49), and the quadrant
/// n mod 4 is read from the bits of x · 2/π + 1.5 · 2⁵² (whose low mantissa bits are n in two's
/// complement): sin and cos swap where n is odd, sin's sign flips where n & 2, cos's where
/// (n + 1) & 2.
#[inline(always)]
pub fn sin_cos_branch_free(x: f64) -> (f64, f64) {
    let fb = (x * INV_PIO2 + TO_INT).to_bits();
    let f = f64::from_bits(fb) - TO_INT;
    // first round (exact: f · PIO2_1 has at most 53 bits and x − f · PIO2_1 is a Sterbenz
    // difference; its tail f · PIO2_1T is superseded by the second round's, as in musl)
    let r1 = x - f * PIO2_1;
    // second, good to 118 bits
    let w = f * PIO2_2;
    let r2 = r1 - w;
    let w2 = f * PIO2_2T - ((r1 - r2) - w);
    let y2 = r2 - w2;
    // third, good to 151 bits, where the second cancels
    let w = f * PIO2_3;
    let r3 = r2 - w;
    let w3 = f * PIO2_3T - ((r2 - r3) - w);
    let third = y2.abs() < x.abs() * THIRD_ROUND_BELOW;
    let (r, w) = if third { (r3, w3) } else { (r2, w2) };
    let y0 = r - w;
    let y1 = (r - y0) - w;
    let (s, c) = (sin_kernel(y0, y1), cos_kernel(y0, y1));
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let swap = 0u64.wrapping_sub(fb & 1);
    let sin_bits = ((sb & !swap) | (cb & swap)) ^ ((fb & 2) << 62);
    let cos_bits = ((cb & !swap) | (sb & swap)) ^ ((fb.wrapping_add(1) & 2) << 62);
    (f64::from_bits(sin_bits), f64::from_bits(cos_bits))
}

/// 2⁻⁴⁹: below this fraction of |x| the second reduction round has cancelled too far.
const THIRD_ROUND_BELOW: f64 = 1.0 / 562_949_953_421_312.0;

/// ln 2 in two parts (fdlibm `ln2HI`, `ln2LO`): k · LN2_HI is exact for |k| < 2²⁰.
const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-01;
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
/// 1/ln 2.
const INV_LN2: f64 = std::f64::consts::LOG2_E;
/// 1/k! for k = 13 … 2, the Taylor coefficients of e^r after 1 + r (Horner order).
const EXP_TAYLOR: [f64; 12] = [
    1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    0.5,
];

/// e^x without a branch, for x ≤ 0 (the decay e^{−σh} of the modal step): x is clamped to
/// [−708, 0], where e^x ≥ 3e-308 stays a normal double (below, e^x < 3e-308 is returned as
/// e^{−708}: an error below 3e-308 absolute); NaN gives a meaningless result.
///
/// x = k ln 2 + r with k = round(x / ln 2) (ln 2 in two parts, so r is exact to ~1e-25),
/// |r| ≤ ln 2 / 2, e^r = Σ_{j ≤ 13} r^j/j! (the remainder 0.347¹⁴/14! < 5e-18), and 2^k assembled
/// from its exponent bits. e^0 = 1 exactly. Within 2 ulp of libm (`tests/trig.rs`).
#[inline(always)]
pub fn exp_branch_free(x: f64) -> f64 {
    let x = if x < -708.0 { -708.0 } else { x };
    let x = if x > 0.0 { 0.0 } else { x };
    let kb = (x * INV_LN2 + TO_INT).to_bits();
    let k = f64::from_bits(kb) - TO_INT;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    let mut p = EXP_TAYLOR[0];
    for &c in &EXP_TAYLOR[1..] {
        p = c + r * p;
    }
    let e_r = 1.0 + r * (1.0 + r * p);
    // 2^k: the exponent field k + 1023 (k ∈ [−1022, 0] here), from k's two's complement in kb.
    let scale = f64::from_bits(
        kb.wrapping_sub(TO_INT.to_bits())
            .wrapping_add(1023)
            .wrapping_shl(52),
    );
    e_r * scale
}
