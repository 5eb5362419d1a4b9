//! Ensemble statistics of one observable over runs that differ only in their seed.
//!
//! For the finite values `x_1 … x_n` among the runs (a run without a cloud has no cloud
//! measures and is left out, so `n` may be below the number of runs):
//! - mean `x̄ = Σ x_i / n`;
//! - sample standard deviation `s = sqrt(Σ (x_i − x̄)² / (n − 1))` (NaN for n < 2);
//! - standard error of the mean `s / sqrt(n)`.

use serde::Serialize;

/// Mean, standard deviation and standard error of one observable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stat {
    pub n: usize,
    pub mean: f64,
    pub sd: f64,
    pub se: f64,
}

impl Stat {
    /// Statistics of the finite values among `values`.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Stat {
        let v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return Stat {
                n,
                mean: f64::NAN,
                sd: f64::NAN,
                se: f64::NAN,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n < 2 {
            f64::NAN
        } else {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        };
        Stat {
            n,
            mean,
            sd,
            se: sd / (n as f64).sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_by_hand() {
        // 1, 2, 3, 4: mean 2.5, Σ(x − x̄)² = 5, s = sqrt(5/3), se = s/2.
        let s = Stat::of([1.0, 2.0, f64::NAN, 3.0, 4.0]);
        assert_eq!(s.n, 4);
        assert!((s.mean - 2.5).abs() < 1e-15);
        assert!((s.sd - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((s.se - s.sd / 2.0).abs() < 1e-15);
        let one = Stat::of([7.0]);
        assert_eq!((one.n, one.mean), (1, 7.0));
        assert!(one.sd.is_nan() && one.se.is_nan());
        assert!(Stat::of([]).mean.is_nan());
    }
}
