//! `--plot FILE.svg`: each arm's mean learning curve over seeds with a shaded band, for a
//! slide. Drawn with plotters' SVG backend, which writes text as SVG `<text>` for the
//! viewer to set, so no font stack is built in; PNG would need one (and an image encoder),
//! so it is refused with a way to convert instead.
//!
//! Arms differ by colour (the Okabe–Ito palette, safe for colour-blind readers) and also by
//! line pattern and marker shape, so the legend reads in grey print too.

use super::table;
use crate::error::Failure;
use crate::train::compare::Plan;
use crate::train::compare::summary::{Band, Curves, Summary};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// Which band is shaded around each mean.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BandKind {
    /// The inter-quartile range: the middle half of the seeds.
    Iqr,
    /// Min to max: every seed.
    Range,
}

impl BandKind {
    pub fn parse(text: &str) -> Result<Self, Failure> {
        match text.trim().to_ascii_lowercase().as_str() {
            "iqr" => Ok(Self::Iqr),
            "range" | "minmax" | "min-max" => Ok(Self::Range),
            _ => Err(Failure::bad(format!(
                "--band must be iqr (inter-quartile range) or range (min to max), got `{text}`"
            ))),
        }
    }

    fn words(self) -> &'static str {
        match self {
            Self::Iqr => "inter-quartile range over seeds",
            Self::Range => "min to max over seeds",
        }
    }

    fn edges(self, band: &Band) -> (&[f64], &[f64]) {
        match self {
            Self::Iqr => (&band.q1, &band.q3),
            Self::Range => (&band.min, &band.max),
        }
    }
}

/// `--plot` must name an `.svg` file.
pub fn check_path(path: &Path) -> Result<(), Failure> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("svg") => Ok(()),
        Some("png") => Err(Failure::bad(format!(
            "--plot `{}`: PNG is not built in (it would need a font stack); write an .svg and convert it, e.g. `rsvg-convert -o plot.png plot.svg`",
            path.display()
        ))),
        _ => Err(Failure::bad(format!(
            "--plot `{}`: the file must end in .svg",
            path.display()
        ))),
    }
}

/// Okabe & Ito's colour-blind-safe palette (black last).
const COLOURS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(213, 94, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

/// Dash and gap lengths in pixels; a zero gap is a solid line.
const PATTERNS: [(i32, i32); 4] = [(1, 0), (10, 5), (3, 4), (16, 4)];

/// Marker outlines around (0, 0), in pixels: circle (an octagon), triangle, square, diamond.
fn marker(i: usize) -> Vec<(i32, i32)> {
    match i % 4 {
        0 => vec![
            (2, -5),
            (5, -2),
            (5, 2),
            (2, 5),
            (-2, 5),
            (-5, 2),
            (-5, -2),
            (-2, -5),
        ],
        1 => vec![(0, -6), (6, 4), (-6, 4)],
        2 => vec![(-4, -4), (4, -4), (4, 4), (-4, 4)],
        _ => vec![(0, -6), (6, 0), (0, 6), (-6, 0)],
    }
}

/// How many markers each curve carries.
const MARKERS: usize = 8;

fn draw_err(e: impl std::fmt::Display) -> Failure {
    Failure::Failed(format!("could not draw the plot: {e}"))
}

/// The figure as SVG text.
pub fn svg(plan: &Plan, summary: &Summary, band: BandKind) -> Result<String, Failure> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (960, 600)).into_drawing_area();
        draw(&root, plan, summary, band)?;
        root.present().map_err(draw_err)?;
    }
    Ok(text)
}

