//! Taylor coefficients of the solution of `x' = f(x)` by automatic differentiation:
//!
//! ```text
//! x(t₀ + s) = Σ_k x_k s^k,   x_{k+1} = f(x)_k / (k + 1),
//! (uv)_k = Σ_{j≤k} u_j v_{k−j},
//! (sin u)_k = (1/k) Σ_{j=1}^{k} j u_j (cos u)_{k−j},   (cos u)_k = −(1/k) Σ_{j=1}^{k} j u_j (sin u)_{k−j},
//! (1/u)_k = −(1/u_0) Σ_{j=1}^{k} u_j (1/u)_{k−j},   (√u)_k = (u_k − Σ_{j=1}^{k−1} (√u)_j (√u)_{k−j}) / (2 (√u)_0).
//! ```
//!
//! The last two follow from `u · (1/u) = 1` and `√u · √u = u` by comparing coefficients;
//! over intervals they enclose the coefficients wherever `u_0` is bounded away from zero
//! (a divisor enclosing zero gives the whole line, never a wrong bound).
//!
//! The coefficients are of any [`Scalar`]: intervals ([`Interval`]) for the solution, or
//! first-order duals over intervals ([`Dual`]) for the solution and its derivative with
//! respect to the initial condition together (the Taylor coefficients of the variational
//! equations `V' = Df(x) V`, `V(0) = I`). Every operation is interval arithmetic, so each
//! coefficient computed from an interval initial condition `X` encloses the coefficient
//! of every solution starting in `X`.

use std::ops::{Add, Mul, Neg, Sub};

use crate::interval::Interval;

/// The arithmetic a vector field is written in: a commutative ring with interval
/// constants, `sin` and `cos`.
pub trait Scalar:
    Clone + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// The constant `c`, shaped like `self` (same series length or gradient size).
    fn konst(&self, c: Interval) -> Self;
    /// `c · self`.
    fn scale(&self, c: Interval) -> Self;
    /// `sin self`.
    fn sin(&self) -> Self;
    /// `cos self`.
    fn cos(&self) -> Self;
    /// `(sin self, cos self)`.
    fn sin_cos(&self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// `1 / self`.
    fn recip(&self) -> Self;
    /// `√self`.
    fn sqrt(&self) -> Self;
}

impl Scalar for Interval {
    fn konst(&self, c: Interval) -> Interval {
        c
    }
    fn scale(&self, c: Interval) -> Interval {
        c * *self
    }
    fn sin(&self) -> Interval {
        Interval::sin(*self)
    }
    fn cos(&self) -> Interval {
        Interval::cos(*self)
    }
    fn recip(&self) -> Interval {
        Interval::ONE / *self
    }
    fn sqrt(&self) -> Interval {
        Interval::sqrt(*self)
    }
}

/// A first-order dual number over intervals: `v + Σᵢ dᵢ εᵢ`, `εᵢεⱼ = 0`.
#[derive(Clone, Debug)]
pub struct Dual {
    /// The value.
    pub v: Interval,
    /// The partial derivatives.
    pub d: Vec<Interval>,
}

impl Dual {
    /// The `i`-th of `n` independent variables with value `v`.
    pub fn variable(v: Interval, i: usize, n: usize) -> Dual {
        let mut d = vec![Interval::ZERO; n];
        d[i] = Interval::ONE;
        Dual { v, d }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self.v + o.v,
            d: self.d.iter().zip(&o.d).map(|(&a, &b)| a + b).collect(),
        }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self.v - o.v,
            d: self.d.iter().zip(&o.d).map(|(&a, &b)| a - b).collect(),
        }
    }
}

impl Mul for Dual {
    type Output = Dual;
    // The product rule: (u v)' = u' v + u v'.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self.v * o.v,
            d: self
                .d
                .iter()
                .zip(&o.d)
                .map(|(&a, &b)| a * o.v + self.v * b)
                .collect(),
        }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual {
            v: -self.v,
            d: self.d.iter().map(|&a| -a).collect(),
        }
    }
}

impl Scalar for Dual {
    fn konst(&self, c: Interval) -> Dual {
        Dual {
            v: c,
            d: vec![Interval::ZERO; self.d.len()],
        }
    }
    fn scale(&self, c: Interval) -> Dual {
        Dual {
            v: c * self.v,
            d: self.d.iter().map(|&a| c * a).collect(),
        }
    }
    fn sin(&self) -> Dual {
        self.sin_cos().0
    }
    fn cos(&self) -> Dual {
        self.sin_cos().1
    }
    fn sin_cos(&self) -> (Dual, Dual) {
        let (s, c) = (self.v.sin(), self.v.cos());
        (
            Dual {
                v: s,
                d: self.d.iter().map(|&a| c * a).collect(),
            },
            Dual {
                v: c,
                d: self.d.iter().map(|&a| -(s * a)).collect(),
            },
        )
    }
    // (1/u)' = −u' / u².
    fn recip(&self) -> Dual {
        let r = Interval::ONE / self.v;
        let r2 = r * r;
        Dual {
            v: r,
            d: self.d.iter().map(|&a| -(r2 * a)).collect(),
        }
    }
    // (√u)' = u' / (2 √u).
    fn sqrt(&self) -> Dual {
        let q = self.v.sqrt();
        let h = Interval::ONE / (Interval::point(2.0) * q);
        Dual {
            v: q,
            d: self.d.iter().map(|&a| h * a).collect(),
        }
    }
}

