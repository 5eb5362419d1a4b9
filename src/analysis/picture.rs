//! Side view of the debris cloud as a PNG: the particles projected onto the plane of the
//! impact axis and x (x across, the projectile coming from the top), nearer particles
//! drawn over farther ones, with axes in σ, a scale bar (with mm when the scene has
//! `[units]`), the time stamp, the plate's initial rear face (grey line), the cloud's
//! measured extent (dashed box: L_a high, L_r wide, its lower edge the leading edge), and
//! a colour bar saying what the colour is: the log size of the particle's fragment (dark
//! blue single particles, yellow the largest fragment) or its speed over v0.

use std::path::Path;

use nalgebra::Vector3;
use plotters::prelude::*;

use super::cloud::quantile;
use super::{Analysis, Snapshot};
use crate::error::Error;
use crate::plot::{colour_bar, draw_png, ramp};

/// Width of the particle panel (pixels); the height follows the view's aspect ratio.
const PANEL_WIDTH: f64 = 760.0;
/// Tallest particle panel (pixels).
const PANEL_MAX_HEIGHT: f64 = 900.0;
/// Pixels around the panel: margins, axis labels and caption (left + right, top + bottom).
const FRAME: (f64, f64) = (12.0 + 70.0 + 12.0, 12.0 + 45.0 + 12.0 + 30.0);
/// Width of the colour bar (pixels).
const BAR: u32 = 120;
/// Speeds are coloured up to this multiple of v0.
const SPEED_TOP: f64 = 1.2;

/// What a side view's colour shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colour {
    FragmentSize,
    Speed,
}

/// The particles to draw, back to front: of the particles whose picture position falls in
/// one cell of `cells_per_sigma` cells per σ (one cell per circle radius), only the
/// front-most (smallest depth `d`), since it covers the others. The picture then draws a
/// number of circles bounded by its own size, whatever the particle count.
fn visible(
    h: &[f64],
    v: &[f64],
    d: &[f64],
    origin: (f64, f64),
    cells_per_sigma: f64,
) -> Vec<usize> {
    let cell = |x: f64, o: f64| ((x - o) * cells_per_sigma).floor() as i64;
    let mut front: std::collections::HashMap<(i64, i64), usize> = Default::default();
    for i in 0..h.len() {
        let key = (cell(h[i], origin.0), cell(v[i], origin.1));
        let slot = front.entry(key).or_insert(i);
        if d[i] < d[*slot] || (d[i] == d[*slot] && i < *slot) {
            *slot = i;
        }
    }
    let mut order: Vec<usize> = front.into_values().collect();
    order.sort_by(|&i, &j| d[j].total_cmp(&d[i]).then(i.cmp(&j)));
    order
}

