//! Every interval operation encloses the exact result.
//!
//! Oracles: exact rational arithmetic (`num-rational` over `num-bigint`; every f64 is a
//! rational number) for `+ − × ÷` and for `√` (`lo ≤ √x ≤ hi` iff `lo ≤ 0 or lo² ≤ x`
//! and `x ≤ hi²`, decided exactly); `astro-float` at 2304 bits for π, `sin` and `cos`,
//! with the argument reduced modulo 2π in that precision, and a margin of `2⁻¹²⁰⁰` that
//! dominates its error. Inputs come from a seeded SplitMix64 generator (no clock): random
//! bit patterns (huge, tiny, subnormal), moderate magnitudes, exact squares, floats next
//! to `kπ/2`, and the special values.

use astro_float::{BigFloat, Consts, RoundingMode};
use num_rational::BigRational;
use num_traits::Zero;
use proof::Interval;
use proof::interval::elementary::{pi, pi_half};

/// SplitMix64 (Steele, Lea, Flood 2014).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    /// Any finite float, from its bit pattern.
    fn any_finite(&mut self) -> f64 {
        loop {
            let x = f64::from_bits(self.next());
            if x.is_finite() {
                return x;
            }
        }
    }
    /// A float with a random significand and an exponent in `[-e, e]`.
    fn moderate(&mut self, e: i32) -> f64 {
        let m = 1.0 + self.unit();
        let k = self.below((2 * e + 1) as u64) as i32 - e;
        let s = if self.next() & 1 == 0 { 1.0 } else { -1.0 };
        s * m * 2f64.powi(k)
    }
    /// A mix of all the kinds of inputs.
    fn input(&mut self) -> f64 {
        const SPECIAL: [f64; 12] = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            0.5,
        ];
        match self.below(6) {
            0 => self.any_finite(),
            1 => SPECIAL[self.below(SPECIAL.len() as u64) as usize],
            2 => {
                // An exact square's root: a 26-bit integer scaled by a power of two.
                let m = (self.next() >> 38) as f64;
                m * 2f64.powi(self.below(200) as i32 - 100)
            }
            3 => {
                let k = self.below(2_000_000) as f64 - 1_000_000.0;
                let x = k * std::f64::consts::FRAC_PI_2;
                match self.below(3) {
                    0 => x.next_down(),
                    1 => x,
                    _ => x.next_up(),
                }
            }
            _ => self.moderate(40),
        }
    }
    /// An interval: a point, a few ulps wide, or between two inputs.
    fn interval(&mut self) -> Interval {
        let a = self.input();
        let iv = match self.below(3) {
            0 => Interval::new(a, a),
            1 => {
                let mut b = a;
                for _ in 0..self.below(8) {
                    b = b.next_up();
                }
                Interval::new(a, b.min(f64::MAX))
            }
            _ => {
                let b = self.input();
                Interval::new(a.min(b), a.max(b))
            }
        };
        iv.expect("ordered finite endpoints")
    }
}

fn rat(x: f64) -> BigRational {
    BigRational::from_float(x).expect("finite")
}

/// `lo ≤ z ≤ hi` decided exactly (infinite endpoints bound everything).
fn contains_rat(iv: Interval, z: &BigRational) -> bool {
    (iv.lo() == f64::NEG_INFINITY || rat(iv.lo()) <= *z)
        && (iv.hi() == f64::INFINITY || *z <= rat(iv.hi()))
}

/// Points of an interval to check: the endpoints and some between.
fn samples(rng: &mut Rng, iv: Interval) -> Vec<f64> {
    let (a, b) = (iv.lo(), iv.hi());
    let mut v = vec![a, b];
    for _ in 0..3 {
        let t = rng.unit();
        let x = (a + t * (b - a)).clamp(a, b);
        if x.is_finite() {
            v.push(x);
        }
    }
    v
}

/// Ulps between two finite floats of the result (`hi ≥ lo`).
fn ulps(lo: f64, hi: f64) -> u64 {
    let key = |x: f64| -> i128 {
        let b = x.to_bits() as i128;
        if x.is_sign_negative() {
            -(b & 0x7FFF_FFFF_FFFF_FFFF)
        } else {
            b
        }
    };
    (key(hi) - key(lo)) as u64
}

const CASES: usize = 20_000;

