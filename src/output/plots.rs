//! SVG plots of frequency responses: model curves as lines, data as markers, on a logarithmic frequency
//! axis from 0.5 to 20 Hz, one panel per component (magnitude, phase) stacked in one figure.
//!
//! Text is written as SVG `<text>` elements in a generic `sans-serif` family that the viewer resolves:
//! plotters is built without its `ttf` feature, so nothing here reads font files and the plots render on
//! headless machines that have none (plotters only estimates text widths for the layout).

use std::path::Path;

use plotters::prelude::*;

use super::atomic::write_atomic;
use super::frf_csv::unwrapped_phase_deg;
use crate::analysis::linear::eigen::C64;
use crate::exposure::third_octave::BandLevel;
use crate::model::{InputId, QuantityId};
use crate::validation::checks::{CurveComparison, PostureResponse};
use crate::validation::datasets::{DataRange, MassScaled, ModelCurve};
use crate::validation::one_dof::fairley_griffin_normalised_am;
use crate::validation::targets::Targets;

/// The title of a frequency axis.
const FREQ_LABEL: &str = "frequency (Hz)";

/// The frequency range of every plot (Hz): the band of the whole-body vibration studies.
pub const FREQ_RANGE: (f64, f64) = (0.5, 20.0);

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line (a model).
    Line,
    /// A dashed line (a reference model, e.g. a published 1-DoF fit).
    Dashed,
    /// Markers without a line (measured or digitised data).
    Markers,
}

/// One named curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Frequencies (Hz).
    pub freqs: Vec<f64>,
    /// Values, one per frequency (NaN values are skipped).
    pub values: Vec<f64>,
    /// How it is drawn.
    pub style: Style,
    /// Its colour, an index into the palette; None: its position in the panel.
    pub colour: Option<usize>,
}

impl Series {
    /// A series from its parts.
    pub fn new(name: impl Into<String>, freqs: &[f64], values: Vec<f64>, style: Style) -> Series {
        Series {
            name: name.into(),
            freqs: freqs.to_vec(),
            values,
            style,
            colour: None,
        }
    }

    /// The same series in palette colour `k` (to pair it with another series).
    pub fn with_colour(self, k: usize) -> Series {
        Series {
            colour: Some(k),
            ..self
        }
    }
}

/// A shaded band between two curves (a range of the data), drawn under the series of its panel.
#[derive(Debug, Clone)]
pub struct Band {
    /// Legend text.
    pub name: String,
    /// Frequencies (Hz).
    pub freqs: Vec<f64>,
    /// Its lower and upper edges, one value of each per frequency.
    pub edges: DataRange,
}

/// One panel: a y axis and its curves.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Y-axis label with unit, e.g. `|AM| (kg)`.
    pub y_label: String,
    /// Curves, drawn in order (the legend lists them in this order).
    pub series: Vec<Series>,
    /// A shaded band under the curves (listed first in the legend), if any.
    pub band: Option<Band>,
    /// The top of the y axis at most (plotted units), so that one far larger curve cannot flatten the
    /// others: what lies above is cut off at the top of the plot.
    pub y_cap: Option<f64>,
    /// Start the y axis at zero (magnitudes) rather than at the smallest value.
    pub from_zero: bool,
    /// A logarithmic y axis (spectra spanning decades): values ≤ 0 are not drawn.
    pub log_y: bool,
}

/// A figure: a title and panels stacked vertically, sharing the frequency axis.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// The shared frequency axis.
    pub x_axis: FreqAxis,
}

/// A logarithmic frequency axis: its range and the labelled and unlabelled gridlines (Hz).
#[derive(Debug, Clone, PartialEq)]
pub struct FreqAxis {
    /// Range (Hz).
    pub range: (f64, f64),
    /// Labelled gridlines (Hz).
    pub ticks: Vec<f64>,
    /// Unlabelled gridlines (Hz).
    pub minor: Vec<f64>,
    /// The axis title (`frequency (Hz)`; `speed (m/s)` for a ride sweep).
    pub label: &'static str,
}