/// The chart's coordinates: training episode against return.
type Chart<'a> = ChartContext<'a, SVGBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn draw(
    root: &DrawingArea<SVGBackend, Shift>,
    plan: &Plan,
    summary: &Summary,
    band: BandKind,
) -> Result<(), Failure> {
    root.fill(&WHITE).map_err(draw_err)?;
    let threshold = crate::rl::envs::make(&plan.env, &plan.env_args)
        .ok()
        .and_then(|e| e.reward_threshold());
    let Some(curves) = &summary.curves else {
        return Err(Failure::bad(
            "nothing to plot: no run finished a training episode; give a budget of at least one episode",
        ));
    };
    let xs: Vec<f64> = curves.x.iter().map(|&x| x as f64).collect();
    let (low, high) = y_span(curves, band, threshold)?;
    let pad = if high > low { (high - low) * 0.05 } else { 1.0 };
    let x_max = xs.last().copied().unwrap_or(1.0).max(1.0);
    let title = format!("{} · {} per arm", table::title(plan), table::seeds(plan));
    let (body, foot) = root.split_vertically(555);
    let mut chart = ChartBuilder::on(&body)
        .caption(title, ("sans-serif", 24))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..x_max, (low - pad)..(high + pad))
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("training episode")
        .y_desc(format!(
            "training return (mean of the last {} episodes)",
            curves.window
        ))
        .light_line_style(WHITE.mix(0.0))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| {
            if high - low >= 20.0 {
                format!("{y:.0}")
            } else {
                format!("{y:.2}")
            }
        })
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(draw_err)?;
    for (i, (arm, label)) in curves
        .arms
        .iter()
        .zip(plan.arms.iter().map(|a| &a.label))
        .enumerate()
    {
        draw_arm(&mut chart, i, plan.arms.len(), &xs, arm, label, band)?;
    }
    if let Some(t) = threshold {
        let grey = RGBColor(110, 110, 110);
        chart
            .draw_series(DashedLineSeries::new(
                vec![(0.0, t), (x_max, t)],
                4,
                4,
                grey.stroke_width(1),
            ))
            .map_err(draw_err)?
            .label(format!("threshold {t}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], grey.stroke_width(1)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .legend_area_size(36)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(draw_err)?;
    draw_notes(&foot, curves, band)
}

/// The lowest and highest value the figure shows: every band and mean, and the threshold.
fn y_span(curves: &Curves, band: BandKind, threshold: Option<f64>) -> Result<(f64, f64), Failure> {
    let mut low = threshold.unwrap_or(f64::INFINITY);
    let mut high = threshold.unwrap_or(f64::NEG_INFINITY);
    for arm in &curves.arms {
        let (lo, hi) = band.edges(arm);
        low = lo.iter().chain(&arm.mean).copied().fold(low, f64::min);
        high = hi.iter().chain(&arm.mean).copied().fold(high, f64::max);
    }
    if !(low.is_finite() && high.is_finite()) {
        return Err(Failure::Failed(
            "nothing to plot: the curves are empty".to_string(),
        ));
    }
    Ok((low, high))
}

/// Arm `i` of `arms`: its shaded band, its mean line in its pattern, its legend entry and
/// its markers (offset from the other arms' so that they do not cover each other).
fn draw_arm(
    chart: &mut Chart<'_>,
    i: usize,
    arms: usize,
    xs: &[f64],
    arm: &Band,
    label: &str,
    band: BandKind,
) -> Result<(), Failure> {
    let colour = COLOURS[i % COLOURS.len()];
    let (lo, hi) = band.edges(arm);
    let outline: Vec<(f64, f64)> = xs
        .iter()
        .zip(hi)
        .map(|(x, y)| (*x, *y))
        .chain(xs.iter().zip(lo).rev().map(|(x, y)| (*x, *y)))
        .collect();
    chart
        .draw_series(std::iter::once(Polygon::new(outline, colour.mix(0.18).filled())))
        .map_err(draw_err)?;
    let mean: Vec<(f64, f64)> = xs.iter().zip(&arm.mean).map(|(x, y)| (*x, *y)).collect();
    let style = colour.stroke_width(2);
    let (dash, gap) = PATTERNS[i % PATTERNS.len()];
    let series = if gap == 0 {
        chart.draw_series(LineSeries::new(mean.clone(), style))
    } else {
        chart.draw_series(DashedLineSeries::new(mean.clone(), dash, gap, style))
    }
    .map_err(draw_err)?;
    let shape = marker(i);
    let legend_shape = shape.clone();
    series.label(label).legend(move |(x, y)| {
        // The line's own pattern over 24 pixels (its first three dashes), with its
        // marker in the middle.
        let period = if gap == 0 { 8 } else { dash + gap };
        let piece = |k: i32| {
            let from = (-12 + k * period).min(12);
            let to = if gap == 0 { from + period } else { from + dash };
            PathElement::new(vec![(from, 0), (to.min(12), 0)], style)
        };
        EmptyElement::at((x + 12, y))
            + Polygon::new(legend_shape.clone(), colour.filled())
            + piece(0)
            + piece(1)
            + piece(2)
    });
    let step = (mean.len() / MARKERS).max(1);
    chart
        .draw_series(
            mean.iter()
                .skip(step / 2 + i * step / (2 * arms.max(1)))
                .step_by(step)
                .map(|&p| EmptyElement::at(p) + Polygon::new(shape.clone(), colour.filled())),
        )
        .map_err(draw_err)?;
    Ok(())
}

/// The notes under the chart: what the lines and the band are, and how early stops count.
fn draw_notes(foot: &DrawingArea<SVGBackend, Shift>, curves: &Curves, band: BandKind) -> Result<(), Failure> {
    let mut notes = vec![format!(
        "Lines: mean over seeds (the same seeds in every arm); shaded: {}.",
        band.words()
    )];
    if curves.carried {
        notes.push(
            "A run that ended early (stopped solved) counts with its final greedy evaluation from its end on."
                .to_string(),
        );
    }
    for (i, note) in notes.into_iter().enumerate() {
        foot.draw(&Text::new(note, (16, 2 + 18 * i as i32), ("sans-serif", 16)))
            .map_err(draw_err)?;
    }
    Ok(())
}
