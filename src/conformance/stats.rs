//! L3's statistics: two-sample tests of a port's ensemble against hvi-dem's, Holm's
//! step-down correction for the family of tests, and the ensemble size a test needs.
//!
//! - **Welch's t** compares means without assuming equal variances:
//!   `t = (x̄ − ȳ) / sqrt(s_x²/n + s_y²/m)`, with the Welch–Satterthwaite degrees of
//!   freedom `ν = (a + b)² / (a²/(n−1) + b²/(m−1))`, `a = s_x²/n`, `b = s_y²/m`; the
//!   two-sided p-value is `I_{ν/(ν+t²)}(ν/2, ½)` (regularised incomplete beta).
//! - **Kolmogorov–Smirnov** compares whole distributions: `D = sup |F_x − F_y|` of the
//!   empirical distribution functions, p-value from the Kolmogorov distribution
//!   `Q(λ) = 2 Σ_{k≥1} (−1)^{k−1} e^{−2k²λ²}` at `λ = (√N + 0.12 + 0.11/√N)·D`,
//!   `N = nm/(n+m)` (Stephens' small-sample form).
//! - **Holm–Bonferroni**: with `m` p-values sorted ascending, test `k` (from 0) rejects
//!   when `p_(k) ≤ α/(m − k)` and every smaller one rejected: the chance that an honest
//!   port fails any test of the family is at most α.
//! - **Power**: to detect a difference of means `δ` with power `1 − β` at the Holm
//!   worst-case level `α/m`, two ensembles of `n` members each need
//!   `n ≥ 2 (z_{1−α/(2m)} + z_{1−β})² (s/δ)²`, `s` the members' standard deviation.

/// Mean and unbiased variance.
fn mean_var(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, v)
}

/// Two-sided p-value of Welch's t-test of equal means. Two constant samples give 1 when
/// equal and 0 when not.
pub fn welch(x: &[f64], y: &[f64]) -> f64 {
    let (mx, vx) = mean_var(x);
    let (my, vy) = mean_var(y);
    let (a, b) = (vx / x.len() as f64, vy / y.len() as f64);
    if a + b == 0.0 {
        return if mx == my { 1.0 } else { 0.0 };
    }
    let t = (mx - my) / (a + b).sqrt();
    let nu = (a + b).powi(2) / (a * a / (x.len() as f64 - 1.0) + b * b / (y.len() as f64 - 1.0));
    incomplete_beta(nu / 2.0, 0.5, nu / (nu + t * t))
}

/// Two-sided p-value of the two-sample Kolmogorov–Smirnov test, and D.
pub fn kolmogorov_smirnov(x: &[f64], y: &[f64]) -> (f64, f64) {
    let mut a = x.to_vec();
    let mut b = y.to_vec();
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    let (n, m) = (a.len() as f64, b.len() as f64);
    let (mut i, mut j, mut d) = (0usize, 0usize, 0.0f64);
    while i < a.len() && j < b.len() {
        let v = a[i].min(b[j]);
        while i < a.len() && a[i] <= v {
            i += 1;
        }
        while j < b.len() && b[j] <= v {
            j += 1;
        }
        d = d.max((i as f64 / n - j as f64 / m).abs());
    }
    let ne = (n * m / (n + m)).sqrt();
    (kolmogorov_q((ne + 0.12 + 0.11 / ne) * d), d)
}

/// `Q(λ) = 2 Σ (−1)^{k−1} e^{−2k²λ²}`, 1 for small λ.
fn kolmogorov_q(lambda: f64) -> f64 {
    if lambda < 0.2 {
        return 1.0;
    }
    let mut s = 0.0;
    for k in 1..=100 {
        let k = k as f64;
        let term = 2.0 * (-2.0 * k * k * lambda * lambda).exp();
        s += if k as u64 % 2 == 1 { term } else { -term };
        if term < 1e-12 {
            break;
        }
    }
    s.clamp(0.0, 1.0)
}

/// Which of `p` Holm's step-down procedure rejects at family-wise rate `alpha`.
pub fn holm(p: &[f64], alpha: f64) -> Vec<bool> {
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut reject = vec![false; p.len()];
    let m = p.len();
    for (k, &i) in order.iter().enumerate() {
        if p[i] <= alpha / (m - k) as f64 {
            reject[i] = true;
        } else {
            break;
        }
    }
    reject
}