impl FreqAxis {
    /// 0.5–20 Hz, the band of the whole-body vibration studies.
    pub fn whole_body() -> FreqAxis {
        FreqAxis {
            range: FREQ_RANGE,
            ticks: FREQ_TICKS.to_vec(),
            minor: FREQ_MINOR.to_vec(),
            label: FREQ_LABEL,
        }
    }

    /// `lo`–`hi` Hz with gridlines at 1, 2 and 5 per decade (labelled) and the other integers (not).
    pub fn decades(lo: f64, hi: f64) -> FreqAxis {
        let (mut ticks, mut minor) = (Vec::new(), Vec::new());
        for d in lo.log10().floor() as i32..=hi.log10().ceil() as i32 {
            for m in 1..10 {
                let f = m as f64 * 10f64.powi(d);
                if (lo..=hi).contains(&f) {
                    if [1, 2, 5].contains(&m) {
                        ticks.push(f)
                    } else {
                        minor.push(f)
                    }
                }
            }
        }
        FreqAxis {
            range: (lo, hi),
            ticks,
            minor,
            label: FREQ_LABEL,
        }
    }

    fn contains(&self, f: f64) -> bool {
        (self.range.0..=self.range.1).contains(&f)
    }
}

/// Line colours in series order: a colour-blind-safe palette (Okabe & Ito), black first for reference.
const COLOURS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 0, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
];

/// The top of a dataset figure's magnitude axis at most, in multiples of the data's largest value.
const CURVE_Y_CAP: f64 = 2.5;

/// The fill of a data range: a light neutral grey, which every line colour of the palette stands out on.
const BAND_COLOUR: RGBColor = RGBColor(128, 128, 128);
const BAND_OPACITY: f64 = 0.25;

const WIDTH: u32 = 900;
const PANEL_HEIGHT: u32 = 380;

