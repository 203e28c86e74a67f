//! The files of `seatdyn ride`: the JSON of one ride (`{"road", "speed_m_s", "method", "sensors":
//! {sensor: {direction: {rms, a_w, weighting, vdv, …}}}, "comfort", "daily", "seat"}`), the results
//! table (one CSV row per cell, sensor and direction), the SVG of a_w against speed per road, and a
//! sweep's shard files and their merge.
//!
//! A sweep into `DIR` writes `ride.csv`, `ride.svg` and `ride-plan.json`; shard K/N writes
//! `ride-K-of-N.csv` and `ride-plan-K-of-N.json`, and `seatdyn merge` joins N shards into the very
//! bytes of the unsharded `ride.csv` and `ride.svg` (rows are kept as written, ordered by cell).

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::{json, Map, Value};

use super::atomic::write_atomic;
use super::html::{csv_table, escape, link, Page};
use super::plots::{render_svg, Figure, FreqAxis, Panel, Series, Style};
use super::table::{write_records, Num, Record};
use super::variants::{digest_of, gather, io, read_shard_file, suffix, BatchError, ShardKind};
use crate::batch::Shard;
use crate::model::csv_rows::{CsvError, CsvRows};
use crate::ride::sweep::RideMethod;
use crate::ride::RideResult;

/// The JSON of one ride.
pub fn ride_json(r: &RideResult) -> Value {
    let mut sensors = Map::new();
    for s in &r.sensors {
        let entry = sensors
            .entry(s.sensor.clone())
            .or_insert_with(|| Value::Object(Map::new()));
        let mut v = json!({"rms": s.rms, "a_w": s.a_w, "weighting": s.weighting});
        if let Some(t) = s.time {
            v["vdv"] = json!(t.vdv);
            v["mtvv"] = json!(t.mtvv);
            v["crest_factor"] = json!(t.crest_factor);
        }
        entry[s.direction.as_str()] = v;
    }
    let comfort: Map<String, Value> = r
        .comfort
        .iter()
        .map(|c| {
            (
                c.sensor.clone(),
                json!({"a_v": c.a_v, "category": c.category}),
            )
        })
        .collect();
    let daily: Map<String, Value> = r.daily.iter().map(|(s, d)| (s.clone(), json!(d))).collect();
    json!({
        "road": r.road,
        "seed": r.seed,
        "speed_m_s": r.speed_m_s,
        "method": r.method,
        "duration_s": r.duration_s,
        "sensors": sensors,
        "comfort": comfort,
        "daily": if daily.is_empty() { Value::Null } else { Value::Object(daily) },
        "lift_off": (r.method == "time").then(|| {
            r.lift_off.iter().map(|(c, f)| (c.clone(), json!(f))).collect::<Map<String, Value>>()
        }),
        "road_loads": r
            .road_loads
            .iter()
            .map(|l| (l.support.clone(), json!({"static_n": l.static_n, "rms_n": l.rms_n, "dlc": l.dlc})))
            .collect::<Map<String, Value>>(),
        "seat": r.seat.map_or(Value::Null, |s| json!({
            "seat": s.seat,
            "seat_pan_a_w": s.seat_pan_a_w,
            "floor_a_w": s.floor_a_w,
            "seat_pan_sensor": crate::ride::SEAT_PAN_SENSOR,
            "floor_sensor": crate::ride::FLOOR_SENSOR,
        })),
    })
}

/// The header of the results table.
pub const CSV_HEADER: &str = "cell,road,speed_m_s,method,sensor,direction,weighting,rms_m_s2,a_w_m_s2,vdv_m_s1_75,mtvv_m_s2,crest_factor";

/// The rows of one evaluated cell.
pub fn csv_rows(cell: usize, r: &RideResult) -> Vec<Record> {
    let opt = |x: Option<f64>| x.map_or(String::new(), |x| Num(x).to_string());
    r.sensors
        .iter()
        .map(|s| {
            vec![
                cell.to_string(),
                r.road.label(),
                Num(r.speed_m_s).to_string(),
                r.method.to_string(),
                s.sensor.clone(),
                s.direction.as_str().to_string(),
                s.weighting.to_string(),
                Num(s.rms).to_string(),
                Num(s.a_w).to_string(),
                opt(s.time.map(|t| t.vdv)),
                opt(s.time.map(|t| t.mtvv)),
                opt(s.time.map(|t| t.crest_factor)),
            ]
        })
        .collect()
}

/// Writes the table of `rows` (header first).
pub fn write_csv(w: &mut dyn Write, rows: &[Record]) -> std::io::Result<()> {
    let header: Vec<&str> = CSV_HEADER.split(',').collect();
    write_records(w, &header, rows)
}

/// The cells of a sweep table row that the plot reads, found by their column names in [`CSV_HEADER`].
struct SweepRow<'a> {
    road: &'a str,
    speed_m_s: f64,
    sensor: &'a str,
    direction: &'a str,
    a_w_m_s2: f64,
}

