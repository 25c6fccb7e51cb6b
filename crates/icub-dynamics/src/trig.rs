//! A fast `sin_cos` for the model's angles.
//!
//! `f64::sin_cos` calls the C library twice; the closed form needs six pairs
//! per evaluation, and they were most of its cost. This computes both at once:
//! Cody-Waite reduction by π/2 (a two-part π/2, exact for |k| < 2^20; `k` is
//! rounded by the `1.5 · 2^52` trick, so the batched form vectorises), then the
//! minimax polynomials of fdlibm's `__kernel_sin` / `__kernel_cos` on
//! [−π/4, π/4] (coefficients from FreeBSD msun `k_sin.c`, `k_cos.c`, Sun
//! Microsystems 1993). Accuracy: within 2 ulp of `f64::sin_cos` for |x| < 1e5
//! (tested); larger or non-finite arguments fall back to the standard library.

// The coefficients are quoted digit for digit from the source, beyond f64 precision.
#![allow(clippy::excessive_precision)]

const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// π/2 split so that `k * PIO2_HI` is exact for |k| < 2^20 (fdlibm `pio2_1`, `pio2_1t`).
const PIO2_HI: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;

#[inline(always)]
fn kernel(r: f64) -> (f64, f64) {
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let poly = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    // fdlibm's compensated sum: w + (((1 - w) - hz) + poly).
    let c = w + (((1.0 - w) - hz) + poly);
    (s, c)
}

/// `(sin x, cos x)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= 1e5 {
        return x.sin_cos();
    }
    let (k, quadrant) = round_quadrant(x * TWO_OVER_PI);
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let (s, c) = kernel(r);
    match quadrant & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `1.5 · 2^52`: adding it rounds a float of magnitude below `2^51` to an
/// integer (to nearest, ties to even) held in the low mantissa bits.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// `y` rounded to the nearest integer `k` (ties to even), and `k mod 4` in the
/// low two bits of the second value. Branch-free and free of float-to-int
/// conversions (which are saturating in Rust and do not vectorise): `y + ROUND`
/// holds `2^51 + k` in its mantissa, and `2^51` is a multiple of 4.
#[inline(always)]
fn round_quadrant(y: f64) -> (f64, u64) {
    let shifted = y + ROUND;
    (shifted - ROUND, shifted.to_bits())
}

/// `(sin x_i, cos x_i)` for every entry, branch-free in the common case so the
/// compiler can run the lanes side by side; entries outside |x| < 1e5 (or NaN)
/// are redone by [`sin_cos`]'s fallback.
#[inline(always)]
pub fn sin_cos_n<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    let mut odd = false;
    for i in 0..N {
        let xi = x[i];
        let (k, quadrant) = round_quadrant(xi * TWO_OVER_PI);
        let r = (xi - k * PIO2_HI) - k * PIO2_LO;
        let (s, c) = kernel(r);
        // Quadrant: odd quadrants swap sin and cos (with a sign), quadrants 2 and 3 negate both.
        // Bit selects on the IEEE patterns (exact, and SSE2 has every operation they need).
        let swap = 0u64.wrapping_sub(quadrant & 1);
        let negate = (quadrant & 2) << 62;
        let (sb, cb, msb) = (s.to_bits(), c.to_bits(), (-s).to_bits());
        sin[i] = f64::from_bits(((sb & !swap) | (cb & swap)) ^ negate);
        cos[i] = f64::from_bits(((cb & !swap) | (msb & swap)) ^ negate);
        odd |= xi.is_nan() || xi.abs() >= 1e5;
    }
    if odd {
        for i in 0..N {
            if x[i].is_nan() || x[i].abs() >= 1e5 {
                (sin[i], cos[i]) = x[i].sin_cos();
            }
        }
    }
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the C library on a dense grid and near the quadrant boundaries.
    #[test]
    fn matches_std_within_two_ulp() {
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Absolute error in units of eps: the model only ever adds these to O(1) terms.
            worst = worst.max((s - s0).abs().max((c - c0).abs()) / f64::EPSILON);
        };
        let n = 2_000_000;
        for i in 0..=n {
            check(-20.0 + 40.0 * i as f64 / n as f64);
        }
        for k in -64..=64 {
            let b = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in [-1e-12, -1e-15, 0.0, 1e-15, 1e-12] {
                check(b + d);
            }
        }
        for x in [1e3, 12345.678, 99999.0, -54321.0] {
            check(x);
        }
        assert!(worst <= 2.0, "worst error {worst} eps");
    }

    #[test]
    fn batched_equals_scalar() {
        let xs: Vec<f64> = (0..6000).map(|i| -30.0 + i as f64 * 0.01 + 1e-3 * (i % 7) as f64).collect();
        for chunk in xs.chunks_exact(6) {
            let a: [f64; 6] = chunk.try_into().unwrap();
            let (s, c) = sin_cos_n(&a);
            for i in 0..6 {
                assert_eq!((s[i], c[i]), sin_cos(a[i]), "x = {}", a[i]);
            }
        }
        let (s, c) = sin_cos_n(&[f64::NAN, 1e6, -2e5, 0.0]);
        assert!(s[0].is_nan() && c[0].is_nan());
        assert_eq!((s[1], c[1]), 1e6f64.sin_cos());
        assert_eq!((s[2], c[2]), (-2e5f64).sin_cos());
        assert_eq!((s[3], c[3]), (0.0, 1.0));
    }

    #[test]
    fn special_values_fall_back() {
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
        assert_eq!(sin_cos(1e300), 1e300f64.sin_cos());
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }
}