/// Tick labels without trailing zeros: "0.5", "1", "20", "-90", "0.25".
fn tick(v: &f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// Labelled frequencies of the log axis and the unlabelled gridlines between them (Hz).
const FREQ_TICKS: [f64; 6] = [0.5, 1.0, 2.0, 5.0, 10.0, 20.0];
const FREQ_MINOR: [f64; 11] = [0.6, 0.7, 0.8, 0.9, 1.5, 3.0, 4.0, 6.0, 7.0, 8.0, 9.0];

/// The value a series draws at: its log10 on a logarithmic axis (where values ≤ 0 are not drawn).
fn plotted(p: &Panel, v: f64) -> Option<f64> {
    if p.log_y {
        (v > 0.0 && v.is_finite()).then(|| v.log10())
    } else {
        v.is_finite().then_some(v)
    }
}

/// The points of `s` drawn in panel `p` on `axis`: inside its range, finite (and positive on a log axis).
fn points(p: &Panel, s: &Series, axis: &FreqAxis) -> Vec<(f64, f64)> {
    s.freqs
        .iter()
        .zip(&s.values)
        .filter(|(f, _)| axis.contains(**f))
        .filter_map(|(f, v)| Some((*f, plotted(p, *v)?)))
        .collect()
}

/// The outline of panel `p`'s band on `axis`: along the upper edge, then back along the lower one, over
/// the frequencies where both edges are drawn.
fn band_outline(p: &Panel, axis: &FreqAxis) -> Vec<(f64, f64)> {
    let Some(b) = &p.band else {
        return Vec::new();
    };
    let edges: Vec<(f64, f64, f64)> = b
        .freqs
        .iter()
        .zip(b.edges.lower.iter().zip(&b.edges.upper))
        .filter(|(f, _)| axis.contains(**f))
        .filter_map(|(f, (lo, hi))| Some((*f, plotted(p, *lo)?, plotted(p, *hi)?)))
        .collect();
    let upper = edges.iter().map(|&(f, _, hi)| (f, hi));
    let lower = edges.iter().rev().map(|&(f, lo, _)| (f, lo));
    upper.chain(lower).collect()
}

/// The y range of a panel over the visible frequencies: 5 % margins, and when the panel carries the
/// legend, a band on top for it so that it never hides a peak.
fn y_range(p: &Panel, axis: &FreqAxis, legend: bool) -> (f64, f64) {
    let visible = p
        .series
        .iter()
        .flat_map(|s| points(p, s, axis))
        .chain(band_outline(p, axis))
        .map(|(_, v)| v);
    let (lo, hi) = visible.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let hi = p.y_cap.filter(|c| *c > lo).map_or(hi, |c| hi.min(c));
    let span = (hi - lo).max(1e-9 * hi.abs().max(1.0));
    let lo = if p.from_zero && !p.log_y && lo >= 0.0 {
        0.0
    } else {
        lo - 0.05 * span
    };
    let hi = hi + 0.05 * span;
    // The legend box: about 24 px per entry plus its border, of the ~300 px plotting height.
    let entries = p.series.len() + usize::from(p.band.is_some());
    let band = if legend {
        (24.0 * entries as f64 + 24.0) / (PANEL_HEIGHT as f64 - 80.0)
    } else {
        0.0
    };
    (lo, lo + (hi - lo) / (1.0 - band.min(0.6)))
}

/// Tick labels of a logarithmic axis drawn as log10 values: the value itself, `3e-4`.
fn log_tick(v: &f64) -> String {
    format!("{:.0e}", 10f64.powf(*v))
}

/// plotters' errors are generic over the backend; this keeps their message (it is not itself an
/// `Error`, so every plotters error converts into it with `?`).
struct Plotters(String);

impl<E: std::error::Error> From<E> for Plotters {
    fn from(e: E) -> Self {
        Plotters(e.to_string())
    }
}

type PlotResult<T> = Result<T, Plotters>;

/// A figure plotters could not draw.
#[derive(Debug, Clone, thiserror::Error)]
#[error("cannot draw `{title}`: {message}")]
pub struct DrawError {
    /// The figure's title.
    pub title: String,
    /// plotters' message.
    pub message: String,
}

/// Renders `fig` to an SVG document.
pub fn render_svg(fig: &Figure) -> Result<String, DrawError> {
    let mut svg = String::new();
    let height = PANEL_HEIGHT * fig.panels.len().max(1) as u32 + 40;
    draw(fig, &mut svg, height).map_err(|e| DrawError {
        title: fig.title.clone(),
        message: e.0,
    })?;
    Ok(svg)
}

fn draw(fig: &Figure, svg: &mut String, height: u32) -> PlotResult<()> {
    let root = SVGBackend::with_string(svg, (WIDTH, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(&fig.title, ("sans-serif", 28))?;
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    for (k, (panel, area)) in fig.panels.iter().zip(&areas).enumerate() {
        let axis = &fig.x_axis;
        let (y0, y1) = y_range(panel, axis, k == 0);
        let y_tick: &dyn Fn(&f64) -> String = if panel.log_y { &log_tick } else { &tick };
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(
                (axis.range.0..axis.range.1)
                    .log_scale()
                    .with_key_points(axis.ticks.clone())
                    .with_light_points(axis.minor.clone()),
                y0..y1,
            )?;
        chart
            .configure_mesh()
            .x_desc(axis.label)
            .y_desc(panel.y_label.as_str())
            .x_label_formatter(&tick)
            .y_label_formatter(y_tick)
            .label_style(("sans-serif", 18))
            .axis_desc_style(("sans-serif", 20))
            .y_max_light_lines(1)
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(200, 200, 200))
            .draw()?;
        if let Some(b) = &panel.band {
            let fill = BAND_COLOUR.mix(BAND_OPACITY).filled();
            let drawn = chart.draw_series(std::iter::once(Polygon::new(
                band_outline(panel, axis),
                fill,
            )))?;
            if k == 0 {
                drawn
                    .label(b.name.as_str())
                    .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 24, y + 6)], fill));
            }
        }
        for (i, s) in panel.series.iter().enumerate() {
            let colour = COLOURS[s.colour.unwrap_or(i) % COLOURS.len()];
            let pts = points(panel, s, axis);
            let style = colour.stroke_width(2);
            let drawn = match s.style {
                Style::Line => chart.draw_series(LineSeries::new(pts, style))?,
                Style::Dashed => chart.draw_series(DashedLineSeries::new(pts, 8, 5, style))?,
                Style::Markers => chart.draw_series(
                    pts.into_iter()
                        .map(move |p| Circle::new(p, 4, colour.stroke_width(2))),
                )?,
            };
            let legend_line = move |(x, y): (i32, i32)| {
                PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
            };
            let legend_dashes = move |(x, y): (i32, i32)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (9, 0)], colour.stroke_width(2))
                    + PathElement::new(vec![(15, 0), (24, 0)], colour.stroke_width(2))
            };
            let legend_dot =
                move |(x, y): (i32, i32)| Circle::new((x + 12, y), 4, colour.stroke_width(2));
            // One legend, in the top panel: every panel shows the same series.
            if k == 0 {
                match s.style {
                    Style::Markers => drawn.label(s.name.as_str()).legend(legend_dot),
                    Style::Dashed => drawn.label(s.name.as_str()).legend(legend_dashes),
                    Style::Line => drawn.label(s.name.as_str()).legend(legend_line),
                };
            }
        }
        if k == 0 && (!panel.series.is_empty() || panel.band.is_some()) {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font(("sans-serif", 18))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}