impl<'a> SweepRow<'a> {
    /// The row's cells, or None for a row that is not one of the table's (a header, a cut row).
    fn parse(row: &'a [String]) -> Option<SweepRow<'a>> {
        let cell = |name: &str| {
            let k = CSV_HEADER.split(',').position(|h| h == name)?;
            row.get(k).map(String::as_str)
        };
        Some(SweepRow {
            road: cell("road")?,
            speed_m_s: cell("speed_m_s")?.parse().ok()?,
            sensor: cell("sensor")?,
            direction: cell("direction")?,
            a_w_m_s2: cell("a_w_m_s2")?.parse().ok()?,
        })
    }
}

/// a_w of `sensor`'s vertical against speed, one line per road, from table rows (as written or read).
pub fn sweep_figure(rows: &[Record], sensor: &str) -> Figure {
    let mut series: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    for row in rows {
        let Some(r) = SweepRow::parse(row) else {
            continue;
        };
        let (road, v, a) = (r.road, r.speed_m_s, r.a_w_m_s2);
        if r.sensor != sensor || r.direction != "z" {
            continue;
        }
        match series.iter_mut().find(|x| x.0 == road) {
            Some(x) => {
                x.1.push(v);
                x.2.push(a);
            }
            None => series.push((road.to_string(), vec![v], vec![a])),
        }
    }
    let speeds: Vec<f64> = series.iter().flat_map(|s| s.1.iter().copied()).collect();
    let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = speeds.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = if lo < hi {
        (lo, hi)
    } else {
        (lo.min(1.0) * 0.5, hi.max(1.0) * 2.0)
    };
    let mut ticks = speeds.clone();
    ticks.sort_by(f64::total_cmp);
    ticks.dedup();
    Figure {
        title: format!("ride: a_w of {sensor} (z, Wk) against speed"),
        panels: vec![Panel {
            y_label: "a_w (m/s²)".into(),
            series: series
                .into_iter()
                .map(|(road, v, a)| Series::new(format!("road {road}"), &v, a, Style::Line))
                .collect(),
            from_zero: true,
            log_y: false,
            band: None,
            y_cap: None,
        }],
        x_axis: FreqAxis {
            range: (lo, hi),
            ticks,
            minor: vec![],
            label: "speed (m/s), logarithmic",
        },
    }
}

/// What a sweep is: every shard carries it, so `seatdyn merge` can check they belong together.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RidePlan {
    /// The posture's name.
    pub posture: String,
    /// The roads (labels).
    pub roads: Vec<String>,
    /// The speeds, m/s.
    pub speeds: Vec<f64>,
    /// The method.
    pub method: RideMethod,
    /// The exposure period, h.
    pub exposure_h: Option<f64>,
    /// The sensor plotted.
    pub plot_sensor: String,
}

impl RidePlan {
    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.roads.len() * self.speeds.len()
    }
}

/// A shard's plan file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RideShardPlan {
    /// The sweep.
    pub plan: RidePlan,
    /// This shard.
    pub shard: Shard,
    /// FNV-1a of the shard's CSV as written.
    pub digest: String,
}

/// The suffix of a shard's files (`-2-of-4`; empty for a whole sweep), for the files a sweep writes.
pub fn shard_suffix(shard: Option<crate::batch::Shard>) -> String {
    suffix(shard)
}

/// Writes a sweep's files into `dir` (a shard's when `shard` is given); returns the files written.
pub fn write_sweep(
    dir: &Path,
    plan: &RidePlan,
    shard: Option<Shard>,
    rows: &[Record],
) -> Result<Vec<PathBuf>, BatchError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let sfx = suffix(shard);
    let csv = dir.join(format!("ride{sfx}.csv"));
    write_atomic(&csv, |w| write_csv(w, rows)).map_err(io(&csv))?;
    let mut written = vec![csv.clone()];
    let plan_path = dir.join(format!("ride-plan{sfx}.json"));
    let body = match shard {
        Some(s) => serde_json::to_value(RideShardPlan {
            plan: plan.clone(),
            shard: s,
            digest: digest_of(&csv)?,
        }),
        None => {
            let svg = dir.join("ride.svg");
            let text = render_svg(&sweep_figure(rows, &plan.plot_sensor))
                .map_err(|e| io(&svg)(std::io::Error::other(e)))?;
            write_atomic(&svg, |w| w.write_all(text.as_bytes())).map_err(io(&svg))?;
            written.push(svg);
            let html = dir.join("index.html");
            let page = sweep_page(plan, rows, &text);
            write_atomic(&html, |w| w.write_all(page.as_bytes())).map_err(io(&html))?;
            written.push(html);
            serde_json::to_value(plan)
        }
    }
    .map_err(|e| BatchError::Mismatch(e.to_string()))?;
    write_atomic(&plan_path, |w| {
        serde_json::to_writer_pretty(&mut *w, &body)?;
        writeln!(w)
    })
    .map_err(io(&plan_path))?;
    written.push(plan_path);
    Ok(written)
}

/// Whether `dirs` hold ride shards (`ride-plan-K-of-N.json`) rather than batch shards.
pub fn holds_ride_shards(dirs: &[PathBuf]) -> bool {
    dirs.iter().any(|d| holds(d, "ride-plan-"))
}

