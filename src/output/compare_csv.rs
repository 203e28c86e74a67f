//! The posture-comparison table (`seatdyn compare -o`): one row per posture, units in the column names,
//! empty cells where a value is not defined (docs/compare.md).

use std::io::{self, Write};

use super::html::{csv_table, link, Page};
use super::table::CsvOut;
use crate::validation::compare::{Row, LOAD_SUPPORTS, MODES};

/// The CSV header's columns (units in the names).
pub fn header() -> Vec<String> {
    let mut h: Vec<String> = [
        "posture",
        "file",
        "dofs",
        "mass_kg",
        "am_peak_hz",
        "am_peak_kg",
        "am_peak_normalised",
        "am_1dof_f0_hz",
        "am_1dof_zeta",
        "stht_peak_hz",
        "stht_peak",
    ]
    .map(String::from)
    .to_vec();
    for i in 1..=MODES {
        h.push(format!("mode{i}_hz"));
        h.push(format!("mode{i}_damping_ratio"));
    }
    for s in LOAD_SUPPORTS {
        h.push(format!("load_{s}_x_n"));
        h.push(format!("load_{s}_z_n"));
    }
    h.push("seat_wk".into());
    h.push("seat_response".into());
    h
}

/// A number cell with 7 significant digits (the models' inputs carry fewer); empty when not defined
/// (NaN), so a spreadsheet sees a blank, not text.
fn num(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 {
        return "0".into();
    }
    let decimals = (6 - v.abs().log10().floor() as i32).clamp(0, 20) as usize;
    format!("{v:.decimals$}")
}

/// The cells of `r`'s row.
pub fn csv_row(r: &Row) -> Vec<String> {
    let f = &r.features;
    let mut c = vec![
        r.name.clone(),
        r.file.display().to_string(),
        r.dofs.to_string(),
        num(r.mass_kg),
        num(f.am_peak_hz),
        num(f.am_peak_kg),
        num(f.am_peak_kg / f.am_low_kg),
        num(f.f0_hz),
        num(f.zeta),
        num(f.stht_peak_hz),
        num(f.stht_peak),
    ];
    for i in 0..MODES {
        let (hz, z) = r.modes.get(i).copied().unwrap_or((f64::NAN, f64::NAN));
        c.push(num(hz));
        c.push(num(z));
    }
    for l in &r.loads {
        let [x, z] = l.unwrap_or([f64::NAN; 2]);
        c.push(num(x));
        c.push(num(z));
    }
    match &r.seat {
        Some((v, what)) => {
            c.push(num(*v));
            c.push(what.to_string());
        }
        None => c.extend([String::new(), String::new()]),
    }
    c
}

/// Writes the table: the header, then one line per row.
pub fn write_csv(w: &mut dyn Write, rows: &[Row]) -> io::Result<()> {
    let mut out = CsvOut::new(w, &header())?;
    for r in rows {
        out.record(csv_row(r))?;
    }
    out.finish()
}

/// The page beside `compare --plot`'s SVG: the plot inline (`svg`, the text of the file `svg_name`), the
/// table `csv` (as written by [`write_csv`]) and links to the SVG and, when it is beside the page, the CSV.
pub fn compare_page(csv: &str, svg: &str, svg_name: &str, csv_name: Option<&str>) -> String {
    let mut page = Page::new("seatdyn compare");
    page.heading(1, "top", "seatdyn compare");
    let n = csv.lines().count().saturating_sub(1);
    page.raw(&format!(
        "<p class=\"summary\">{n} postures: |AM_seat_pan_z| and |T_head_z| under seat:z, and the table of \
         features (docs/compare.md).</p>"
    ));
    let mut nav = vec![
        link("#plot", "plot"),
        link("#table", "table"),
        link(svg_name, svg_name),
    ];
    if let Some(c) = csv_name {
        nav.push(link(c, c));
    }
    page.raw(&format!("<nav>{}</nav>", nav.join(" ")));
    page.heading(2, "plot", "Curves");
    page.svg(svg, svg_name);
    page.heading(2, "table", "Features, one row per posture");
    csv_table(&mut page, csv);
    page.finish()
}