/// The one-third-octave spectra of several signals (`seatdyn exposure --plot`): band r.m.s. against band
/// centre frequency, both on logarithmic axes, over the bands analysed.
pub fn third_octave_figure(names: &[String], spectra: &[Vec<BandLevel>]) -> Figure {
    let bands = spectra.iter().flatten();
    let lo = bands
        .clone()
        .map(|l| l.lower_hz)
        .fold(f64::INFINITY, f64::min);
    let hi = bands.map(|l| l.upper_hz).fold(0.0, f64::max);
    let (lo, hi) = if lo < hi { (lo, hi) } else { (0.1, 400.0) };
    let series = names
        .iter()
        .zip(spectra)
        .map(|(n, sp)| {
            let f: Vec<f64> = sp.iter().map(|l| l.centre_hz).collect();
            let v: Vec<f64> = sp.iter().map(|l| l.rms).collect();
            Series::new(n.as_str(), &f, v, Style::Line)
        })
        .collect();
    Figure {
        title: "one-third-octave band r.m.s. (unweighted)".into(),
        panels: vec![Panel {
            y_label: "band r.m.s. (m/s²)".into(),
            series,
            from_zero: false,
            log_y: true,
            band: None,
            y_cap: None,
        }],
        x_axis: FreqAxis::decades(lo, hi),
    }
}

/// Renders `fig` and writes it to `path` atomically.
pub fn write_svg(path: &Path, fig: &Figure) -> std::io::Result<()> {
    let svg = render_svg(fig).map_err(std::io::Error::other)?;
    write_atomic(path, |w| w.write_all(svg.as_bytes()))
}

/// Magnitude and phase panels of complex curves (`(name, freqs, values, style)`).
fn bode(y_label: &str, curves: &[(String, &[f64], Vec<C64>, Style)]) -> Vec<Panel> {
    let series = |f: &dyn Fn(&[C64]) -> Vec<f64>| {
        curves
            .iter()
            .map(|(n, fr, v, st)| Series::new(n.clone(), fr, f(v), *st))
            .collect()
    };
    vec![
        Panel {
            log_y: false,
            y_label: y_label.into(),
            series: series(&|v| v.iter().map(|z| z.norm()).collect()),
            from_zero: true,
            band: None,
            y_cap: None,
        },
        Panel {
            log_y: false,
            y_label: "phase (deg)".into(),
            series: series(&|v| unwrapped_phase_deg(v)),
            from_zero: false,
            band: None,
            y_cap: None,
        },
    ]
}

