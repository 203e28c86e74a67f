//! The validation report (`seatdyn validate --report DIR`): `results.csv/json` (one row per check),
//! `curves.csv/json` (one row per dataset and posture compared, with its metrics), `index.md` (the
//! tables, with the SVG plots of `plots/`), `index.html` (self-contained: what failed and why first, the
//! plots inline). Every file is written atomically.

use crate::model::{InputId, QuantityId};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use super::atomic::write_atomic;
use super::html::{anchor, escape, link, Cell, Mark, Page};
use super::plots::{curve_figure, posture_figures, render_svg, Figure};
use super::table::CsvOut;
use crate::validation::checks::{
    all_passed, status, CheckResult, CurveComparison, FitUse, PostureResponse,
};
use crate::validation::datasets::{CurveMetrics, MassScaled};

/// A report file that cannot be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct ReportError {
    /// The file (or folder).
    pub path: PathBuf,
    /// Why.
    pub source: io::Error,
}

/// One row of `curves.csv` / `curves.json`: a dataset and the posture it was compared with (or, when
/// none of its postures was loaded, the postures it names, `compared: false`).
#[derive(serde::Serialize)]
struct CurveRow<'a> {
    id: &'a str,
    posture: &'a str,
    quantity: &'a QuantityId,
    input: &'a InputId,
    normalised: bool,
    magnitude_ms2_rms: Option<f64>,
    body_mass_kg: Option<f64>,
    compared: bool,
    /// Whether the dataset was used to fit the posture (None when not compared).
    fitted: Option<bool>,
    fit_use: Option<FitUse>,
    source: &'a str,
    conditions: Option<&'a str>,
    digitised_by: Option<&'a str>,
    confidence: Option<&'a str>,
    file: String,
    status: &'static str,
    note: &'a str,
    plot: Option<String>,
    metrics: Option<&'a CurveMetrics>,
    /// The comparison with the model scaled to the subjects' body mass, beside `metrics`.
    scaled: Option<&'a MassScaled>,
}

/// Writes the whole report into `dir` (created with `plots/` when missing).
pub fn write_report(
    dir: &Path,
    results: &[CheckResult],
    responses: &[PostureResponse],
    curves: &[CurveComparison],
) -> Result<(), ReportError> {
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(|source| ReportError {
        path: plots.clone(),
        source,
    })?;
    let mut posture_plots: Vec<(String, Vec<Plotted>)> = Vec::new();
    for r in responses {
        let files = posture_figures(r)
            .iter()
            .map(|(stem, fig)| plot(dir, stem, fig))
            .collect::<Result<Vec<_>, _>>()?;
        posture_plots.push((r.name.clone(), files));
    }
    let mut curve_plots: Vec<(String, Plotted)> = Vec::new();
    // One figure per dataset, with every posture compared with it (its comparisons are consecutive).
    let mut rows = Vec::new();
    for group in curves.chunk_by(|a, b| a.dataset.path == b.dataset.path) {
        let group: Vec<&CurveComparison> = group.iter().collect();
        let file = match curve_figure(&group) {
            Some(fig) => {
                let p = plot(dir, &format!("curve-{}", group[0].dataset.stem()), &fig)?;
                curve_plots.push((group[0].check.id.clone(), p.clone()));
                Some(p.file)
            }
            None => None,
        };
        rows.extend(group.iter().map(|c| curve_row(c, file.clone())));
    }
    let file = |name: &str, f: &dyn Fn(&mut dyn Write) -> io::Result<()>| {
        let path = dir.join(name);
        write_atomic(&path, f).map_err(|source| ReportError { path, source })
    };
    file("results.csv", &|w| write_results_csv(w, results))?;
    file("results.json", &|w| json(w, &results))?;
    file("curves.csv", &|w| write_curves_csv(w, &rows))?;
    file("curves.json", &|w| json(w, &rows))?;
    let md_plots: Vec<(String, Vec<String>)> = posture_plots
        .iter()
        .map(|(n, ps)| (n.clone(), ps.iter().map(|p| p.file.clone()).collect()))
        .collect();
    file("index.md", &|w| write_index(w, results, &rows, &md_plots))?;
    file("index.html", &|w| {
        write_index_html(w, results, &rows, &posture_plots, &curve_plots)
    })
}

