//! Scalars the vector field is written over: `f64` and forward-mode dual numbers.
//!
//! A dual number carries a value and one directional derivative,
//!
//! ```text
//!     a + a' e,   e^2 = 0,   so   f(a + a' e) = f(a) + f'(a) a' e .
//! ```
//!
//! The vector field, the event functions and the contact kinematics are written once,
//! generic over [`Real`]. Evaluated on `f64` they are the model; evaluated on
//! [`Dual<f64>`] along a direction `v` they return the exact Jacobian-vector product
//! `(df/dx) v` (to rounding), with no hand-derived derivative to fall out of step with
//! the field. `Dual<Dual<f64>>` gives second directional derivatives, which the stick
//! (sliding) mode needs for its Jacobian.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar: `f64`, or a dual number over a real scalar.
///
/// `'static`, `PartialEq` and [`num_traits::Zero`] make every `Real` a `nalgebra`
/// scalar with its vector arithmetic (sums, scaling, dot products, `zeros`), which the
/// contact geometry and the stick solve are written with. Not `nalgebra`'s `RealField`:
/// that would ask a dual number for every transcendental function and SIMD trait, so
/// norms and factorisations stay written out here, in the model's order.
pub trait Real:
    Copy
    + 'static
    + PartialEq
    + num_traits::Zero
    + Debug
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant (zero derivative).
    fn cst(c: f64) -> Self;
    /// The plain value, all derivative parts dropped.
    fn value(self) -> f64;
    /// Sine and cosine.
    fn sin_cos(self) -> (Self, Self);
    /// Square root (of a positive argument).
    fn sqrt(self) -> Self;
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
    /// `self^e` of a non-negative argument (a Hertz law's `delta^(3/2)`).
    fn powf(self, e: f64) -> Self;
    /// Absolute value; its derivative at zero is taken as zero.
    fn abs(self) -> Self {
        if self.value() < 0.0 { -self } else { self }
    }
    /// Square.
    fn sq(self) -> Self {
        self * self
    }
}

impl Real for f64 {
    #[inline]
    fn cst(c: f64) -> Self {
        c
    }
    #[inline]
    fn value(self) -> f64 {
        self
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
    #[inline]
    fn powf(self, e: f64) -> Self {
        f64::powf(self, e)
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
}

/// A forward-mode dual number `re + du e` with `e^2 = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Dual<R> {
    /// The value.
    pub re: R,
    /// The directional derivative.
    pub du: R,
}

impl<R: Real> Dual<R> {
    /// A dual number with value `re` and derivative `du`.
    #[inline]
    pub fn new(re: R, du: R) -> Self {
        Self { re, du }
    }
}

/// Zero: value and derivative `+0`, the same as `Dual::cst(0.0)`.
impl<R: Real> num_traits::Zero for Dual<R> {
    #[inline]
    fn zero() -> Self {
        Self::new(R::zero(), R::zero())
    }
    #[inline]
    fn is_zero(&self) -> bool {
        self.re.is_zero() && self.du.is_zero()
    }
}

impl<R: Real> Add for Dual<R> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.du + o.du)
    }
}
impl<R: Real> Sub for Dual<R> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.du - o.du)
    }
}
impl<R: Real> Mul for Dual<R> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(self.re * o.re, self.du * o.re + self.re * o.du)
    }
}
impl<R: Real> Div for Dual<R> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        Self::new(q, (self.du - q * o.du) / o.re)
    }
}
impl<R: Real> Neg for Dual<R> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.re, -self.du)
    }
}
impl<R: Real> AddAssign for Dual<R> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<R: Real> SubAssign for Dual<R> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl<R: Real> MulAssign for Dual<R> {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}
impl<R: Real> Add<f64> for Dual<R> {
    type Output = Self;
    #[inline]
    fn add(self, c: f64) -> Self {
        Self::new(self.re + c, self.du)
    }
}
impl<R: Real> Sub<f64> for Dual<R> {
    type Output = Self;
    #[inline]
    fn sub(self, c: f64) -> Self {
        Self::new(self.re - c, self.du)
    }
}
impl<R: Real> Mul<f64> for Dual<R> {
    type Output = Self;
    #[inline]
    fn mul(self, c: f64) -> Self {
        Self::new(self.re * c, self.du * c)
    }
}
impl<R: Real> Div<f64> for Dual<R> {
    type Output = Self;
    #[inline]
    fn div(self, c: f64) -> Self {
        Self::new(self.re / c, self.du / c)
    }
}

impl<R: Real> Real for Dual<R> {
    #[inline]
    fn cst(c: f64) -> Self {
        Self::new(R::cst(c), R::cst(0.0))
    }
    #[inline]
    fn value(self) -> f64 {
        self.re.value()
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (Self::new(s, c * self.du), Self::new(c, -(s * self.du)))
    }
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        Self::new(r, self.du / (r * 2.0))
    }
    #[inline]
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        Self::new(t, self.du * (-(t * t) + 1.0))
    }
    #[inline]
    fn powf(self, e: f64) -> Self {
        Self::new(self.re.powf(e), self.du * self.re.powf(e - 1.0) * e)
    }
}

/// A forward-mode dual number with `K` directional derivatives, `re + sum_k du_k e_k`
/// (`e_j e_k = 0`): `K` [`Dual`] numbers sharing their value.
///
/// Every operation computes the value once and each derivative lane with exactly the
/// operations [`Dual`] applies to its one derivative, so lane `k` of a result is bit for
/// bit the `du` of the same expression evaluated on `Dual<f64>` along direction `k`:
/// one evaluation of the field gives `K` Jacobian-vector products at the cost of one
/// value and `K` derivative parts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Duals<const K: usize> {
    /// The value.
    pub re: f64,
    /// The directional derivatives.
    pub du: [f64; K],
}