/// The model plots of one posture, with file stems: `<posture>-am_seat_pan_z` (apparent mass, magnitude and
/// phase), `<posture>-am_normalised` (normalised by its 0.5 Hz value, over the Fairley & Griffin 1-DoF
/// curve) and `<posture>-t_head_z` (seat-to-head transmissibility). A plot whose quantity the posture
/// lacks is left out.
pub fn posture_figures(resp: &PostureResponse) -> Vec<(String, Figure)> {
    let f = &resp.frequencies_hz;
    let p = &resp.name;
    let model = format!("model ({p})");
    let mut out = Vec::new();
    if let Some(am) = resp.get(&InputId::SEAT_Z, &QuantityId::AM_SEAT_PAN_Z) {
        let mut panels = bode(
            "|AM_seat_pan_z| (kg)",
            &[(model.clone(), f, am.to_vec(), Style::Line)],
        );
        mark_peak_and_band(&mut panels[0], f, am, "kg", "am_principal_resonance");
        if let Some(kg) = resp.static_seat_pan_kg {
            panels[0].series.push(Series::new(
                format!("static seat-pan load / g = {kg:.1} kg"),
                &[FREQ_RANGE.0, FREQ_RANGE.1],
                vec![kg, kg],
                Style::Dashed,
            ));
        }
        out.push((
            format!("{p}-am_seat_pan_z"),
            Figure {
                x_axis: FreqAxis::whole_body(),
                title: format!("{p}: apparent mass at the seat pan, vertical"),
                panels,
            },
        ));
        // The shipped targets always hold the 1-DoF entry (a unit test parses them).
        if let Ok(target) = Targets::shipped().one_dof() {
            let norm: Vec<C64> = am.iter().map(|z| z / am[0]).collect();
            let fg: Vec<C64> = f
                .iter()
                .map(|&x| fairley_griffin_normalised_am(&target, x))
                .collect();
            let fg_name = format!(
                "Fairley & Griffin (1989) 1-DoF, f0 = {} Hz, zeta = {}, m0 = 0",
                target.f0_hz, target.zeta
            );
            out.push((
                format!("{p}-am_normalised"),
                Figure {
                    x_axis: FreqAxis::whole_body(),
                    title: format!("{p}: apparent mass normalised at {:.1} Hz", f[0]),
                    panels: bode(
                        "|AM| / |AM(0.5 Hz)| (-)",
                        &[
                            (model.clone(), f, norm, Style::Line),
                            (fg_name, f, fg, Style::Dashed),
                        ],
                    ),
                },
            ));
        }
    }
    if let Some(t) = resp.get(&InputId::SEAT_Z, &QuantityId::T_HEAD_Z) {
        let mut panels = bode("|T_head_z| (-)", &[(model, f, t.to_vec(), Style::Line)]);
        mark_peak_and_band(&mut panels[0], f, t, "", "stht_principal_resonance");
        out.push((
            format!("{p}-t_head_z"),
            Figure {
                x_axis: FreqAxis::whole_body(),
                title: format!("{p}: seat-to-head transmissibility, vertical"),
                panels,
            },
        ));
    }
    out
}

/// Adds the largest magnitude as a marker and the target band of resonance check `id` (targets.yaml) as a
/// dashed bracket to a magnitude panel, so a reader sees why a check passed or failed.
fn mark_peak_and_band(panel: &mut Panel, f: &[f64], h: &[C64], unit: &str, id: &str) {
    let mag: Vec<f64> = h.iter().map(|z| z.norm()).collect();
    let Some((i, m)) = mag
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return;
    };
    let top = 1.02 * m;
    if let Ok([lo, hi]) = Targets::shipped().band_hz(id) {
        panel.series.push(Series::new(
            format!("target band of the resonance checks, {lo}-{hi} Hz"),
            &[lo, lo, hi, hi],
            vec![0.0, top, top, 0.0],
            Style::Dashed,
        ));
    }
    panel.series.push(Series::new(
        format!("largest value: {m:.3} {unit} at {:.2} Hz", f[i]).replace("  ", " "),
        &[f[i]],
        vec![m],
        Style::Markers,
    ));
}

