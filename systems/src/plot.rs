//! SVG plots of trajectories (plotters, SVG backend).

use std::path::Path;

use plotters::prelude::*;

use crate::error::SystemError;
use crate::models::CarGeometry;
use crate::simulate::Trajectory;

fn err<E: std::fmt::Display>(e: E) -> SystemError {
    SystemError::Plot(e.to_string())
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-3);
    (lo - pad, hi + pad)
}

/// Plots every state component of `traj` over time to an SVG file.
///
/// [`plot_states`] draws every state component over time;
/// [`plot_car_path`] draws the path of the rear axle in the plane with the
/// car's outline at regular intervals, on equal axes.
///
/// # Examples
///
/// ```
/// use lie_systems::{plot_states, Trajectory};
///
/// let t = Trajectory { t: vec![0.0, 1.0], states: vec![vec![0.0, 1.0], vec![1.0, 0.5]] };
/// let path = std::env::temp_dir().join("lie-systems-doc-plot.svg");
/// plot_states(&path, "example", &t, &["a", "b"]).unwrap();
/// assert!(std::fs::read_to_string(&path).unwrap().contains("<svg"));
/// ```
///
/// # Errors
///
/// [`SystemError::Plot`] if the file cannot be written.
pub fn plot_states(
    path: &Path,
    title: &str,
    traj: &Trajectory,
    names: &[&str],
) -> Result<(), SystemError> {
    let root = SVGBackend::new(path, (900, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (t0, t1) = range(traj.t.iter().copied());
    let (y0, y1) = range(traj.states.iter().flatten().copied());
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(32)
        .y_label_area_size(48)
        .build_cartesian_2d(t0..t1, y0..y1)
        .map_err(err)?;
    chart.configure_mesh().x_desc("t").draw().map_err(err)?;
    for (k, name) in names.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                traj.t.iter().zip(&traj.states).map(|(t, x)| (*t, x[k])),
                color.stroke_width(2),
            ))
            .map_err(err)?
            .label(*name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}

/// Plots the car's path `(x, y)` with its outline at `outlines` equally
/// spaced samples (and at both ends), plus extra polygons (obstacles), on
/// equal axes.
///
/// The path is coloured by gear ([`gears`]: forwards red, reverse
/// blue), and the outlines at the gear changes (cusps), at the start and at
/// the end are drawn bold.
///
/// # Errors
///
/// [`SystemError::Plot`] if the file cannot be written.
pub fn plot_car_path(
    path: &Path,
    title: &str,
    traj: &Trajectory,
    geometry: &CarGeometry,
    outlines: usize,
    obstacles: &[Vec<(f64, f64)>],
) -> Result<(), SystemError> {
    let root = SVGBackend::new(path, (900, 720)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut xs: Vec<f64> = Vec::new();
    let mut ys: Vec<f64> = Vec::new();
    for s in &traj.states {
        for (cx, cy) in geometry.corners(s[0], s[1], s[2]) {
            xs.push(cx);
            ys.push(cy);
        }
    }
    for o in obstacles {
        for &(a, b) in o {
            xs.push(a);
            ys.push(b);
        }
    }
    let (mut x0, mut x1) = range(xs.into_iter());
    let (mut y0, mut y1) = range(ys.into_iter());
    // Equal axes for a 900 x 720 canvas (plot area about 840 x 640).
    let aspect = 640.0 / 840.0;
    let (w, h) = (x1 - x0, y1 - y0);
    if h / w > aspect {
        let nw = h / aspect;
        x0 -= (nw - w) / 2.0;
        x1 += (nw - w) / 2.0;
    } else {
        let nh = w * aspect;
        y0 -= (nh - h) / 2.0;
        y1 += (nh - h) / 2.0;
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(32)
        .y_label_area_size(48)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x")
        .y_desc("y")
        .draw()
        .map_err(err)?;
    for o in obstacles {
        chart
            .draw_series(std::iter::once(Polygon::new(
                o.clone(),
                RGBColor(120, 120, 120).mix(0.5).filled(),
            )))
            .map_err(err)?;
    }
    let n = traj.states.len();
    let step = (n / outlines.max(1)).max(1);
    let mut picks: Vec<usize> = (0..n).step_by(step).collect();
    if n > 0 && picks.last() != Some(&(n - 1)) {
        picks.push(n - 1);
    }
    let outline = |i: usize| {
        let s = &traj.states[i];
        let mut c = geometry.corners(s[0], s[1], s[2]).to_vec();
        c.push(c[0]);
        c
    };
    for &i in &picks {
        chart
            .draw_series(std::iter::once(PathElement::new(
                outline(i),
                RGBColor(120, 120, 120).mix(0.6),
            )))
            .map_err(err)?;
    }
    let g = gears(traj);
    let mut bold: Vec<usize> = (1..g.len())
        .filter(|&i| {
            g[i] != 0
                && g[..i]
                    .iter()
                    .rev()
                    .find(|&&x| x != 0)
                    .is_some_and(|&p| p != g[i])
        })
        .collect();
    if n > 0 {
        bold.push(0);
        bold.push(n - 1);
    }
    for &i in &bold {
        chart
            .draw_series(std::iter::once(PathElement::new(
                outline(i),
                BLACK.stroke_width(2),
            )))
            .map_err(err)?;
    }
    // Forwards red, reverse blue.
    for i in 1..n {
        let color = match g[i] {
            1 => PALETTE[3],
            -1 => PALETTE[0],
            _ => continue,
        };
        let (a, b) = (&traj.states[i - 1], &traj.states[i]);
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(a[0], a[1]), (b[0], b[1])],
                color.stroke_width(2),
            )))
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// The gear of each sample of a car's trajectory `(x, y, theta, ..)`: the
/// sign of the displacement from the previous sample along the heading
/// (`1` forwards, `-1` reverse, `0` standing, and `0` at the first sample).
///
/// # Examples
///
/// ```
/// use lie_systems::{gears, Trajectory};
///
/// let t = Trajectory {
///     t: vec![0.0, 1.0, 2.0, 3.0],
///     states: vec![vec![0.0, 0.0, 0.0], vec![1.0, 0.0, 0.0], vec![1.0, 0.0, 0.0], vec![0.5, 0.0, 0.0]],
/// };
/// assert_eq!(gears(&t), vec![0, 1, 0, -1]);
/// ```
pub fn gears(traj: &Trajectory) -> Vec<i8> {
    let mut out = vec![0; traj.states.len()];
    for i in 1..traj.states.len() {
        let (a, b) = (&traj.states[i - 1], &traj.states[i]);
        let th = 0.5 * (a[2] + b[2]);
        let d = (b[0] - a[0]) * th.cos() + (b[1] - a[1]) * th.sin();
        out[i] = if d > 1e-12 {
            1
        } else if d < -1e-12 {
            -1
        } else {
            0
        };
    }
    out
}