/// The rows of `results.json`, as a JSON value (the Python bindings' `validate`).
pub fn results_json(results: &[CheckResult]) -> serde_json::Value {
    serde_json::to_value(results).unwrap_or(serde_json::Value::Null)
}

/// The rows of `curves.json` without plots (`plot` null: no report is written), as a JSON value.
pub fn curves_json(curves: &[CurveComparison]) -> serde_json::Value {
    let rows: Vec<CurveRow> = curves.iter().map(|c| curve_row(c, None)).collect();
    serde_json::to_value(rows).unwrap_or(serde_json::Value::Null)
}

/// Writes `fig` as `plots/<stem>.svg` under `dir`; returns the path relative to `dir` and the SVG text.
fn plot(dir: &Path, stem: &str, fig: &Figure) -> Result<Plotted, ReportError> {
    let file = format!("plots/{}.svg", file_safe(stem));
    let path = dir.join(&file);
    let svg = render_svg(fig).map_err(|e| ReportError {
        path: path.clone(),
        source: io::Error::other(e),
    })?;
    write_atomic(&path, |w| w.write_all(svg.as_bytes()))
        .map_err(|source| ReportError { path, source })?;
    Ok(Plotted { file, svg })
}

/// `name` with every character other than letters, digits, `.`, `-`, `_` replaced, for file names.
fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn curve_row(c: &CurveComparison, plot: Option<String>) -> CurveRow<'_> {
    let d = &c.dataset;
    CurveRow {
        id: &c.check.id,
        posture: &c.check.posture,
        quantity: &d.quantity,
        input: &d.input,
        normalised: d.normalised,
        magnitude_ms2_rms: d.magnitude_ms2_rms,
        body_mass_kg: d.body_mass_kg,
        compared: c.compared(),
        fitted: c.fit_use.map(FitUse::fitted),
        fit_use: c.fit_use,
        source: &d.source,
        conditions: d.conditions.as_deref(),
        digitised_by: d.digitised_by.as_deref(),
        confidence: d.confidence.as_deref(),
        file: d.path.display().to_string(),
        status: status(&c.check),
        note: &c.check.note,
        plot,
        metrics: c.metrics.as_ref(),
        scaled: c.scaled.as_ref(),
    }
}

fn json(w: &mut dyn Write, value: &impl serde::Serialize) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *w, value)?;
    writeln!(w)
}

fn write_results_csv(w: &mut dyn Write, results: &[CheckResult]) -> io::Result<()> {
    let header = [
        "id",
        "posture",
        "quantity",
        "measured",
        "target",
        "applicable",
        "passed",
        "note",
    ];
    let mut out = CsvOut::new(w, &header)?;
    for r in results {
        out.row(&[
            &r.id,
            &r.posture,
            &r.quantity,
            &r.measured,
            &r.target,
            &r.applicable,
            &r.passed,
            &r.note,
        ])?;
    }
    out.finish()
}

/// The header of curves.csv.
const CURVES_HEADER: &str = "id,posture,quantity,input,normalised,magnitude_ms2_rms,body_mass_kg,status,fitted,points,excluded,\
     rms_error,relative_rms_error,goodness_of_fit,data_peak_hz,data_peak_magnitude,model_peak_hz,\
     model_peak_magnitude,peak_frequency_error_hz,peak_magnitude_error,phase_rms_error_deg,\
     within_range_fraction,model_mass_kg,mass_scale,rms_error_scaled,relative_rms_error_scaled,\
     goodness_of_fit_scaled,peak_magnitude_error_scaled,within_range_fraction_scaled,source,file";

fn write_curves_csv(w: &mut dyn Write, rows: &[CurveRow]) -> io::Result<()> {
    let header: Vec<&str> = CURVES_HEADER.split(',').collect();
    let mut out = CsvOut::new(w, &header)?;
    for r in rows {
        out.record(curve_record(r))?;
    }
    out.finish()
}

