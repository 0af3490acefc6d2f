//! The noncentrality of a chi-square test under an alternative: how far a sampler with true
//! cell probabilities `q` sits from the expected `p`, in the units the test sees.

/// The noncentrality `lambda = n sum_c (q_c - p_c)^2 / p_c` of a chi-square test that
/// compares samples of true cell probabilities `q` against expected `p`: the statistic's
/// expected excess over its degrees of freedom. With `dof` cells, a test at level alpha
/// rejects with high probability once `lambda` is several times `sqrt(2 dof)`.
pub fn chi_square_noncentrality(q: &[f64], p: &[f64], n: f64) -> f64 {
    n * q
        .iter()
        .zip(p)
        .filter(|(_, &p)| p > 0.0)
        .map(|(&q, &p)| (q - p) * (q - p) / p)
        .sum::<f64>()
}