/// One dataset's figure: the model curve of every posture compared with it (lines; dashed in the same
/// colour, the model scaled to the subjects' body mass where the dataset states it) over the data
/// (markers) and the data's range (a shaded band), magnitude, and phase too when the data have it. The
/// comparisons are those of one dataset; None when no model curve was computed.
pub fn curve_figure(comparisons: &[&CurveComparison]) -> Option<Figure> {
    let d = &comparisons.first()?.dataset;
    let models: Vec<(&str, &ModelCurve, Option<&MassScaled>)> = comparisons
        .iter()
        .filter_map(|c| {
            Some((
                c.check.posture.as_str(),
                c.model.as_ref()?,
                c.scaled.as_ref(),
            ))
        })
        .collect();
    if models.is_empty() {
        return None;
    }
    let data = format!("data: {}", d.stem());
    let u = d.quantity.unit(d.normalised);
    let y = format!(
        "|{}|{} ({u})",
        d.quantity,
        if d.normalised { " normalised" } else { "" },
    );
    // The axis reaches 2.5 times the data's largest value at most: a model far above the data (a
    // resonance without damping) is cut off at the top, its legend saying how high it goes.
    let data_max = d
        .magnitude
        .iter()
        .chain(d.range.iter().flat_map(|r| &r.upper))
        .fold(0.0, |a: f64, &v| a.max(v));
    let cap = CURVE_Y_CAP * data_max;
    let mut magnitude = Vec::new();
    let mut phase = Vec::new();
    for (k, (posture, m, scaled)) in models.iter().enumerate() {
        let (mag, ph) = model_series(k, posture, m, *scaled, cap, u);
        magnitude.extend(mag);
        phase.push(ph);
    }
    let data_colour = models.len();
    magnitude.push(
        Series::new(&data, &d.freqs, d.magnitude.clone(), Style::Markers).with_colour(data_colour),
    );
    let band = d.range.as_ref().map(|r| Band {
        name: format!("range of the data, lower to upper ({u})"),
        freqs: d.freqs.clone(),
        edges: r.clone(),
    });
    let mut panels = vec![Panel {
        log_y: false,
        y_label: y,
        series: magnitude,
        from_zero: true,
        band,
        y_cap: Some(cap),
    }];
    if let Some(ph) = &d.phase_deg {
        phase.push(
            Series::new(&data, &d.freqs, ph.clone(), Style::Markers).with_colour(data_colour),
        );
        panels.push(Panel {
            log_y: false,
            y_label: "phase (deg)".into(),
            series: phase,
            from_zero: false,
            band: None,
            y_cap: None,
        });
    }
    let what = format!(
        "{}{}",
        d.quantity,
        if d.normalised { " normalised" } else { "" }
    );
    Some(Figure {
        x_axis: FreqAxis::whole_body(),
        // The file stem is in the legend: a title with it too would not fit the width.
        title: match &models[..] {
            [(posture, ..)] => format!("{what}, posture {posture}"),
            _ => format!("{what}, {} postures", models.len()),
        },
        panels,
    })
}