/// The cells of one curves.csv row (empty where a metric does not apply).
fn curve_record(r: &CurveRow) -> Vec<String> {
    let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
    let mut cells = vec![
        r.id.to_string(),
        r.posture.to_string(),
        r.quantity.to_string(),
        r.input.to_string(),
        r.normalised.to_string(),
        opt(r.magnitude_ms2_rms),
        opt(r.body_mass_kg),
        r.status.to_string(),
        r.fitted.map(|f| f.to_string()).unwrap_or_default(),
    ];
    let text = |values: &[f64]| values.iter().map(f64::to_string).collect::<Vec<_>>();
    match r.metrics {
        Some(m) => {
            cells.extend([m.points.to_string(), m.excluded.to_string()]);
            cells.extend(text(&[
                m.rms_error,
                m.relative_rms_error,
                m.goodness_of_fit,
                m.data_peak_hz,
                m.data_peak_magnitude,
                m.model_peak_hz,
                m.model_peak_magnitude,
                m.peak_frequency_error_hz,
                m.peak_magnitude_error,
            ]));
            cells.extend([opt(m.phase_rms_error_deg), opt(m.within_range_fraction)]);
        }
        None => cells.extend(std::iter::repeat_n(String::new(), 13)),
    }
    match r.scaled {
        Some(s) => {
            cells.extend(text(&[
                s.model_mass_kg,
                s.factor,
                s.metrics.rms_error,
                s.metrics.relative_rms_error,
                s.metrics.goodness_of_fit,
                s.metrics.peak_magnitude_error,
            ]));
            cells.push(opt(s.metrics.within_range_fraction));
        }
        None => cells.extend(std::iter::repeat_n(String::new(), 7)),
    }
    cells.extend([r.source.to_string(), r.file.to_string()]);
    cells
}

/// A markdown table cell.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn write_index(
    w: &mut dyn Write,
    results: &[CheckResult],
    rows: &[CurveRow],
    posture_plots: &[(String, Vec<String>)],
) -> io::Result<()> {
    writeln!(w, "# seatdyn validate\n")?;
    writeln!(
        w,
        "Every applicable check passed: **{}**. Details: [results.csv](results.csv), \
         [results.json](results.json), [curves.csv](curves.csv), [curves.json](curves.json); the \
         checks, dataset formats and metrics are described in docs/validation.md.\n",
        if all_passed(results) { "yes" } else { "no" }
    )?;
    write_check_table(w, results)?;
    if !rows.is_empty() {
        write_curve_table(w, rows)?;
        let alone: Vec<&str> = posture_plots
            .iter()
            .map(|(name, _)| name.as_str())
            .filter(|name| !rows.iter().any(|r| r.compared && r.posture == *name))
            .collect();
        if !alone.is_empty() {
            writeln!(
                w,
                "\nPostures no dataset pairs with (no curve comparison): {}.",
                alone.join(", ")
            )?;
        }
    }
    writeln!(w, "\n## Model plots\n")?;
    for (name, files) in posture_plots {
        writeln!(w, "### {name}\n")?;
        if files.is_empty() {
            writeln!(
                w,
                "(no seat_pan apparent mass or head transmissibility to plot)\n"
            )?;
        }
        for f in files {
            writeln!(w, "![{f}]({f})\n")?;
        }
    }
    Ok(())
}

fn write_check_table(w: &mut dyn Write, results: &[CheckResult]) -> io::Result<()> {
    writeln!(w, "## Checks\n")?;
    writeln!(
        w,
        "| check | posture | quantity | measured | target | status | note |"
    )?;
    writeln!(w, "|---|---|---|---|---|---|---|")?;
    for r in results {
        writeln!(
            w,
            "| {} | {} | {} | {:.4} | {} | {} | {} |",
            r.id,
            r.posture,
            cell(&r.quantity),
            r.measured,
            cell(&r.target),
            status(r),
            cell(&r.note)
        )?;
    }
    Ok(())
}