/// Whether `dir` holds a shard plan `<prefix>K-of-N.json`.
fn holds(dir: &Path, prefix: &str) -> bool {
    std::fs::read_dir(dir).is_ok_and(|rd| {
        rd.filter_map(Result::ok).any(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            name.starts_with(prefix) && name.ends_with(".json")
        })
    })
}

/// Refuses folders that hold shards of both kinds (a ride sweep's and a batch's): merging one kind
/// would silently leave the other out.
pub fn refuse_mixed_shards(dirs: &[PathBuf]) -> Result<(), BatchError> {
    let ride = dirs.iter().find(|d| holds(d, "ride-plan-"));
    let batch = dirs.iter().find(|d| holds(d, "plan-"));
    match (ride, batch) {
        (Some(r), Some(b)) => Err(BatchError::Mismatch(format!(
            "{} holds shards of a ride sweep (ride-plan-K-of-N.json) and {} shards of a batch (plan-K-of-N.json): one merge joins one study\n  hint: merge each study on its own",
            r.display(),
            b.display()
        ))),
        _ => Ok(()),
    }
}

/// Joins the N shards of one sweep found in `dirs` into `out` (the unsharded run's files).
pub fn merge_sweep(dirs: &[PathBuf], out: &Path) -> Result<Vec<PathBuf>, BatchError> {
    let kind = ShardKind {
        prefix: "ride-plan-",
        differs: "posture, roads, speeds, method, seed or shard count differ",
        first_run: "seatdyn ride POSTURE --road A,B --speed 10:40:10 --shard K/N --report DIR",
    };
    let key =
        |sp: &RideShardPlan| serde_json::to_string(&(&sp.plan, sp.shard.n)).unwrap_or_default();
    let shards = gather(dirs, &kind, |sp: &RideShardPlan| sp.shard, key)?;
    let plan = shards[0].1.plan.clone();
    let mut rows: Vec<(usize, Record)> = Vec::new();
    for (path, sp) in &shards {
        let dir = path.parent().unwrap_or(Path::new("."));
        let csv = dir.join(format!("ride{}.csv", suffix(Some(sp.shard))));
        let (k, n) = (sp.shard.k, sp.shard.n);
        if digest_of(&csv)? != sp.digest {
            return Err(BatchError::Mismatch(format!(
                "{} is not the file its shard wrote (its digest differs from {}'s): rerun array task {k} (`--shard {k}/{n}`)",
                csv.display(),
                path.display()
            )));
        }
        let text = read_shard_file(&csv)?;
        let malformed = |line: u64, message: String| BatchError::Format {
            path: csv.clone(),
            line: line as usize,
            message,
        };
        let table_error = |e: CsvError| malformed(e.line.unwrap_or(1), e.message);
        let Some(mut table) = CsvRows::new(text.as_bytes(), 1 << 16).map_err(table_error)? else {
            continue;
        };
        while let Some(row) = table.next().map_err(table_error)? {
            let cell = row
                .cell(0)
                .parse::<usize>()
                .ok()
                .filter(|c| c % n == k - 1 && *c < plan.cells())
                .ok_or_else(|| malformed(row.line, format!("not a row of shard {k}/{n}")))?;
            rows.push((cell, row.cells().map(str::to_string).collect()));
        }
    }
    rows.sort_by_key(|r| r.0);
    let rows: Vec<Record> = rows.into_iter().map(|r| r.1).collect();
    write_sweep(out, &plan, None, &rows)
}

/// The sweep's `index.html`: what was ridden, the plot inline (the SVG text of `ride.svg`) and the results
/// table, with links to the files beside it.
pub fn sweep_page(plan: &RidePlan, rows: &[Record], svg: &str) -> String {
    let mut page = Page::new(&format!("seatdyn ride: {}", plan.posture));
    page.heading(1, "top", &format!("seatdyn ride: {}", plan.posture));
    let method = serde_json::to_string(&plan.method).unwrap_or_default();
    page.raw(&format!(
        "<p class=\"summary\">{} cells: roads {}, speeds {} m/s; method {}; the plot shows a_w of <code>{}</code> \
         (vertical) against speed.</p>",
        plan.cells(),
        escape(&plan.roads.join(", ")),
        escape(
            &plan
                .speeds
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        escape(&method),
        escape(&plan.plot_sensor)
    ));
    let nav: Vec<String> = [
        ("#plot", "plot"),
        ("#results", "results"),
        ("ride.csv", "ride.csv"),
        ("ride.svg", "ride.svg"),
        ("ride-plan.json", "ride-plan.json"),
    ]
    .iter()
    .map(|(h, t)| link(h, t))
    .collect();
    page.raw(&format!("<nav>{}</nav>", nav.join(" ")));
    page.heading(2, "plot", "a_w against speed");
    page.svg(svg, "ride.svg");
    page.heading(
        2,
        "results",
        "Results: one row per cell, sensor and direction",
    );
    let mut csv = Vec::new();
    let _ = write_csv(&mut csv, rows);
    csv_table(&mut page, &String::from_utf8_lossy(&csv));
    page.finish()
}