/// One model's magnitude series (with its mass-scaled twin, dashed) and phase series, in colour `k`.
/// A model whose magnitude tops `cap` says in its legend how high it goes.
fn model_series(
    k: usize,
    posture: &str,
    m: &ModelCurve,
    scaled: Option<&MassScaled>,
    cap: f64,
    u: &str,
) -> (Vec<Series>, Series) {
    let mag: Vec<f64> = m.values.iter().map(|z| z.norm()).collect();
    let top = m
        .frequencies_hz
        .iter()
        .zip(&mag)
        .filter(|(f, _)| (FREQ_RANGE.0..=FREQ_RANGE.1).contains(*f))
        .fold(0.0, |a: f64, (_, &v)| a.max(v));
    let name = if top > cap {
        let digits = if top >= 100.0 {
            0
        } else if top >= 10.0 {
            1
        } else {
            2
        };
        format!("model ({posture}), up to {top:.digits$} {u}: above the axis")
    } else {
        format!("model ({posture})")
    };
    let scaled_series = scaled.map(|s| {
        Series::new(
            format!(
                "model ({posture}) x {:.1}/{:.1} kg (subjects'/model's mass)",
                s.body_mass_kg, s.model_mass_kg
            ),
            &m.frequencies_hz,
            mag.iter().map(|v| v * s.factor).collect(),
            Style::Dashed,
        )
        .with_colour(k)
    });
    let mut magnitude =
        vec![Series::new(&name, &m.frequencies_hz, mag, Style::Line).with_colour(k)];
    magnitude.extend(scaled_series);
    let ph = unwrapped_phase_deg(&m.values);
    let name = format!("model ({posture})");
    let phase = Series::new(&name, &m.frequencies_hz, ph, Style::Line).with_colour(k);
    (magnitude, phase)
}

/// The posture comparison (`seatdyn compare --plot`): |AM_seat_pan_z| over |T_head_z| of every posture.
/// Colours cycle through the palette; from the seventh posture on, the lines are dashed so that no two
/// postures look alike.
pub fn compare_figure(curves: &[crate::validation::compare::Curves]) -> Figure {
    let series = |get: fn(&crate::validation::compare::Curves) -> &[f64]| {
        curves
            .iter()
            .enumerate()
            .filter(|(_, c)| !get(c).is_empty())
            .map(|(i, c)| {
                let style = if i < COLOURS.len() {
                    Style::Line
                } else {
                    Style::Dashed
                };
                Series::new(c.name.clone(), &c.frequencies_hz, get(c).to_vec(), style)
            })
            .collect()
    };
    Figure {
        x_axis: FreqAxis::whole_body(),
        title: "Posture comparison, vertical seat vibration (seat:z)".into(),
        panels: vec![
            Panel {
                log_y: false,
                y_label: "|AM_seat_pan_z| (kg)".into(),
                series: series(|c| &c.am),
                from_zero: true,
                band: None,
                y_cap: None,
            },
            Panel {
                log_y: false,
                y_label: "|T_head_z| (-)".into(),
                series: series(|c| &c.stht),
                from_zero: true,
                band: None,
                y_cap: None,
            },
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_renders_text_without_fonts() {
        let f = [0.5, 1.0, 5.0, 20.0];
        let fig = Figure {
            x_axis: FreqAxis::whole_body(),
            title: "T & AM".into(),
            panels: vec![Panel {
                log_y: false,
                y_label: "|T| (-)".into(),
                series: vec![
                    Series::new("model", &f, vec![1.0, 1.1, 2.0, 0.3], Style::Line),
                    Series::new("data", &f, vec![1.0, 1.0, 1.9, 0.4], Style::Markers),
                ],
                from_zero: true,
                band: Some(Band {
                    name: "range".into(),
                    freqs: f.to_vec(),
                    edges: DataRange {
                        lower: vec![0.9, 0.9, 1.7, 0.2],
                        upper: vec![1.1, 1.2, 2.1, 0.5],
                    },
                }),
                y_cap: None,
            }],
        };
        let svg = render_svg(&fig).unwrap();
        // plotters writes each label as `<text ...>\nlabel\n</text>`.
        for label in [
            "model",
            "data",
            "range",
            "T &amp; AM",
            "frequency (Hz)",
            "|T| (-)",
            "0.5",
            "20",
        ] {
            assert!(svg.contains(&format!(">\n{label}\n</text>")), "{label}");
        }
    }
}