fn write_curve_table(w: &mut dyn Write, rows: &[CurveRow]) -> io::Result<()> {
    writeln!(w, "\n## Curve datasets\n")?;
    writeln!(
        w,
        "One row per dataset and posture compared. Errors are model minus data (magnitudes). rel. rms: \
         rms error over the data's r.m.s.; R2: coefficient of determination; within range: share of the \
         points where the model lies within the data's [lower, upper]; mass-scaled: the model times the \
         subjects' body mass over the model's mass (apparent masses in kg whose sidecar states the body \
         mass), beside the raw numbers. fitted: the dataset was used to fit the posture (not independent \
         evidence); held out: it was not.\n"
    )?;
    writeln!(
        w,
        "| dataset | posture | quantity | fitted | status | rms error | rel. rms | R2 | peak f error (Hz) | peak magnitude error | within range | mass-scaled rms (rel.), R2 |"
    )?;
    writeln!(w, "|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    for r in rows {
        let dash = || "-".to_string();
        let (rms, rel, r2, pf, pm, within) = r.metrics.map_or_else(
            || (dash(), dash(), dash(), dash(), dash(), dash()),
            |m| {
                (
                    format!("{:.4}", m.rms_error),
                    format!("{:.3}", m.relative_rms_error),
                    format!("{:.3}", m.goodness_of_fit),
                    format!("{:+.2}", m.peak_frequency_error_hz),
                    format!("{:+.3}", m.peak_magnitude_error),
                    m.within_range_fraction
                        .map_or_else(dash, |f| format!("{:.0} %", 100.0 * f)),
                )
            },
        );
        let scaled = r.scaled.map_or_else(dash, |s| {
            format!(
                "{:.4} ({:.3}), {:.3} (x{:.3})",
                s.metrics.rms_error,
                s.metrics.relative_rms_error,
                s.metrics.goodness_of_fit,
                s.factor
            )
        });
        let name = match &r.plot {
            Some(p) => format!("[{}]({p})", r.id),
            None => r.id.to_string(),
        };
        let (fitted, status) = match r.fit_use {
            Some(f) => (f.describe(), r.status),
            None => ("-", "not compared"),
        };
        writeln!(
            w,
            "| {name} | {} | {} | {fitted} | {status} | {rms} | {rel} | {r2} | {pf} | {pm} | {within} | {scaled} |",
            cell(r.posture),
            r.quantity,
        )?;
    }
    // Per dataset: its provenance and its figure (once, with every posture compared with it).
    for (k, r) in rows.iter().enumerate() {
        if k > 0 && rows[k - 1].file == r.file {
            continue;
        }
        writeln!(w, "\n### {}\n", r.id)?;
        writeln!(w, "- source: {}", cell(r.source))?;
        for (label, v) in [
            ("conditions", r.conditions),
            ("digitised by", r.digitised_by),
            ("confidence", r.confidence),
        ] {
            if let Some(v) = v {
                writeln!(w, "- {label}: {}", cell(v))?;
            }
        }
        if let Some(m) = r.body_mass_kg {
            writeln!(w, "- subjects' mean body mass: {m} kg")?;
        }
        writeln!(w, "- file: `{}`", r.file)?;
        if !r.compared {
            writeln!(w, "- {}", r.note)?;
        }
        if let Some(p) = &r.plot {
            writeln!(w, "\n![{}]({p})", r.id)?;
        }
    }
    Ok(())
}
/// A rendered plot: its file (relative to the report folder) and its SVG text, for the HTML page.
#[derive(Clone)]
struct Plotted {
    file: String,
    svg: String,
}

/// The check table's cells of one result.
fn check_cells(r: &CheckResult) -> Vec<Cell> {
    let st = status(r);
    let mark = match st {
        "FAILED" => Mark::Bad,
        "passed" => Mark::Good,
        _ => Mark::Quiet,
    };
    vec![
        Cell::text(&r.id),
        Cell::text(&r.posture),
        Cell::text(&r.quantity),
        Cell::text(&format!("{:.4}", r.measured)),
        Cell::text(&r.target),
        Cell::text(st).marked(mark),
        Cell::text(&r.note),
    ]
}

const CHECK_HEADER: [&str; 7] = [
    "check", "posture", "quantity", "measured", "target", "status", "note",
];