/// A truncated Taylor series `Σ_{k<L} c_k s^k` with coefficients in `T`.
#[derive(Clone, Debug)]
pub struct Series<T> {
    /// The coefficients `c_0, …, c_{L−1}`.
    pub c: Vec<T>,
}

impl<T: Scalar> Series<T> {
    /// The constant series `v` with `len` coefficients.
    pub fn constant(v: T, len: usize) -> Series<T> {
        let z = v.konst(Interval::ZERO);
        let mut c = vec![z; len];
        c[0] = v;
        Series { c }
    }
}

impl<T: Scalar> Add for Series<T> {
    type Output = Series<T>;
    fn add(self, o: Series<T>) -> Series<T> {
        Series {
            c: self.c.into_iter().zip(o.c).map(|(a, b)| a + b).collect(),
        }
    }
}

impl<T: Scalar> Sub for Series<T> {
    type Output = Series<T>;
    fn sub(self, o: Series<T>) -> Series<T> {
        Series {
            c: self.c.into_iter().zip(o.c).map(|(a, b)| a - b).collect(),
        }
    }
}

impl<T: Scalar> Mul for Series<T> {
    type Output = Series<T>;
    fn mul(self, o: Series<T>) -> Series<T> {
        let n = self.c.len();
        let c = (0..n)
            .map(|k| {
                let mut s = self.c[0].clone() * o.c[k].clone();
                for j in 1..=k {
                    s = s + self.c[j].clone() * o.c[k - j].clone();
                }
                s
            })
            .collect();
        Series { c }
    }
}

impl<T: Scalar> Neg for Series<T> {
    type Output = Series<T>;
    fn neg(self) -> Series<T> {
        Series {
            c: self.c.into_iter().map(|a| -a).collect(),
        }
    }
}

impl<T: Scalar> Scalar for Series<T> {
    fn konst(&self, c: Interval) -> Series<T> {
        Series::constant(self.c[0].konst(c), self.c.len())
    }
    fn scale(&self, c: Interval) -> Series<T> {
        Series {
            c: self.c.iter().map(|a| a.scale(c)).collect(),
        }
    }
    fn sin(&self) -> Series<T> {
        self.sin_cos().0
    }
    fn cos(&self) -> Series<T> {
        self.sin_cos().1
    }
    fn sin_cos(&self) -> (Series<T>, Series<T>) {
        let n = self.c.len();
        let (s0, c0) = self.c[0].sin_cos();
        let mut s = vec![s0];
        let mut c = vec![c0];
        for k in 1..n {
            let mut ss = self.c[1].clone() * c[k - 1].clone();
            let mut cc = self.c[1].clone() * s[k - 1].clone();
            for j in 2..=k {
                let ju = self.c[j].scale(Interval::point(j as f64));
                ss = ss + ju.clone() * c[k - j].clone();
                cc = cc + ju * s[k - j].clone();
            }
            let inv_k = Interval::ONE / Interval::point(k as f64);
            s.push(ss.scale(inv_k));
            c.push((-cc).scale(inv_k));
        }
        (Series { c: s }, Series { c })
    }
    fn recip(&self) -> Series<T> {
        let n = self.c.len();
        let r0 = self.c[0].recip();
        let mut r = vec![r0.clone()];
        for k in 1..n {
            let mut acc = self.c[1].clone() * r[k - 1].clone();
            for j in 2..=k {
                acc = acc + self.c[j].clone() * r[k - j].clone();
            }
            r.push(-(r0.clone() * acc));
        }
        Series { c: r }
    }
    fn sqrt(&self) -> Series<T> {
        let n = self.c.len();
        let q0 = self.c[0].sqrt();
        let inv2q0 = (q0.clone() + q0.clone()).recip();
        let mut q = vec![q0];
        for k in 1..n {
            let mut acc = self.c[k].clone();
            for j in 1..k {
                acc = acc - q[j].clone() * q[k - j].clone();
            }
            q.push(acc * inv2q0.clone());
        }
        Series { c: q }
    }
}

/// A smooth vector field `x' = f(x)`, written once for every [`Scalar`].
pub trait VectorField {
    /// The dimension of the state.
    fn dim(&self) -> usize;
    /// `f(x)`.
    fn eval<S: Scalar>(&self, x: &[S]) -> Vec<S>;
}

/// The normalized Taylor coefficients `x_0, …, x_order` of the solution through `x0`
/// (`result[k][i]` is the coefficient of `s^k` of component `i`).
pub fn coefficients<F: VectorField, T: Scalar>(f: &F, x0: &[T], order: usize) -> Vec<Vec<T>> {
    let len = order + 1;
    let mut xs: Vec<Series<T>> = x0
        .iter()
        .map(|v| Series::constant(v.clone(), len))
        .collect();
    for k in 0..order {
        let fx = f.eval(&xs);
        let inv = Interval::ONE / Interval::point((k + 1) as f64);
        for (xi, fi) in xs.iter_mut().zip(fx) {
            xi.c[k + 1] = fi.c[k].scale(inv);
        }
    }
    (0..len)
        .map(|k| xs.iter().map(|s| s.c[k].clone()).collect())
        .collect()
}
