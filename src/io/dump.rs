//! LAMMPS text dumps (`dump custom ... id type x y z vx vy vz`): writing and reading.
//!
//! A frame:
//! ```text
//! ITEM: TIMESTEP
//! 500
//! ITEM: NUMBER OF ATOMS
//! 2
//! ITEM: BOX BOUNDS ss ss ss
//! xlo xhi
//! ylo yhi
//! zlo zhi
//! ITEM: ATOMS id type x y z vx vy vz
//! 1 1 0.5 0 0 1 0 0
//! ```
//! Rows are sorted by id and every float round-trips exactly, so OVITO, LAMMPS tools and
//! `hvi-dem compare` read the same numbers that were integrated.

use std::io::{BufRead, Write};

use super::float;
use crate::neighbor::bounds;
use crate::system::System;

/// Write one frame of `sys` at `step`. The atom type is the body number (1-based).
pub fn write_frame(w: &mut impl Write, step: u64, sys: &System) -> std::io::Result<()> {
    let (lo, hi) = bounds(&sys.pos);
    writeln!(
        w,
        "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ss ss ss",
        sys.len()
    )?;
    for k in 0..3 {
        writeln!(w, "{} {}", float(lo[k]), float(hi[k]))?;
    }
    writeln!(w, "ITEM: ATOMS id type x y z vx vy vz")?;
    for i in 0..sys.len() {
        let (x, v) = (sys.pos[i], sys.vel[i]);
        writeln!(
            w,
            "{} {} {} {} {} {} {} {}",
            i + 1,
            sys.body[i] + 1,
            float(x.x),
            float(x.y),
            float(x.z),
            float(v.x),
            float(v.y),
            float(v.z)
        )?;
    }
    Ok(())
}

/// One frame read back: the step and, sorted by id, each atom's id, type, position and
/// velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub step: u64,
    pub ids: Vec<u64>,
    pub types: Vec<u32>,
    pub pos: Vec<[f64; 3]>,
    pub vel: Vec<[f64; 3]>,
}

