//! Forward-mode dual numbers, for the exact Jacobian of the equilibrium
//! residuals (MODEL.md §10: "the Jacobian by finite differences or better").
//!
//! The model is written once, generic over [`Scalar`]: evaluated with `f64`
//! it gives the residuals, with [`Dual<N>`] it gives the residuals and their
//! derivatives along `N` seeded directions in one pass. Inner root solves
//! (per-node pressure, per-span deflection) iterate on real parts and then
//! take one Newton step in `T`, which carries the derivatives by the implicit
//! function theorem.

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// Arithmetic the model needs; implemented for `f64` and [`Dual`].
pub trait Scalar:
    Copy
    + std::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign<f64>
{
    /// True for plain reals (no derivative part): lets inner solvers skip
    /// the final derivative-carrying step.
    const REAL: bool;
    /// A constant (zero derivative).
    fn cst(v: f64) -> Self;
    /// The real part.
    fn re(self) -> f64;
    fn exp(self) -> Self;
    fn ln(self) -> Self;
    fn sqrt(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn atan(self) -> Self;
    /// `self^e` for a constant exponent; requires `self > 0` unless `e` is an
    /// integer-valued 1 (`0^e = 0` with zero derivative for `self ≤ 0`).
    fn powf(self, e: f64) -> Self;
    /// Replace the real part, keeping the derivatives.
    fn with_re(self, re: f64) -> Self;
    /// A value seeded in the auxiliary direction (the last one of a dual),
    /// used for an inner root `δ` whose derivatives are found implicitly.
    fn aux_var(re: f64) -> Self;
    /// Derivative along the auxiliary direction.
    fn aux(self) -> f64;
    /// Given `g(δ, θ)` carrying `∂g/∂δ` in the auxiliary direction, the root
    /// of `δ = g(δ, θ)` as a function of θ: value `δ* = g.re`, derivatives
    /// `∂g/∂θ / (1 − ∂g/∂δ)` (implicit function theorem), auxiliary part 0.
    fn implicit_aux(g: Self) -> Self;
    /// Substitute `δ = d(θ)` in a value that carries `∂/∂δ` in the auxiliary
    /// direction: `∂/∂θ += ∂/∂δ · dδ/dθ`, auxiliary part 0.
    fn eliminate_aux(self, d: Self) -> Self;
    /// The derivatives along the seeded directions but the auxiliary one,
    /// into `out` (as many as fit; zeros for plain reals).
    fn write_derivs(self, out: &mut [f64]);
    fn abs(self) -> Self {
        if self.re() < 0.0 { -self } else { self }
    }
}

impl Scalar for f64 {
    const REAL: bool = true;
    #[inline]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline]
    fn re(self) -> f64 {
        self
    }
    #[inline]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        f64::ln(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn atan(self) -> Self {
        f64::atan(self)
    }
    #[inline]
    fn powf(self, e: f64) -> Self {
        if self <= 0.0 { 0.0 } else { f64::powf(self, e) }
    }
    #[inline]
    fn with_re(self, re: f64) -> Self {
        re
    }
    #[inline]
    fn aux_var(re: f64) -> Self {
        re
    }
    #[inline]
    fn aux(self) -> f64 {
        0.0
    }
    #[inline]
    fn implicit_aux(g: Self) -> Self {
        g
    }
    #[inline]
    fn write_derivs(self, out: &mut [f64]) {
        out.fill(0.0);
    }
    #[inline]
    fn eliminate_aux(self, _d: Self) -> Self {
        self
    }
}

/// A value and its derivatives along `N` directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    pub re: f64,
    pub eps: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// The `i`-th seeded variable with value `v`.
    pub fn var(v: f64, i: usize) -> Self {
        let mut eps = [0.0; N];
        eps[i] = 1.0;
        Dual { re: v, eps }
    }
    /// Chain rule: a function with value `f` and derivative `df` at `self.re`.
    #[inline]
    fn chain(self, f: f64, df: f64) -> Self {
        let mut eps = self.eps;
        for e in &mut eps {
            *e *= df;
        }
        Dual { re: f, eps }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.re += o.re;
        for (a, b) in self.eps.iter_mut().zip(o.eps) {
            *a += b;
        }
        self
    }
}
impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.re -= o.re;
        for (a, b) in self.eps.iter_mut().zip(o.eps) {
            *a -= b;
        }
        self
    }
}
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut eps = [0.0; N];
        for (k, e) in eps.iter_mut().enumerate() {
            *e = self.eps[k] * o.re + self.re * o.eps[k];
        }
        Dual {
            re: self.re * o.re,
            eps,
        }
    }
}
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        let q = self.re * inv;
        let mut eps = [0.0; N];
        for (k, e) in eps.iter_mut().enumerate() {
            *e = (self.eps[k] - q * o.eps[k]) * inv;
        }
        Dual { re: q, eps }
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        self.re = -self.re;
        for e in &mut self.eps {
            *e = -*e;
        }
        self
    }
}
impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Self {
        self.re += o;
        self
    }
}
impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: f64) -> Self {
        self.re -= o;
        self
    }
}
impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, o: f64) -> Self {
        self *= o;
        self
    }
}
impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        self * (1.0 / o)
    }
}
impl<const N: usize> AddAssign for Dual<N> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<const N: usize> SubAssign for Dual<N> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl<const N: usize> MulAssign<f64> for Dual<N> {
    #[inline]
    fn mul_assign(&mut self, o: f64) {
        self.re *= o;
        for e in &mut self.eps {
            *e *= o;
        }
    }
}

