//! Files in and out: LAMMPS-style dumps, the thermo table, the run summary.

pub mod atomic;
pub mod dump;
pub mod input;
pub mod lammps_data;
pub mod thermo;

/// A float as the shortest text that reads back to the same `f64`: plain decimals for
/// ordinary magnitudes, scientific notation for very small or large ones.
pub fn float(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::float;

    #[test]
    fn floats_round_trip() {
        for v in [
            0.0,
            -0.0,
            1.0,
            0.1,
            1.0 / 3.0,
            1e-300,
            -2.5e-7,
            6.02e23,
            f64::MAX,
            f64::MIN_POSITIVE,
            12345.678901234567,
        ] {
            let s = float(v);
            assert_eq!(
                s.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{v} -> {s}"
            );
        }
    }
}