/// Read every frame of a LAMMPS text dump. The `ITEM: ATOMS` line must name `id`, `x`,
/// `y`, `z`, `vx`, `vy`, `vz` (in any order; `type` and other columns optional). Errors
/// give the line number and what was expected.
pub fn read_frames(r: impl BufRead, origin: &str) -> Result<Vec<Frame>, String> {
    let mut lines = r.lines().enumerate().map(|(k, l)| (k + 1, l));
    let mut next = |what: &str| -> Result<(usize, String), String> {
        match lines.next() {
            Some((k, Ok(l))) => Ok((k, l)),
            Some((k, Err(e))) => Err(format!("{origin}:{k}: {e}")),
            None => Err(format!("{origin}: ends early, expected {what}")),
        }
    };
    let mut frames = Vec::new();
    loop {
        let (k, head) = match next("ITEM: TIMESTEP") {
            Ok(x) => x,
            Err(_) if !frames.is_empty() => break,
            Err(e) => return Err(e),
        };
        if head.trim().is_empty() {
            continue;
        }
        if head.trim() != "ITEM: TIMESTEP" {
            return Err(format!(
                "{origin}:{k}: expected 'ITEM: TIMESTEP', found '{}'",
                clip(&head)
            ));
        }
        let (k, s) = next("a timestep")?;
        let step: u64 = s.trim().parse().map_err(|_| {
            format!(
                "{origin}:{k}: timestep '{}' is not a whole number",
                clip(&s)
            )
        })?;
        let (k, s) = next("ITEM: NUMBER OF ATOMS")?;
        if s.trim() != "ITEM: NUMBER OF ATOMS" {
            return Err(format!(
                "{origin}:{k}: expected 'ITEM: NUMBER OF ATOMS', found '{}'",
                clip(&s)
            ));
        }
        let (k, s) = next("an atom count")?;
        let n: usize = s.trim().parse().map_err(|_| {
            format!(
                "{origin}:{k}: atom count '{}' is not a whole number",
                clip(&s)
            )
        })?;
        let (k, s) = next("ITEM: BOX BOUNDS")?;
        if !s.starts_with("ITEM: BOX BOUNDS") {
            return Err(format!(
                "{origin}:{k}: expected 'ITEM: BOX BOUNDS', found '{}'",
                clip(&s)
            ));
        }
        for _ in 0..3 {
            next("a box bounds line")?;
        }
        let (k, s) = next("ITEM: ATOMS")?;
        let cols: Vec<&str> = s
            .strip_prefix("ITEM: ATOMS")
            .ok_or_else(|| format!("{origin}:{k}: expected 'ITEM: ATOMS ...'"))?
            .split_whitespace()
            .collect();
        let col = |name: &str| cols.iter().position(|c| *c == name);
        let need = ["id", "x", "y", "z", "vx", "vy", "vz"];
        let idx: Vec<usize> = need
            .iter()
            .map(|c| {
                col(c).ok_or_else(|| {
                    format!("{origin}:{k}: the ATOMS columns lack '{c}' (need id x y z vx vy vz)")
                })
            })
            .collect::<Result<_, _>>()?;
        let tcol = col("type");
        let mut rows: Vec<(u64, u32, [f64; 3], [f64; 3])> = Vec::with_capacity(n.min(1 << 16));
        for _ in 0..n {
            let (k, s) = next("an atom row")?;
            let f: Vec<&str> = s.split_whitespace().collect();
            if f.len() < cols.len() {
                return Err(format!(
                    "{origin}:{k}: atom row has {} columns, the header names {}",
                    f.len(),
                    cols.len()
                ));
            }
            let num = |c: usize| -> Result<f64, String> {
                f[c].parse::<f64>()
                    .map_err(|_| format!("{origin}:{k}: '{}' is not a number", clip(f[c])))
            };
            let id: u64 = f[idx[0]].parse().map_err(|_| {
                format!(
                    "{origin}:{k}: id '{}' is not a whole number",
                    clip(f[idx[0]])
                )
            })?;
            let ty: u32 = match tcol {
                Some(c) => f[c].parse().map_err(|_| {
                    format!("{origin}:{k}: type '{}' is not a whole number", clip(f[c]))
                })?,
                None => 1,
            };
            rows.push((
                id,
                ty,
                [num(idx[1])?, num(idx[2])?, num(idx[3])?],
                [num(idx[4])?, num(idx[5])?, num(idx[6])?],
            ));
        }
        rows.sort_by_key(|r| r.0);
        if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(format!(
                "{origin}: frame at step {step} lists atom id {} twice",
                w[0].0
            ));
        }
        frames.push(Frame {
            step,
            ids: rows.iter().map(|r| r.0).collect(),
            types: rows.iter().map(|r| r.1).collect(),
            pos: rows.iter().map(|r| r.2).collect(),
            vel: rows.iter().map(|r| r.3).collect(),
        });
    }
    Ok(frames)
}

fn clip(s: &str) -> String {
    s.chars().take(60).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn write_then_read_is_exact() {
        let sys = System {
            pos: vec![
                Vector3::new(0.1, -1.0 / 3.0, 2e-9),
                Vector3::new(1e20, 0.0, -7.25),
            ],
            vel: vec![Vector3::new(1.0, 2.0, 3.0), Vector3::new(-0.5, 1e-300, 4.0)],
            body: vec![0, 1],
            ..Default::default()
        };
        let mut buf = Vec::new();
        write_frame(&mut buf, 0, &sys).unwrap();
        write_frame(&mut buf, 10, &sys).unwrap();
        let frames = read_frames(buf.as_slice(), "test").unwrap();
        assert_eq!(frames.len(), 2);
        assert_eq!(frames[1].step, 10);
        assert_eq!(frames[0].ids, vec![1, 2]);
        assert_eq!(frames[0].types, vec![1, 2]);
        for i in 0..2 {
            for k in 0..3 {
                assert_eq!(frames[0].pos[i][k].to_bits(), sys.pos[i][k].to_bits());
                assert_eq!(frames[0].vel[i][k].to_bits(), sys.vel[i][k].to_bits());
            }
        }
    }

    #[test]
    fn malformed_dumps_are_refused_with_a_line_number() {
        let bad = "ITEM: TIMESTEP\nx\n";
        assert!(read_frames(bad.as_bytes(), "d")
            .unwrap_err()
            .contains("d:2"));
        assert!(read_frames("".as_bytes(), "d").is_err());
    }
}