/// Members per ensemble needed to detect a difference of means of `d` standard
/// deviations with power `power` in a family of `m` tests at rate `alpha`.
pub fn members_needed(d: f64, alpha: f64, m: usize, power: f64) -> f64 {
    let z = normal_quantile(1.0 - alpha / (2.0 * m as f64)) + normal_quantile(power);
    2.0 * (z / d).powi(2)
}

/// The difference of means (in standard deviations) that `n` members per ensemble
/// detect with power `power` in a family of `m` tests at rate `alpha`.
pub fn detectable(n: usize, alpha: f64, m: usize, power: f64) -> f64 {
    let z = normal_quantile(1.0 - alpha / (2.0 * m as f64)) + normal_quantile(power);
    z * (2.0 / n as f64).sqrt()
}

/// Standard normal CDF, `½ erfc(−x/√2)`.
fn normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// Inverse of [`normal_cdf`] by bisection (to 1e-12).
fn normal_quantile(p: f64) -> f64 {
    let (mut lo, mut hi) = (-40.0, 40.0);
    while hi - lo > 1e-12 {
        let mid = 0.5 * (lo + hi);
        if normal_cdf(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Complementary error function, Chebyshev fit with relative error < 1.2e-7 everywhere
/// (Numerical Recipes, `erfcc`).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.26551223
            + t * (1.00002368
                + t * (0.37409196
                    + t * (0.09678418
                        + t * (-0.18628806
                            + t * (0.27886807
                                + t * (-1.13520398
                                    + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277)))))))))
            .exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// `ln Γ(x)`, Lanczos approximation (g = 7, 9 terms), x > 0.
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.5203681218851,
        -1259.1392167224028,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507343278686905,
        -0.13857109526572012,
        9.984_369_578_019_572e-6,
        1.5056327351493116e-7,
    ];
    let x = x - 1.0;
    let t = x + 7.5;
    let s = C[1..]
        .iter()
        .enumerate()
        .fold(C[0], |s, (k, c)| s + c / (x + k as f64 + 1.0));
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + s.ln()
}

/// Regularised incomplete beta `I_x(a, b)` by its continued fraction (Lentz).
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    if x > (a + 1.0) / (a + b + 2.0) {
        return 1.0 - incomplete_beta(b, a, 1.0 - x);
    }
    let tiny = 1e-300;
    let (mut c, mut d) = (1.0, 1.0 - (a + b) * x / (a + 1.0));
    d = if d.abs() < tiny { tiny } else { d };
    d = 1.0 / d;
    let mut f = d;
    for m in 1..300 {
        let m = m as f64;
        for num in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + num * d;
            d = if d.abs() < tiny { tiny } else { d };
            c = 1.0 + num / c;
            c = if c.abs() < tiny { tiny } else { c };
            d = 1.0 / d;
            f *= c * d;
        }
        if (c * d - 1.0).abs() < 1e-15 {
            break;
        }
    }
    front * f / a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p_values_match_tables() {
        // t = 2.228 with ν = 10 is the two-sided 5 % point of Student's t.
        let p = incomplete_beta(5.0, 0.5, 10.0 / (10.0 + 2.228f64.powi(2)));
        assert!((p - 0.05).abs() < 2e-4, "{p}");
        // Q(1.358) = 0.05, the KS 5 % point.
        assert!((kolmogorov_q(1.358) - 0.05).abs() < 1e-3);
        assert!((normal_quantile(0.975) - 1.959964).abs() < 1e-5);
        let x: Vec<f64> = (0..20).map(|k| k as f64).collect();
        let y: Vec<f64> = (0..20).map(|k| k as f64 + 30.0).collect();
        assert!(welch(&x, &y) < 1e-10 && kolmogorov_smirnov(&x, &y).0 < 1e-6);
        assert!(welch(&x, &x) > 0.999 && kolmogorov_smirnov(&x, &x).0 > 0.999);
    }

    #[test]
    fn holm_rejects_step_down() {
        assert_eq!(
            holm(&[0.001, 0.04, 0.03, 0.5], 0.05),
            [true, false, false, false]
        );
        assert_eq!(holm(&[0.001, 0.012, 0.5], 0.05), [true, true, false]);
        // 2 (z_{0.99875} + z_{0.8})² = 2 (3.023 + 0.842)² ≈ 29.9 at d = 1, m = 2
        assert!((members_needed(1.0, 0.005, 2, 0.8) - 29.9).abs() < 0.1);
    }
}