/// The plots that show why check `r` came out as it did: its dataset's figure for a curve check, the
/// posture's apparent-mass or head-transmissibility figure for a resonance check, else every figure of
/// its posture.
fn plots_of<'a>(
    r: &CheckResult,
    rows: &[CurveRow],
    posture_plots: &'a [(String, Vec<Plotted>)],
    curve_plots: &'a [(String, Plotted)],
) -> Vec<&'a Plotted> {
    if r.id.starts_with("curve:") {
        let file = rows
            .iter()
            .find(|c| c.id == r.id)
            .and_then(|c| c.plot.clone());
        return curve_plots
            .iter()
            .filter(|(_, p)| Some(&p.file) == file.as_ref())
            .map(|(_, p)| p)
            .collect();
    }
    let Some((_, figs)) = posture_plots.iter().find(|(n, _)| *n == r.posture) else {
        return Vec::new();
    };
    let wanted = |p: &&Plotted| {
        if r.id.starts_with("stht") {
            p.file.contains("t_head")
        } else if r.id.starts_with("am") {
            p.file.contains("-am")
        } else {
            true
        }
    };
    let chosen: Vec<&Plotted> = figs.iter().filter(wanted).collect();
    if chosen.is_empty() {
        figs.iter().collect()
    } else {
        chosen
    }
}

/// `index.html`: what failed and why first (each failed check with its data and plots), then the datasets
/// against their range bands, then every posture with its checks and plots, then the whole table.
fn write_index_html(
    w: &mut dyn Write,
    results: &[CheckResult],
    rows: &[CurveRow],
    posture_plots: &[(String, Vec<Plotted>)],
    curve_plots: &[(String, Plotted)],
) -> io::Result<()> {
    let mut page = Page::new("seatdyn validate");
    page.heading(1, "top", "seatdyn validate");
    let failed: Vec<&CheckResult> = results.iter().filter(|r| status(r) == "FAILED").collect();
    summary_and_nav(&mut page, results, &failed);
    failed_section(&mut page, &failed, rows, posture_plots, curve_plots);
    datasets_section(&mut page, rows, curve_plots);
    postures_section(&mut page, results, posture_plots);
    page.heading(2, "all-checks", "All checks");
    let all: Vec<Vec<Cell>> = results.iter().map(check_cells).collect();
    page.table(&CHECK_HEADER, &all);
    w.write_all(page.finish().as_bytes())
}

/// The one-line verdict (what failed, where), the page's links and what its plots show.
fn summary_and_nav(page: &mut Page, results: &[CheckResult], failed: &[&CheckResult]) {
    let na = results.iter().filter(|r| !r.applicable).count();
    let summary = if failed.is_empty() {
        format!(
            "Every applicable check passed ({} checks, {na} not applicable).",
            results.len()
        )
    } else {
        format!(
            "{} of {} checks FAILED: {}. {} passed, {na} not applicable.",
            failed.len(),
            results.len(),
            failed
                .iter()
                .map(|r| format!("{} ({})", r.id, r.posture))
                .collect::<Vec<_>>()
                .join(", "),
            results.len() - failed.len() - na
        )
    };
    let class = if failed.is_empty() { "good" } else { "bad" };
    page.raw(&format!(
        "<p class=\"summary {class}\">{}</p>",
        escape(&summary)
    ));
    let nav: Vec<String> = [
        ("#failed", "what failed"),
        ("#datasets", "datasets"),
        ("#postures", "postures"),
        ("#all-checks", "all checks"),
        ("results.csv", "results.csv"),
        ("results.json", "results.json"),
        ("curves.csv", "curves.csv"),
        ("curves.json", "curves.json"),
        ("index.md", "index.md"),
    ]
    .iter()
    .map(|(h, t)| link(h, t))
    .collect();
    page.raw(&format!("<nav>{}</nav>", nav.join(" ")));
    page.paragraph(
        "The checks, dataset formats and metrics are described in docs/validation.md of the seatdyn \
         repository. Plots show the model's curve, the target band of a resonance check (dashed bracket) \
         and a dataset's points with its range band.",
    );
}