impl<const N: usize> Scalar for Dual<N> {
    const REAL: bool = false;
    #[inline]
    fn cst(v: f64) -> Self {
        Dual {
            re: v,
            eps: [0.0; N],
        }
    }
    #[inline]
    fn re(self) -> f64 {
        self.re
    }
    #[inline]
    fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e)
    }
    #[inline]
    fn ln(self) -> Self {
        self.chain(self.re.ln(), 1.0 / self.re)
    }
    #[inline]
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        self.chain(s, 0.5 / s)
    }
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c)
    }
    #[inline]
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s)
    }
    #[inline]
    fn atan(self) -> Self {
        self.chain(self.re.atan(), 1.0 / (1.0 + self.re * self.re))
    }
    #[inline]
    fn powf(self, e: f64) -> Self {
        if self.re <= 0.0 {
            return Self::cst(0.0);
        }
        let v = self.re.powf(e);
        self.chain(v, e * v / self.re)
    }
    #[inline]
    fn with_re(mut self, re: f64) -> Self {
        self.re = re;
        self
    }
    #[inline]
    fn aux_var(re: f64) -> Self {
        Dual::var(re, N - 1)
    }
    #[inline]
    fn aux(self) -> f64 {
        self.eps[N - 1]
    }
    #[inline]
    fn implicit_aux(g: Self) -> Self {
        let k = 1.0 / (1.0 - g.eps[N - 1]);
        let mut eps = [0.0; N];
        for (e, ge) in eps.iter_mut().zip(g.eps).take(N - 1) {
            *e = ge * k;
        }
        Dual { re: g.re, eps }
    }
    #[inline]
    fn write_derivs(self, out: &mut [f64]) {
        out.fill(0.0);
        for (o, e) in out.iter_mut().zip(self.eps).take(N - 1) {
            *o = e;
        }
    }
    #[inline]
    fn eliminate_aux(mut self, d: Self) -> Self {
        let a = self.eps[N - 1];
        if a != 0.0 {
            for (e, de) in self.eps.iter_mut().zip(d.eps).take(N - 1) {
                *e += a * de;
            }
            self.eps[N - 1] = 0.0;
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type D2 = Dual<2>;

    fn f<T: Scalar>(x: T, y: T) -> T {
        (x * y).sin() + x.powf(2.5) / (y.exp() + 1.0) - (x * x + y * y).sqrt().ln() + y.atan()
    }

    #[test]
    fn derivatives_match_central_differences() {
        let (x, y) = (0.7, 1.3);
        let d = f(D2::var(x, 0), D2::var(y, 1));
        let h = 1e-6;
        let fx = (f(x + h, y) - f(x - h, y)) / (2.0 * h);
        let fy = (f(x, y + h) - f(x, y - h)) / (2.0 * h);
        assert!((d.re - f(x, y)).abs() < 1e-15);
        assert!((d.eps[0] - fx).abs() < 1e-8, "{} vs {}", d.eps[0], fx);
        assert!((d.eps[1] - fy).abs() < 1e-8, "{} vs {}", d.eps[1], fy);
    }

    #[test]
    fn implicit_root_derivative() {
        // δ = g(δ, θ) = θ·(1 − δ/2): root δ* = 2θ/(2+θ), dδ*/dθ = 4/(2+θ)².
        type D3 = Dual<3>;
        let theta = 0.5;
        let delta_star = 2.0 * theta / (2.0 + theta);
        let th = D3::var(theta, 0);
        let d = D3::aux_var(delta_star);
        let g = th * (-(d * 0.5) + 1.0);
        let root = D3::implicit_aux(g);
        assert!((root.re - delta_star).abs() < 1e-15);
        assert!((root.eps[0] - 4.0 / (2.5f64 * 2.5)).abs() < 1e-14);
        // A quantity depending on δ (y = δ²) gets dy/dθ = 2δ·dδ/dθ.
        let y = (d * d).eliminate_aux(root);
        assert!((y.eps[0] - 2.0 * delta_star * root.eps[0]).abs() < 1e-14);
        assert_eq!(y.eps[2], 0.0);
    }

    #[test]
    fn powf_of_non_positive_is_zero_with_zero_slope() {
        let d = D2::var(0.0, 0).powf(0.6);
        assert_eq!(d.re, 0.0);
        assert_eq!(d.eps, [0.0, 0.0]);
        assert_eq!(Scalar::powf(-1.0_f64, 0.6), 0.0);
    }
}
