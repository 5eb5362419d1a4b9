//! Side view of the debris cloud as a PNG: the particles projected onto the x–z plane
//! (x horizontal, the plate normal downwards — the projectile comes from the top), nearer particles drawn over farther ones, coloured by the size of the
//! fragment they belong to on a log scale: dark blue = single particles, yellow = the
//! largest fragment. A grey line marks the plate's initial rear face.

use std::path::Path;

use nalgebra::Vector3;

use super::cloud::quantile;
use super::{Analysis, Snapshot};
use crate::error::Error;

/// Longest side of the picture (pixels).
const LONG_SIDE: f64 = 900.0;

/// Colour for `t` in [0, 1]: a five-stop ramp close to viridis.
pub fn ramp(t: f64) -> [u8; 3] {
    let stops: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let x = t.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    let c = |i: usize| (stops[k][i] + f * (stops[k + 1][i] - stops[k][i])).round() as u8;
    [c(0), c(1), c(2)]
}

/// What a side view's colour shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colour {
    FragmentSize,
    Speed,
}

/// Write the side view of `snap` to `path`.
pub fn side_view(path: &Path, a: &Analysis, snap: &Snapshot, colour: Colour) -> Result<(), Error> {
    let axis = Vector3::from(a.impact.normal);
    // Horizontal unit vector: x projected off the axis (y when the axis is along x).
    let e1 = {
        let x = Vector3::x();
        let h = x - x.dot(&axis) * axis;
        if h.norm() > 1e-6 {
            h.normalize()
        } else {
            Vector3::y()
        }
    };
    let depth_dir = axis.cross(&e1);
    let (h, v): (Vec<f64>, Vec<f64>) = snap.pos.iter().map(|p| (p.dot(&e1), p.dot(&axis))).unzip();
    // Frame the middle 99.8% so a few far strays do not shrink the picture.
    let bound = |w: &[f64]| {
        let mut w = w.to_vec();
        (quantile(&mut w, 0.001), quantile(&mut w, 0.999))
    };
    let ((h0, h1), (v0, v1)) = (bound(&h), bound(&v));
    let pad = 2.0;
    let (h0, h1, v0, v1) = (h0 - pad, h1 + pad, v0 - pad, v1 + pad);
    let scale = LONG_SIDE / (h1 - h0).max(v1 - v0);
    let (w, ht) = (
        ((h1 - h0) * scale).ceil() as usize,
        ((v1 - v0) * scale).ceil() as usize,
    );
    let mut img = vec![255u8; w * ht * 3];
    let mut put = |x: i64, y: i64, c: [u8; 3]| {
        if x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < ht {
            let k = (y as usize * w + x as usize) * 3;
            img[k..k + 3].copy_from_slice(&c);
        }
    };
    let rear_row = ((a.impact.rear - v0) * scale).round() as i64;
    for x in 0..w as i64 {
        put(x, rear_row, [170, 170, 170]);
    }
    let sizes = {
        let mut s = vec![0usize; a.label.iter().map(|&l| l as usize + 1).max().unwrap_or(0)];
        for &l in &a.label {
            s[l as usize] += 1;
        }
        s
    };
    let biggest = sizes.iter().copied().max().unwrap_or(1).max(2) as f64;
    let mut order: Vec<usize> = (0..snap.pos.len()).collect();
    let d: Vec<f64> = snap.pos.iter().map(|p| p.dot(&depth_dir)).collect();
    order.sort_by(|&i, &j| d[j].total_cmp(&d[i]));
    let r = (0.5 * 1.122 * scale).max(1.0);
    let ri = r.ceil() as i64;
    for i in order {
        let c = match colour {
            Colour::FragmentSize => ramp((sizes[a.label[i] as usize] as f64).ln() / biggest.ln()),
            Colour::Speed => ramp(snap.vel[i].norm() / (1.2 * a.impact.v0)),
        };
        let (cx, cy) = ((h[i] - h0) * scale, (v[i] - v0) * scale);
        for dy in -ri..=ri {
            for dx in -ri..=ri {
                if ((dx * dx + dy * dy) as f64) <= r * r {
                    put(cx as i64 + dx, cy as i64 + dy, c);
                }
            }
        }
    }
    write_png(path, w, ht, &img)
}

/// Write an RGB image.
pub fn write_png(path: &Path, w: usize, h: usize, rgb: &[u8]) -> Result<(), Error> {
    let f = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(f), w as u32, h as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let err = |e: png::EncodingError| Error::Run(format!("{}: {e}", path.display()));
    let mut wr = enc.write_header().map_err(err)?;
    wr.write_image_data(rgb).map_err(err)
}

#[cfg(test)]
mod tests {
    use super::ramp;

    #[test]
    fn ramp_ends_at_its_stops() {
        assert_eq!(ramp(0.0), [68, 1, 84]);
        assert_eq!(ramp(1.0), [253, 231, 37]);
        assert_eq!(ramp(2.0), ramp(1.0));
    }
}