#[test]
fn add_sub_mul_div_contain_the_exact_rational_result() {
    let mut rng = Rng(0x1234_5678);
    let mut max_ulps = [0u64; 4];
    for _ in 0..CASES {
        let (x, y) = (rng.interval(), rng.interval());
        let results = [x + y, x - y, x * y, x / y];
        for (op, r) in results.iter().enumerate() {
            if x.lo() == x.hi() && y.lo() == y.hi() && r.lo().is_finite() && r.hi().is_finite() {
                max_ulps[op] = max_ulps[op].max(ulps(r.lo(), r.hi()));
            }
        }
        let xs = samples(&mut rng, x);
        let ys = samples(&mut rng, y);
        for &a in &xs {
            for &b in &ys {
                let (qa, qb) = (rat(a), rat(b));
                assert!(
                    contains_rat(results[0], &(&qa + &qb)),
                    "{x:?} + {y:?} = {:?} misses {a:e} + {b:e}",
                    results[0]
                );
                assert!(
                    contains_rat(results[1], &(&qa - &qb)),
                    "{x:?} - {y:?} = {:?} misses {a:e} - {b:e}",
                    results[1]
                );
                assert!(
                    contains_rat(results[2], &(&qa * &qb)),
                    "{x:?} * {y:?} = {:?} misses {a:e} * {b:e}",
                    results[2]
                );
                if !qb.is_zero() {
                    assert!(
                        contains_rat(results[3], &(&qa / &qb)),
                        "{x:?} / {y:?} = {:?} misses {a:e} / {b:e}",
                        results[3]
                    );
                }
            }
        }
    }
    println!(
        "widths of point results (ulps, max over {CASES} cases): + {} - {} * {} / {}",
        max_ulps[0], max_ulps[1], max_ulps[2], max_ulps[3]
    );
    assert!(
        max_ulps.iter().all(|&u| u <= 2),
        "point results wider than 2 ulps: {max_ulps:?}"
    );
}

#[test]
fn sqrt_contains_the_exact_root() {
    let mut rng = Rng(0x5151_5151);
    let mut max_ulps = 0;
    for _ in 0..CASES {
        let x = rng.interval().abs();
        let r = x.sqrt();
        if x.lo() == x.hi() && r.hi().is_finite() {
            max_ulps = max_ulps.max(ulps(r.lo(), r.hi()));
        }
        for a in samples(&mut rng, x) {
            let q = rat(a);
            let lo_ok = r.lo() <= 0.0 || rat(r.lo()) * rat(r.lo()) <= q;
            let hi_ok =
                r.hi() == f64::INFINITY || (r.hi() >= 0.0 && q <= rat(r.hi()) * rat(r.hi()));
            assert!(lo_ok && hi_ok, "sqrt {x:?} = {r:?} misses sqrt({a:e})");
        }
    }
    // Exact squares: the root is a float and lies inside.
    for k in 1..2000u64 {
        let m = k as f64 * 2f64.powi(-(k as i32 % 60));
        let r = Interval::point(m * m).sqrt();
        assert!(r.contains(m), "sqrt({}) = {r:?} misses {m}", m * m);
    }
    println!("width of point sqrt (ulps, max over {CASES} cases): {max_ulps}");
    assert!(max_ulps <= 2, "point sqrt wider than 2 ulps: {max_ulps}");
}

const P: usize = 2304;
const RM: RoundingMode = RoundingMode::ToEven;

fn big(x: f64) -> BigFloat {
    BigFloat::from_f64(x, P)
}

/// `sin x` or `cos x` to about 2⁻²⁰⁰⁰, reducing `x` modulo 2π at 2304 bits first.
fn reference(x: f64, cos: bool, cc: &mut Consts) -> BigFloat {
    let two_pi = cc.pi(P, RM).mul(&BigFloat::from_i64(2, P), P, RM);
    let bx = big(x);
    let k = (x / (2.0 * std::f64::consts::PI)).round();
    let y = if k.abs() < 1e15 {
        bx.sub(&two_pi.mul(&big(k), P, RM), P, RM)
    } else {
        // q = floor(x / 2π) to full precision, through its decimal digits.
        let q = bx.div(&two_pi, P, RM);
        let qi = q.int();
        bx.sub(&two_pi.mul(&qi, P, RM), P, RM)
    };
    if cos {
        y.cos(P, RM, cc)
    } else {
        y.sin(P, RM, cc)
    }
}

/// `lo ≤ r − δ` and `r + δ ≤ hi` with `δ = 2⁻¹²⁰⁰`: then the exact value is inside.
fn contains_big(iv: Interval, r: &BigFloat) -> bool {
    contains_big_within(iv, r, f64::INFINITY)
}

/// As [`contains_big`], with endpoints `±bound` accepted as such (`|sin|, |cos| ≤ 1`).
fn contains_big_within(iv: Interval, r: &BigFloat, bound: f64) -> bool {
    let delta =
        BigFloat::from_f64(2f64.powi(-1000), P).mul(&BigFloat::from_f64(2f64.powi(-200), P), P, RM);
    let lo_ok = iv.lo() == f64::NEG_INFINITY
        || iv.lo() <= -bound
        || big(iv.lo())
            .cmp(&r.sub(&delta, P, RM))
            .is_some_and(|c| c <= 0);
    let hi_ok = iv.hi() == f64::INFINITY
        || iv.hi() >= bound
        || big(iv.hi())
            .cmp(&r.add(&delta, P, RM))
            .is_some_and(|c| c >= 0);
    lo_ok && hi_ok
}

