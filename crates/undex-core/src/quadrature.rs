//! Numerical quadrature used by the exact reference solutions (and, for tests, a
//! composite Simpson rule to check integrals of the kernel and the references).

/// 8-point Gauss–Legendre nodes on [−1, 1] (positive half; the rule is symmetric).
const GL8_X: [f64; 4] =
    [0.183_434_642_495_649_8, 0.525_532_409_916_329, 0.796_666_477_413_626_7, 0.960_289_856_497_536_3];
/// The matching weights.
const GL8_W: [f64; 4] =
    [0.362_683_783_378_362, 0.313_706_645_877_887_3, 0.222_381_034_453_374_5, 0.101_228_536_290_376_3];

/// ∫_a^b f(s) ds by 8-point Gauss–Legendre (exact for polynomials of degree ≤ 15).
pub(crate) fn gauss_legendre_8(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let mid = 0.5 * (a + b);
    let half = 0.5 * (b - a);
    let mut sum = 0.0;
    for k in 0..4 {
        let dx = half * GL8_X[k];
        sum += GL8_W[k] * (f(mid - dx) + f(mid + dx));
    }
    sum * half
}

/// ∫_a^b f(s) ds by the composite Simpson rule with n (even) intervals.
#[cfg(test)]
pub(crate) fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + i as f64 * h);
    }
    sum * h / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: Gauss–Legendre with 8 points integrates x^14 and x^15 exactly on [−1, 1]
    /// (2/15 and 0) and the weights sum to 2. Tolerance: 1e-15 (rounding).
    #[test]
    fn gauss_legendre_rule_is_exact_to_degree_15() {
        assert!((gauss_legendre_8(|x| x.powi(14), -1.0, 1.0) - 2.0 / 15.0).abs() < 1e-15);
        assert!(gauss_legendre_8(|x| x.powi(15), -1.0, 1.0).abs() < 1e-15);
        assert!((gauss_legendre_8(|_| 1.0, -1.0, 1.0) - 2.0).abs() < 1e-15);
        assert!((gauss_legendre_8(|x| x.powi(12), 0.0, 1.0) - 1.0 / 13.0).abs() < 1e-15);
    }

    /// Reference: Simpson's rule is exact for cubics: ∫_0^2 x³ dx = 4. Tolerance 1e-13.
    #[test]
    fn simpson_is_exact_for_cubics() {
        assert!((simpson(|x| x * x * x, 0.0, 2.0, 4) - 4.0).abs() < 1e-13);
    }
}