impl<const K: usize> Duals<K> {
    /// A multi-dual number with value `re` and derivatives `du`.
    #[inline]
    pub fn new(re: f64, du: [f64; K]) -> Self {
        Self { re, du }
    }

    #[inline]
    fn map(re: f64, du: [f64; K], f: impl Fn(f64) -> f64) -> Self {
        Self::new(re, du.map(f))
    }

    /// The number of value `re` whose lane `k` is `f(self.du[k], o.du[k])`.
    #[inline]
    fn zip(self, o: Self, re: f64, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut du = self.du;
        for (d, e) in du.iter_mut().zip(o.du) {
            *d = f(*d, e);
        }
        Self::new(re, du)
    }
}

impl<const K: usize> Add for Duals<K> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        self.zip(o, self.re + o.re, |d, e| d + e)
    }
}
impl<const K: usize> Sub for Duals<K> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        self.zip(o, self.re - o.re, |d, e| d - e)
    }
}
impl<const K: usize> Mul for Duals<K> {
    type Output = Self;
    #[inline]
    #[allow(clippy::suspicious_arithmetic_impl)] // the product rule
    fn mul(self, o: Self) -> Self {
        self.zip(o, self.re * o.re, |d, e| d * o.re + self.re * e)
    }
}
impl<const K: usize> Div for Duals<K> {
    type Output = Self;
    #[inline]
    #[allow(clippy::suspicious_arithmetic_impl)] // the quotient rule
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        self.zip(o, q, |d, e| (d - q * e) / o.re)
    }
}
impl<const K: usize> Neg for Duals<K> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::map(-self.re, self.du, |d| -d)
    }
}
impl<const K: usize> AddAssign for Duals<K> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<const K: usize> SubAssign for Duals<K> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl<const K: usize> MulAssign for Duals<K> {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}
impl<const K: usize> Add<f64> for Duals<K> {
    type Output = Self;
    #[inline]
    fn add(self, c: f64) -> Self {
        Self::new(self.re + c, self.du)
    }
}
impl<const K: usize> Sub<f64> for Duals<K> {
    type Output = Self;
    #[inline]
    fn sub(self, c: f64) -> Self {
        Self::new(self.re - c, self.du)
    }
}
impl<const K: usize> Mul<f64> for Duals<K> {
    type Output = Self;
    #[inline]
    fn mul(self, c: f64) -> Self {
        Self::map(self.re * c, self.du, |d| d * c)
    }
}
impl<const K: usize> Div<f64> for Duals<K> {
    type Output = Self;
    #[inline]
    fn div(self, c: f64) -> Self {
        Self::map(self.re / c, self.du, |d| d / c)
    }
}

/// Zero: value and every derivative `+0`, the same as `Duals::cst(0.0)`.
impl<const K: usize> num_traits::Zero for Duals<K> {
    #[inline]
    fn zero() -> Self {
        Self::new(0.0, [0.0; K])
    }
    #[inline]
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.du.iter().all(|d| *d == 0.0)
    }
}

impl<const K: usize> Real for Duals<K> {
    #[inline]
    fn cst(c: f64) -> Self {
        Self::new(c, [0.0; K])
    }
    #[inline]
    fn value(self) -> f64 {
        self.re
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (
            Self::map(s, self.du, |d| c * d),
            Self::map(c, self.du, |d| -(s * d)),
        )
    }
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        Self::map(r, self.du, |d| d / (r * 2.0))
    }
    #[inline]
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        Self::map(t, self.du, |d| d * (-(t * t) + 1.0))
    }
    #[inline]
    fn powf(self, e: f64) -> Self {
        let slope = self.re.powf(e - 1.0);
        Self::map(self.re.powf(e), self.du, |d| d * slope * e)
    }
}

/// Lift a real state to dual numbers seeded along direction `v`: `out[i] = x[i] + v[i] e`.
#[inline]
pub fn seed<R: Real>(x: &[R], v: &[R], out: &mut [Dual<R>]) {
    for ((o, &xi), &vi) in out.iter_mut().zip(x).zip(v) {
        *o = Dual::new(xi, vi);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<R: Real>(x: R) -> R {
        let (s, c) = (x * 3.0).sin_cos();
        (x.sq() + 1.0).sqrt() * s / (c + 2.0) + (x * 0.5).tanh() - x.abs()
    }

    #[test]
    fn dual_derivative_matches_central_difference() {
        for &x in &[-1.3, -0.2, 0.4, 2.1] {
            let d = f(Dual::new(x, 1.0)).du;
            let h = 1e-6;
            let fd = (f(x + h) - f(x - h)) / (2.0 * h);
            assert!(
                (d - fd).abs() < 1e-8 * (1.0 + fd.abs()),
                "x={x}: {d} vs {fd}"
            );
        }
    }

    #[test]
    fn nested_dual_gives_second_derivative() {
        // d2/dx2 sin(x) = -sin(x)
        let x = 0.7_f64;
        let xx = Dual::new(Dual::new(x, 1.0), Dual::new(1.0, 0.0));
        let (s, _) = xx.sin_cos();
        assert!((s.du.du + x.sin()).abs() < 1e-15);
        assert!((s.du.re - x.cos()).abs() < 1e-15);
    }
}