/// Write the side view of `snap` to `path`.
pub fn side_view(path: &Path, a: &Analysis, snap: &Snapshot, colour: Colour) -> Result<(), Error> {
    let axis = Vector3::from(a.impact.axis);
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
    let normal = Vector3::from(a.impact.normal);
    // Picture coordinates: across (σ), and height above the plate's initial rear face.
    let (h, v): (Vec<f64>, Vec<f64>) = snap
        .pos
        .iter()
        .map(|p| (p.dot(&e1), a.impact.rear - p.dot(&normal)))
        .unzip();
    // Frame the middle 99.8% so a few far strays do not shrink the picture.
    let bound = |w: &[f64]| {
        let mut w = w.to_vec();
        (quantile(&mut w, 0.001) - 2.0, quantile(&mut w, 0.999) + 2.0)
    };
    let ((h0, h1), (v0, v1)) = (bound(&h), bound(&v));
    let scale = (PANEL_WIDTH / (h1 - h0)).min(PANEL_MAX_HEIGHT / (v1 - v0));
    // One σ is as many pixels across as down (up to the frame's estimated size).
    let (pw, ph) = ((h1 - h0) * scale, (v1 - v0) * scale);
    let size = (
        (pw + FRAME.0).ceil() as u32 + BAR,
        (ph + FRAME.1).ceil() as u32,
    );

    let sizes = {
        let mut s = vec![0usize; a.label.iter().map(|&l| l as usize + 1).max().unwrap_or(0)];
        for &l in &a.label {
            s[l as usize] += 1;
        }
        s
    };
    let biggest = sizes.iter().copied().max().unwrap_or(1).max(2) as f64;
    let tone = |i: usize| match colour {
        Colour::FragmentSize => ramp((sizes[a.label[i] as usize] as f64).ln() / biggest.ln()),
        Colour::Speed => ramp(snap.vel[i].norm() / (SPEED_TOP * a.impact.v0)),
    };
    let d: Vec<f64> = snap.pos.iter().map(|p| p.dot(&depth_dir)).collect();
    let radius = (0.5 * a.impact.spacing * scale).max(1.0);
    let order = visible(&h, &v, &d, (h0, v0), scale / radius);

    let mm_per_sigma = a.physical.map(|p| p.diameter_mm / a.impact.diameter);
    let time = match a.physical {
        Some(p) => format!("t = {:.2} τ = {:.2} µs", a.time, p.time_us),
        None => format!("t = {:.2} τ", a.time),
    };
    let meaning = match colour {
        Colour::FragmentSize => "colour: fragment size",
        Colour::Speed => "colour: speed",
    };
    let title = format!(
        "{time} · v0 = {:.2} σ/τ · t/D = {:.2} · {meaning}",
        a.impact.v0, a.t_over_d
    );
    let bar_label = match colour {
        Colour::FragmentSize => "log₁₀ (particles in the fragment)".to_string(),
        Colour::Speed => "speed / v0".to_string(),
    };
    let bar_range = match colour {
        Colour::FragmentSize => 0.0..biggest.log10(),
        Colour::Speed => 0.0..SPEED_TOP,
    };
    let centre = Vector3::from(a.impact.origin).dot(&e1);
    let cloud_box = a.cloud.map(|c| {
        let (bottom, top) = (-c.front, -c.front + c.l_a);
        [(centre - 0.5 * c.l_r, top), (centre + 0.5 * c.l_r, bottom)]
    });

    draw_png(path, size, |root| {
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        let (panel, bar) = root.split_horizontally(size.0 - BAR);
        let mut chart = ChartBuilder::on(&panel)
            .caption(&title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(h0..h1, v0..v1)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("across the impact axis (σ)")
            .y_desc("above the plate's initial rear face (σ)")
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(e)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(h0, 0.0), (h1, 0.0)],
                RGBColor(170, 170, 170).stroke_width(1),
            )))
            .map_err(e)?;
        chart
            .draw_series(order.iter().map(|&i| {
                let c = tone(i);
                Circle::new((h[i], v[i]), radius, RGBColor(c[0], c[1], c[2]).filled())
            }))
            .map_err(e)?;
        if let Some([(x0, y0), (x1, y1)]) = cloud_box {
            let dash = RGBColor(200, 30, 30).stroke_width(1);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)],
                    6,
                    4,
                    dash,
                ))
                .map_err(e)?;
            chart
                .draw_series([
                    Text::new(
                        "L_r",
                        (0.5 * (x0 + x1), y1),
                        ("sans-serif", 13).into_font().color(&RGBColor(200, 30, 30)),
                    ),
                    Text::new(
                        "L_a",
                        (x1, 0.5 * (y0 + y1)),
                        ("sans-serif", 13).into_font().color(&RGBColor(200, 30, 30)),
                    ),
                ])
                .map_err(e)?;
        }
        // Scale bar: a round length, about a fifth of the width, bottom left.
        let len = nice_length(0.2 * (h1 - h0));
        let (sx, sy) = (h0 + 0.05 * (h1 - h0), v0 + 0.06 * (v1 - v0));
        let label = match mm_per_sigma {
            Some(k) => format!("{len} σ = {:.2} mm", len * k),
            None => format!("{len} σ"),
        };
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(sx, sy), (sx + len, sy)],
                BLACK.stroke_width(4),
            )))
            .map_err(e)?;
        chart
            .draw_series(std::iter::once(Text::new(
                label,
                (sx, sy + 0.05 * (v1 - v0)),
                ("sans-serif", 13),
            )))
            .map_err(e)?;
        colour_bar(&bar, &bar_label, bar_range.clone())
    })
}

/// The largest of 1, 2, 5 × 10^k not above `x` (at least 1).
fn nice_length(x: f64) -> f64 {
    let p = 10f64.powf(x.max(1.0).log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|k| k * p)
        .find(|&l| l <= x)
        .unwrap_or(p)
}

#[cfg(test)]
mod tests {
    use super::nice_length;

    #[test]
    fn scale_bar_lengths_are_round() {
        assert_eq!(nice_length(13.0), 10.0);
        assert_eq!(nice_length(27.0), 20.0);
        assert_eq!(nice_length(7.0), 5.0);
        assert_eq!(nice_length(0.3), 1.0);
    }
}