/// The oracle below `2⁻⁷⁰⁰`, where astro-float's subnormal arithmetic runs out of memory:
/// `sin x ∈ (x − |x|³/6, x]` for `x ≥ 0` (odd for `x < 0`) and `cos x ∈ [1 − x²/2, 1]`,
/// and no float lies strictly between `x` and `x ∓ |x|³/6`, nor between `1 − x²/2` and 1;
/// so the enclosure must satisfy `lo < x ≤ hi` (sin, `x > 0`) and `lo < 1 ≤ hi` (cos).
fn tiny_contains(iv: Interval, x: f64, cos: bool) -> bool {
    let (lo, hi) = (iv.lo(), iv.hi());
    if cos {
        (lo < 1.0 || x == 0.0 && lo <= 1.0) && hi >= 1.0
    } else if x > 0.0 {
        lo < x && x <= hi
    } else if x < 0.0 {
        lo <= x && x < hi
    } else {
        lo <= 0.0 && 0.0 <= hi
    }
}

#[test]
fn pi_enclosures_contain_pi() {
    let mut cc = Consts::new().expect("constants");
    let p = cc.pi(P, RM);
    let half = p.div(&BigFloat::from_i64(2, P), P, RM);
    assert!(contains_big(pi(), &p), "pi() = {:?} misses pi", pi());
    assert!(
        contains_big(pi_half(), &half),
        "pi_half() = {:?} misses pi/2",
        pi_half()
    );
    assert!(
        pi_half().width() <= 4.0 * f64::EPSILON,
        "pi/2 enclosure too wide: {:?}",
        pi_half()
    );
}

#[test]
fn sin_cos_contain_the_high_precision_value() {
    let mut cc = Consts::new().expect("constants");
    let mut rng = Rng(0xC0FF_EE00);
    let cases = 3000;
    let mut max_ulps = [0u64; 2];
    let mut max_ulps_near = [0u64; 2];
    for case in 0..cases {
        let x = rng.interval();
        let (s, c) = (x.sin(), x.cos());
        if x.lo() == x.hi() && x.lo().abs() < 1e6 {
            let near = x.lo() != 0.0
                && (x.lo() / std::f64::consts::FRAC_PI_2
                    - (x.lo() / std::f64::consts::FRAC_PI_2).round())
                .abs()
                    < 1e-9;
            let slot = if near {
                &mut max_ulps_near
            } else {
                &mut max_ulps
            };
            slot[0] = slot[0].max(ulps(s.lo(), s.hi()));
            slot[1] = slot[1].max(ulps(c.lo(), c.hi()));
        }
        let mut pts = samples(&mut rng, x);
        // The floats next to the critical points kπ/2 inside the interval.
        if x.hi() - x.lo() < 10.0 && x.mag() < 1e15 {
            let k0 = (x.lo() / std::f64::consts::FRAC_PI_2).ceil();
            let k1 = (x.hi() / std::f64::consts::FRAC_PI_2).floor();
            let mut k = k0;
            while k <= k1 {
                let p = (k * std::f64::consts::FRAC_PI_2).clamp(x.lo(), x.hi());
                pts.push(p);
                k += 1.0;
            }
        }
        for a in pts {
            if a.abs() < 2f64.powi(-700) {
                assert!(
                    tiny_contains(s, a, false),
                    "case {case}: sin {x:?} = {s:?} misses sin({a:e})"
                );
                assert!(
                    tiny_contains(c, a, true),
                    "case {case}: cos {x:?} = {c:?} misses cos({a:e})"
                );
                continue;
            }
            let rs = reference(a, false, &mut cc);
            let rc = reference(a, true, &mut cc);
            assert!(
                contains_big_within(s, &rs, 1.0),
                "case {case}: sin {x:?} = {s:?} misses sin({a:e})"
            );
            assert!(
                contains_big_within(c, &rc, 1.0),
                "case {case}: cos {x:?} = {c:?} misses cos({a:e})"
            );
        }
    }
    println!(
        "width of point sin, cos (ulps, |x| < 1e6, max over {cases} cases): away from kπ/2 sin {} cos {}; within 1e-9 relative of kπ/2 sin {} cos {}",
        max_ulps[0], max_ulps[1], max_ulps_near[0], max_ulps_near[1]
    );
    assert!(
        max_ulps[0] <= 16 && max_ulps[1] <= 16,
        "point sin/cos wider than 16 ulps: {max_ulps:?}"
    );
}

#[test]
fn sin_cos_of_wide_intervals_reach_the_extrema() {
    // Oracle: sin(π/2) = 1, cos(π) = −1, and |sin|, |cos| ≤ 1.
    let x = Interval::new(1.0, 2.0).expect("interval");
    assert_eq!(x.sin().hi(), 1.0, "sin [1, 2] = {:?} must reach 1", x.sin());
    let y = Interval::new(3.0, 3.5).expect("interval");
    assert_eq!(
        y.cos().lo(),
        -1.0,
        "cos [3, 3.5] = {:?} must reach -1",
        y.cos()
    );
    let z = Interval::new(-1e300, 1e300).expect("interval");
    assert_eq!((z.sin().lo(), z.sin().hi()), (-1.0, 1.0));
    // A huge point: the reduction gives up, the result is still an enclosure.
    let h = Interval::point(1e300).sin();
    assert!(h.lo() >= -1.0 && h.hi() <= 1.0);
}