/// Each failed check with its row and its plots, first on the page: what a reviewer opens it for.
fn failed_section(
    page: &mut Page,
    failed: &[&CheckResult],
    rows: &[CurveRow],
    posture_plots: &[(String, Vec<Plotted>)],
    curve_plots: &[(String, Plotted)],
) {
    page.heading(2, "failed", "What failed and why");
    if failed.is_empty() {
        page.paragraph("Nothing: every applicable check passed.");
    }
    for (k, r) in failed.iter().enumerate() {
        page.raw(&format!("<div class=\"failure\" id=\"failed-{k}\">"));
        page.heading(
            3,
            &format!("failed-{k}-title"),
            &format!("{} — {}", r.id, r.posture),
        );
        page.table(&CHECK_HEADER, &[check_cells(r)]);
        for p in plots_of(r, rows, posture_plots, curve_plots) {
            page.svg(&p.svg, &p.file);
        }
        page.raw("</div>");
    }
}

/// The curve datasets' table, then each dataset's source and plot once.
fn datasets_section(page: &mut Page, rows: &[CurveRow], curve_plots: &[(String, Plotted)]) {
    page.heading(2, "datasets", "Datasets against their range bands");
    if rows.is_empty() {
        page.paragraph("No dataset was given (--dataset).");
    }
    let header = [
        "dataset",
        "posture",
        "quantity",
        "fitted",
        "status",
        "rms error",
        "rel. rms",
        "R2",
        "within range",
        "note",
    ];
    let cells: Vec<Vec<Cell>> = rows.iter().map(curve_cells).collect();
    page.table(&header, &cells);
    for (k, r) in rows.iter().enumerate() {
        if k > 0 && rows[k - 1].file == r.file {
            continue;
        }
        page.heading(3, &format!("dataset-{}", anchor(r.id)), r.id);
        page.paragraph(&format!("source: {}; file: {}", r.source, r.file));
        if let Some((_, p)) = curve_plots.iter().find(|(id, _)| id == r.id) {
            page.svg(&p.svg, &p.file);
        }
    }
}

/// Every posture's own checks and plots.
fn postures_section(
    page: &mut Page,
    results: &[CheckResult],
    posture_plots: &[(String, Vec<Plotted>)],
) {
    page.heading(2, "postures", "Every posture");
    for (name, figs) in posture_plots {
        page.heading(3, &format!("posture-{}", anchor(name)), name);
        let own: Vec<Vec<Cell>> = results
            .iter()
            .filter(|r| &r.posture == name)
            .map(check_cells)
            .collect();
        page.table(&CHECK_HEADER, &own);
        if figs.is_empty() {
            page.paragraph("(no seat_pan apparent mass or head transmissibility to plot)");
        }
        for p in figs {
            page.svg(&p.svg, &p.file);
        }
    }
}

fn curve_cells(r: &CurveRow) -> Vec<Cell> {
    let dash = || "-".to_string();
    let m = r.metrics;
    let f = |g: &dyn Fn(&CurveMetrics) -> String| m.map_or_else(dash, g);
    let (fitted, st) = match r.fit_use {
        Some(u) => (u.describe(), r.status),
        None => ("-", "not compared"),
    };
    let mark = match st {
        "FAILED" => Mark::Bad,
        "passed" => Mark::Good,
        _ => Mark::Quiet,
    };
    let id = match &r.plot {
        Some(_) => Cell::html(link(&format!("#dataset-{}", anchor(r.id)), r.id)),
        None => Cell::text(r.id),
    };
    vec![
        id,
        Cell::text(r.posture),
        Cell::text(&r.quantity.to_string()),
        Cell::text(fitted),
        Cell::text(st).marked(mark),
        Cell::text(&f(&|m| format!("{:.4}", m.rms_error))),
        Cell::text(&f(&|m| format!("{:.3}", m.relative_rms_error))),
        Cell::text(&f(&|m| format!("{:.3}", m.goodness_of_fit))),
        Cell::text(&f(&|m| {
            m.within_range_fraction
                .map_or_else(dash, |x| format!("{:.0} %", 100.0 * x))
        })),
        Cell::text(if r.compared { "" } else { r.note }),
    ]
}
