//! Curve datasets: measured (or digitised, or published-model) frequency responses to compare a model
//! with, and the metrics of that comparison (docs/validation.md, "Curve datasets").
//!
//! A dataset is a CSV file plus a YAML sidecar `<stem>.yaml` next to it that says what the curve is. Two
//! CSV layouts are read, recognised by their first line:
//!
//! - **seatdyn's own**: a header `frequency_hz,magnitude`, optionally followed by `phase_deg` and by the
//!   range columns `lower,upper` (a measured spread or an idealised range, in the magnitude's unit), then
//!   one row per frequency;
//! - **WebPlotDigitizer**: a single dataset's "Download .CSV" (plain `x,y` rows, no header; WebPlotDigitizer
//!   writes `, ` or, in locales with a decimal comma, `; ` between the columns), or "Export All Data" (a row
//!   of dataset names, each followed by an empty cell, a row of axis labels `X,Y,X,Y`, then the values,
//!   shorter datasets padded with empty cells); the sidecar's `wpd_dataset` picks one of several.
//!
//! Every error names the file and line and says how to fix it. Datasets are stable library API:
//! [`Dataset::load`] and [`compare`] are what `seatdyn validate` and `seatdyn fit` call.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::analysis::linear::eigen::C64;
use crate::analysis::Frf;
use crate::model::csv_rows::{CsvError, CsvRows};
use crate::model::{Family, InputId, LoadError, QuantityId};
use crate::validation::peak::parabolic_peak;

/// The fewest points a curve may have: a peak needs a sample on either side of it.
pub const MIN_POINTS: usize = 3;

/// The frequency at which a normalised apparent mass is normalised (Hz), as in Fairley & Griffin (1989).
pub const NORMALISATION_HZ: f64 = 0.5;

/// Which CSV layout a dataset was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CsvLayout {
    /// `frequency_hz,magnitude[,phase_deg]` with a header.
    Seatdyn,
    /// WebPlotDigitizer, one dataset: `x,y` rows without a header.
    WpdSingle,
    /// WebPlotDigitizer "Export All Data": names row, axis-label row, values.
    WpdMulti,
}

/// Pass criteria a sidecar may state; without any, the comparison is informational.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Acceptance {
    /// Largest allowed r.m.s. magnitude error (unit of the quantity).
    pub max_rms_error: Option<f64>,
    /// Largest allowed |peak frequency error| (Hz).
    pub max_peak_frequency_error_hz: Option<f64>,
    /// Largest allowed |peak magnitude error| (unit of the quantity).
    pub max_peak_magnitude_error: Option<f64>,
    /// Smallest allowed goodness of fit (coefficient of determination).
    pub min_goodness_of_fit: Option<f64>,
    /// Largest allowed relative r.m.s. magnitude error (rms error / √(mean m²)).
    pub max_relative_rms_error: Option<f64>,
    /// Largest allowed |peak magnitude error| relative to the data's peak magnitude.
    pub max_relative_peak_magnitude_error: Option<f64>,
    /// Smallest allowed share of the points within the data's range (needs `lower` and `upper`).
    pub min_within_range_fraction: Option<f64>,
    /// Judge the mass-scaled comparison (needs the sidecar's `body_mass_kg`) rather than the raw one.
    #[serde(default)]
    pub mass_scaled: bool,
    /// The postures the criteria judge (default: every posture of the dataset); the comparison with any
    /// other posture of the dataset is informational.
    pub postures: Option<Vec<String>>,
}

impl Acceptance {
    /// Whether any criterion is stated.
    pub fn is_empty(&self) -> bool {
        *self == Acceptance::default()
    }

    /// Whether the criteria judge `posture` (otherwise its comparison is informational).
    pub fn judges(&self, posture: &str) -> bool {
        !self.is_empty()
            && self
                .postures
                .as_ref()
                .is_none_or(|p| p.iter().any(|n| n == posture))
    }

    /// Whether `m` meets every stated criterion (NaN metrics fail; a range criterion fails on data
    /// without a range).
    pub fn passes(&self, m: &CurveMetrics) -> bool {
        let le = |v: f64, lim: Option<f64>| lim.is_none_or(|l| v.abs() <= l);
        let ge = |v: f64, lim: Option<f64>| lim.is_none_or(|l| v >= l);
        let relative_peak = m.peak_magnitude_error / m.data_peak_magnitude;
        le(m.rms_error, self.max_rms_error)
            && le(m.peak_frequency_error_hz, self.max_peak_frequency_error_hz)
            && le(m.peak_magnitude_error, self.max_peak_magnitude_error)
            && ge(m.goodness_of_fit, self.min_goodness_of_fit)
            && le(m.relative_rms_error, self.max_relative_rms_error)
            && le(relative_peak, self.max_relative_peak_magnitude_error)
            && ge(
                m.within_range_fraction.unwrap_or(f64::NAN),
                self.min_within_range_fraction,
            )
    }
}

/// A sidecar value that is one name or a list of names (`posture: a` or `posture: [a, b]`).
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Names {
    One(String),
    Many(Vec<String>),
}

impl Names {
    fn into_vec(self) -> Vec<String> {
        match self {
            Names::One(n) => vec![n],
            Names::Many(v) => v,
        }
    }
}

/// The sidecar's `fitted`: `true` (for every posture of the dataset), `false`, or the postures fitted to it.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum FittedTo {
    All(bool),
    Postures(Vec<String>),
}

/// The sidecar `<stem>.yaml`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Sidecar {
    quantity: String,
    posture: Names,
    #[serde(default = "default_input")]
    input: String,
    magnitude_ms2_rms: Option<f64>,
    body_mass_kg: Option<f64>,
    fitted: Option<FittedTo>,
    source: String,
    conditions: Option<String>,
    digitised_by: Option<String>,
    confidence: Option<String>,
    #[serde(default)]
    normalised: bool,
    wpd_dataset: Option<String>,
    #[serde(default)]
    acceptance: Acceptance,
    note: Option<String>,
}

fn default_input() -> String {
    InputId::SEAT_Z.to_string()
}

/// The range of a dataset at each of its frequencies (the CSV's `lower` and `upper` columns): a measured
/// spread or an idealised range, in the magnitude's unit, lower ≤ upper.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DataRange {
    /// Lower limits, one per frequency.
    pub lower: Vec<f64>,
    /// Upper limits, one per frequency.
    pub upper: Vec<f64>,
}

/// One curve: what it is (from the sidecar) and its samples (from the CSV).
#[derive(Debug, Clone, Serialize)]
pub struct Dataset {
    /// The quantity, as named in FRF tables: `AM_seat_pan_z`, `T_head_z`, `DPMI_seat_pan_z`, …
    pub quantity: QuantityId,
    /// Posture names (posture files' `name`) the curve is to be compared with, in sidecar order; those not
    /// among the postures of a run are not compared.
    pub postures: Vec<String>,
    /// The input (default `seat:z`).
    pub input: InputId,
    /// Vibration magnitude of the measurement (m/s² r.m.s.), when stated.
    pub magnitude_ms2_rms: Option<f64>,
    /// The subjects' mean body mass (kg), when the source states it: an apparent mass in kg is then also
    /// compared with the model scaled to it ([`compare_mass_scaled`]).
    pub body_mass_kg: Option<f64>,
    /// The postures (of [`Dataset::postures`]) whose parameters were fitted to this curve, by the
    /// sidecar's `fitted`: their comparison is not independent evidence.
    pub fitted: Vec<String>,
    /// Where the curve comes from (paper, figure, how it was obtained).
    pub source: String,
    /// The measurement's conditions (posture, support, magnitude, subjects), when stated.
    pub conditions: Option<String>,
    /// Who digitised or transcribed the curve, and from what, when stated.
    pub digitised_by: Option<String>,
    /// How sure the transcription is, when stated.
    pub confidence: Option<String>,
    /// The magnitude is an apparent mass divided by its value at [`NORMALISATION_HZ`].
    pub normalised: bool,
    /// Pass criteria (empty: informational).
    pub acceptance: Acceptance,
    /// Free text from the sidecar.
    pub note: Option<String>,
    /// Frequencies (Hz), strictly increasing.
    pub freqs: Vec<f64>,
    /// Magnitudes, one per frequency (unit of the quantity; dimensionless when normalised).
    pub magnitude: Vec<f64>,
    /// Phases (degrees), when the file has them.
    pub phase_deg: Option<Vec<f64>>,
    /// The range at each frequency, when the file has `lower` and `upper` columns.
    pub range: Option<DataRange>,
    /// The CSV file.
    pub path: PathBuf,
    /// Which layout it was read from.
    pub layout: CsvLayout,
}

impl Dataset {
    /// The file stem (`kitazaki-1998-normal`), used in result ids `curve:<stem>`.
    pub fn stem(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    }

    /// Loads `csv_path` and its sidecar `<stem>.yaml` (same directory).
    pub fn load(csv_path: impl AsRef<Path>) -> Result<Dataset, LoadError> {
        let path = csv_path.as_ref();
        let yaml_path = path.with_extension("yaml");
        use crate::model::input::{read_bounded, MAX_TABLE_BYTES, MAX_TEXT_BYTES};
        let yaml = read_bounded(&yaml_path, &format!("the sidecar of {}", path.display()), MAX_TEXT_BYTES).map_err(|e| {
            LoadError::at(&yaml_path, None, None, e.to_string()).hint(
                "every dataset CSV needs a sidecar <stem>.yaml next to it with at least `quantity`, \
                 `posture` and `source` (docs/validation.md)",
            )
        })?;
        let (side, quantity, input) = parse_sidecar(&yaml_path, &yaml)?;
        let text = read_bounded(path, "the dataset", MAX_TABLE_BYTES)
            .map_err(|e| LoadError::at(path, None, None, e.to_string()))?;
        let curve = parse_csv(path, &text, side.wpd_dataset.as_deref())?;
        check_curve(path, &curve)?;
        let postures = side.posture.into_vec();
        let fitted = match side.fitted {
            Some(FittedTo::All(true)) => postures.clone(),
            Some(FittedTo::Postures(v)) => v,
            Some(FittedTo::All(false)) | None => Vec::new(),
        };
        Ok(Dataset {
            quantity,
            postures,
            input,
            magnitude_ms2_rms: side.magnitude_ms2_rms,
            body_mass_kg: side.body_mass_kg,
            fitted,
            source: side.source,
            conditions: side.conditions,
            digitised_by: side.digitised_by,
            confidence: side.confidence,
            normalised: side.normalised,
            acceptance: side.acceptance,
            note: side.note,
            freqs: curve.rows.iter().map(|r| r.f).collect(),
            magnitude: curve.rows.iter().map(|r| r.m).collect(),
            phase_deg: curve
                .has_phase
                .then(|| curve.rows.iter().map(|r| r.p).collect()),
            range: curve.has_range.then(|| DataRange {
                lower: curve.rows.iter().map(|r| r.lo).collect(),
                upper: curve.rows.iter().map(|r| r.hi).collect(),
            }),
            path: path.to_path_buf(),
            layout: curve.layout,
        })
    }
}

/// Every `*.csv` dataset in `dir`, sorted by file name.
pub fn load_dir(dir: impl AsRef<Path>) -> Result<Vec<Dataset>, LoadError> {
    let dir = dir.as_ref();
    let entries = std::fs::read_dir(dir).map_err(|e| {
        LoadError::at(
            dir,
            None,
            None,
            format!("cannot list the dataset folder: {e}"),
        )
    })?;
    let mut csvs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")))
        .collect();
    csvs.sort();
    csvs.iter().map(Dataset::load).collect()
}

/// Why the datasets of a run (`--dataset` arguments) cannot be had.
#[derive(Debug, Clone, thiserror::Error)]
pub enum DatasetsError {
    /// The argument is neither a folder nor a file.
    #[error("--dataset {}: no such file or directory\n  hint: give a folder of `*.csv` files with their `<stem>.yaml` sidecars, or one CSV file", .0.display())]
    Missing(PathBuf),
    /// A dataset does not load.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// Two datasets share a file stem, which names their result row and plot.
    #[error("{} and {}: two datasets named `{stem}`\n  hint: the file stem names the result row `curve:<stem>` and its plot; rename one of the files (and its sidecar)", first.display(), second.display())]
    SameStem {
        /// The first file.
        first: PathBuf,
        /// The second file.
        second: PathBuf,
        /// Their stem.
        stem: String,
    },
}

/// Every dataset under `args` (folders of `*.csv` with sidecars, or CSV files); file stems must be unique,
/// since they name the result rows and the plots.
pub fn load_datasets(args: &[PathBuf]) -> Result<Vec<Dataset>, DatasetsError> {
    let mut all = Vec::new();
    for a in args {
        if !a.exists() {
            return Err(DatasetsError::Missing(a.clone()));
        }
        if a.is_dir() {
            all.extend(load_dir(a)?);
        } else {
            all.push(Dataset::load(a)?);
        }
    }
    for (i, d) in all.iter().enumerate() {
        if let Some(e) = all[..i].iter().find(|e| e.stem() == d.stem()) {
            return Err(DatasetsError::SameStem {
                first: e.path.clone(),
                second: d.path.clone(),
                stem: d.stem(),
            });
        }
    }
    Ok(all)
}

/// The 1-based line of `key:` at the start of a line of `text` (top-level keys of a sidecar).
fn key_line(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            l.trim_start()
                .strip_prefix(key)
                .is_some_and(|r| r.trim_start().starts_with(':'))
        })
        .map(|i| i + 1)
}

/// The sidecar, checked, with its quantity and input parsed (errors at their line).
fn parse_sidecar(path: &Path, text: &str) -> Result<(Sidecar, QuantityId, InputId), LoadError> {
    let side: Sidecar = serde_yaml::from_str(text).map_err(|e| {
        let msg = e.to_string();
        let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
        let (line, col) = e
            .location()
            .map_or((Some(1), None), |l| (Some(l.line()), Some(l.column())));
        LoadError::at(path, line, col, msg).hint(
            "sidecar keys: quantity, posture (a posture name or a list of names), source (required); input, \
             magnitude_ms2_rms, body_mass_kg, fitted (true, false or a list of posture names), conditions, \
             digitised_by, confidence, normalised, wpd_dataset, acceptance, note (optional); see \
             docs/validation.md",
        )
    })?;
    let at = |key: &str, msg: String, hint: &str| {
        LoadError::at(path, key_line(text, key), None, msg).hint(hint)
    };
    let q = &side.quantity;
    let id = q.parse::<QuantityId>().map_err(|e| {
        at(
            "quantity",
            format!("`{q}` is not a quantity seatdyn reports"),
            e.hint,
        )
    })?;
    let input = (side.input.parse::<InputId>())
        .map_err(|e| at("input", format!("`{}` is not an input", side.input), e.hint))?;
    if side.normalised && id.family != Family::ApparentMass {
        return Err(at(
            "normalised",
            format!("`normalised: true` applies to apparent mass, not to `{q}`"),
            "remove `normalised` or use an AM_ quantity",
        ));
    }
    for (key, value, hint) in [
        (
            "magnitude_ms2_rms",
            side.magnitude_ms2_rms,
            "the r.m.s. vibration magnitude of the measurement in m/s², e.g. 1.0",
        ),
        (
            "body_mass_kg",
            side.body_mass_kg,
            "the subjects' mean body mass in kg, as the source states it (leave the key out when it does not)",
        ),
    ] {
        if let Some(m) = value.filter(|m| !(m.is_finite() && *m > 0.0)) {
            return Err(at(
                key,
                format!("{key} = {m} is not a positive number"),
                hint,
            ));
        }
    }
    let postures = match &side.posture {
        Names::One(n) => std::slice::from_ref(n),
        Names::Many(v) => v.as_slice(),
    };
    if postures.is_empty() || postures.iter().any(|p| p.trim().is_empty()) {
        return Err(at(
            "posture",
            "`posture` must name at least one posture, and no name may be empty".into(),
            "posture: a posture file's `name`, or a list of names: [erect-no-backrest, normal-no-backrest]",
        ));
    }
    if let Some(p) =
        (0..postures.len()).find_map(|i| postures[..i].iter().find(|&p| *p == postures[i]))
    {
        return Err(at(
            "posture",
            format!("posture `{p}` is listed twice"),
            "list each posture once",
        ));
    }
    check_acceptance(&side, postures, &at)?;
    if let Some(FittedTo::Postures(fitted)) = &side.fitted {
        if let Some(f) = fitted.iter().find(|f| !postures.contains(f)) {
            return Err(at(
                "fitted",
                format!("`fitted` names `{f}`, which is not among the sidecar's postures"),
                &format!(
                    "fitted: true (every posture), false, or a list of postures of `posture` ({})",
                    postures.join(", ")
                ),
            ));
        }
    }
    if side.source.trim().is_empty() {
        return Err(at(
            "source",
            "`source` must not be empty".into(),
            "source: the paper and figure or table the curve comes from",
        ));
    }
    Ok((side, id, input))
}

/// Refuses acceptance criteria that can never pass or always do, `mass_scaled` without a body mass, and
/// acceptance postures the dataset does not have.
fn check_acceptance(
    side: &Sidecar,
    postures: &[String],
    at: &dyn Fn(&str, String, &str) -> LoadError,
) -> Result<(), LoadError> {
    // A criterion that is NaN, negative or (for a share or a goodness of fit) above 1 can never pass or
    // always does: it is a typo, not a criterion.
    let a = &side.acceptance;
    let criteria = [
        ("max_rms_error", a.max_rms_error, f64::INFINITY),
        (
            "max_peak_frequency_error_hz",
            a.max_peak_frequency_error_hz,
            f64::INFINITY,
        ),
        (
            "max_peak_magnitude_error",
            a.max_peak_magnitude_error,
            f64::INFINITY,
        ),
        ("min_goodness_of_fit", a.min_goodness_of_fit, 1.0),
        (
            "max_relative_rms_error",
            a.max_relative_rms_error,
            f64::INFINITY,
        ),
        (
            "max_relative_peak_magnitude_error",
            a.max_relative_peak_magnitude_error,
            f64::INFINITY,
        ),
        (
            "min_within_range_fraction",
            a.min_within_range_fraction,
            1.0,
        ),
    ];
    if let Some((name, v, top)) = criteria.iter().find_map(|&(n, v, top)| {
        v.filter(|v| !(v.is_finite() && *v >= 0.0 && *v <= top))
            .map(|v| (n, v, top))
    }) {
        return Err(at(
            name,
            format!(
                "`acceptance.{name}: {v}` is not a criterion: it must be a finite number ≥ 0{}",
                if top.is_finite() { " and ≤ 1" } else { "" }
            ),
            "state the criterion as the source gives it, or leave it out (the comparison is then informational)",
        ));
    }
    if a.mass_scaled && side.body_mass_kg.is_none() {
        return Err(at(
            "mass_scaled",
            "`acceptance.mass_scaled: true` needs the subjects' `body_mass_kg`".into(),
            "add body_mass_kg (as the source states it) or remove mass_scaled",
        ));
    }
    if let Some(a) = a.postures.iter().flatten().find(|a| !postures.contains(a)) {
        return Err(at(
            "acceptance",
            format!("acceptance names posture `{a}`, which is not among the dataset's postures"),
            "acceptance.postures: a subset of `posture`",
        ));
    }
    Ok(())
}

struct Row {
    line: usize,
    f: f64,
    m: f64,
    p: f64,
    lo: f64,
    hi: f64,
}

struct Curve {
    rows: Vec<Row>,
    has_phase: bool,
    has_range: bool,
    layout: CsvLayout,
}

/// The rows' cells with their line numbers, read by the csv crate (byte-order mark, blank lines and `#`
/// comments skipped). WebPlotDigitizer in a decimal-comma locale separates columns with `;` and writes
/// `1,5`: a file whose first row holds a `;` is read with `;` between cells and commas as decimal points.
fn content_rows(path: &Path, text: &str) -> Result<Cells, LoadError> {
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    let decimal_comma = first.contains(';');
    let located = |e: CsvError| {
        let error = LoadError::at(path, e.line.map(|l| l as usize), None, e.message);
        match e.hint {
            Some(h) => error.hint(h),
            None => error,
        }
    };
    let delimiter = if decimal_comma { b';' } else { b',' };
    let Some(mut table) =
        CsvRows::with_delimiter(text.as_bytes(), 1 << 16, delimiter).map_err(located)?
    else {
        return Ok(Vec::new());
    };
    let cells = |c: &str| {
        if decimal_comma {
            c.replace(',', ".")
        } else {
            c.to_string()
        }
    };
    let mut rows = vec![(
        table.header_line() as usize,
        table.columns().iter().map(|c| cells(c)).collect(),
    )];
    while let Some(row) = table.next().map_err(located)? {
        rows.push((row.line as usize, row.cells().map(cells).collect()));
    }
    Ok(rows)
}

/// Numbered rows of cells.
type Cells = Vec<(usize, Vec<String>)>;

fn number(path: &Path, line: usize, cell: &str, column: &str) -> Result<f64, LoadError> {
    cell.parse::<f64>().map_err(|_| {
        LoadError::at(
            path,
            Some(line),
            None,
            format!("`{cell}` in column `{column}` is not a number"),
        )
        .hint("cells are plain decimals (4.5, 1.2e-3); a missing value is not allowed")
    })
}

fn parse_csv(path: &Path, text: &str, wpd_dataset: Option<&str>) -> Result<Curve, LoadError> {
    let lines = content_rows(path, text)?;
    let Some((_, head)) = lines.first() else {
        return Err(LoadError::at(path, Some(1), None, "the file has no data")
            .hint("seatdyn's layout: a header `frequency_hz,magnitude[,phase_deg][,lower,upper]` then one row per frequency"));
    };
    if head[0].eq_ignore_ascii_case("frequency_hz") {
        return parse_seatdyn(path, &lines);
    }
    if head.iter().all(|c| c.parse::<f64>().is_ok()) {
        // A single WebPlotDigitizer dataset: x (frequency), y (magnitude).
        let mut rows = Vec::new();
        for (line, c) in &lines {
            let line = *line;
            if c.len() != 2 {
                return Err(LoadError::at(path, Some(line), None, format!("{} cells, expected 2 (x, y)", c.len()))
                    .hint(
                        "a file without a header is read as a WebPlotDigitizer export (x, y); with a phase \
                         column, start the file with the header `frequency_hz,magnitude,phase_deg`",
                    ));
            }
            rows.push(Row {
                line,
                f: number(path, line, &c[0], "x")?,
                m: number(path, line, &c[1], "y")?,
                p: f64::NAN,
                lo: f64::NAN,
                hi: f64::NAN,
            });
        }
        return Ok(Curve {
            rows,
            has_phase: false,
            has_range: false,
            layout: CsvLayout::WpdSingle,
        });
    }
    parse_wpd_multi(path, &lines, wpd_dataset)
}

/// The optional columns of seatdyn's layout, after `frequency_hz,magnitude`.
const OPTIONAL_COLUMNS: [&str; 3] = ["phase_deg", "lower", "upper"];

/// seatdyn's layout: the header `frequency_hz,magnitude[,phase_deg][,lower,upper]` (the optional columns
/// in any order), then one row per frequency.
fn parse_seatdyn(path: &Path, lines: &[(usize, Vec<String>)]) -> Result<Curve, LoadError> {
    let (first_line, names) = (lines[0].0, &lines[0].1);
    let first = names.join(",");
    let column = |n: &str| names.iter().position(|c| c == n);
    let hint = "the header is `frequency_hz,magnitude`, then optionally `phase_deg` and the range columns \
                `lower,upper` (both or neither), e.g. `frequency_hz,magnitude,lower,upper`";
    let bad = |msg: String| Err(LoadError::at(path, Some(first_line), None, msg).hint(hint));
    if names.len() < 2 || names[1] != "magnitude" || names[0] != "frequency_hz" {
        return bad(format!("header `{first}`"));
    }
    for (k, n) in names.iter().enumerate().skip(2) {
        if !OPTIONAL_COLUMNS.contains(&n.as_str()) {
            return bad(format!("unknown column `{n}` in the header `{first}`"));
        }
        if names[..k].contains(n) {
            return bad(format!("column `{n}` appears twice in the header"));
        }
    }
    let (phase, lower, upper) = (column("phase_deg"), column("lower"), column("upper"));
    if lower.is_some() != upper.is_some() {
        return bad(format!(
            "the header has `{}` without `{}`",
            if lower.is_some() { "lower" } else { "upper" },
            if lower.is_some() { "upper" } else { "lower" }
        ));
    }
    let mut rows = Vec::new();
    for (line, c) in &lines[1..] {
        let line = *line;
        if c.len() != names.len() {
            return Err(LoadError::at(
                path,
                Some(line),
                None,
                format!("{} cells where the header has {}", c.len(), names.len()),
            )
            .hint("one value per header column, separated by commas"));
        }
        let v = c
            .iter()
            .zip(names)
            .map(|(c, n)| number(path, line, c, n))
            .collect::<Result<Vec<_>, _>>()?;
        let get = |k: Option<usize>| k.map_or(f64::NAN, |k| v[k]);
        rows.push(Row {
            line,
            f: v[0],
            m: v[1],
            p: get(phase),
            lo: get(lower),
            hi: get(upper),
        });
    }
    Ok(Curve {
        rows,
        has_phase: phase.is_some(),
        has_range: lower.is_some(),
        layout: CsvLayout::Seatdyn,
    })
}

/// WebPlotDigitizer "Export All Data": names row, axis-label row, then values.
fn parse_wpd_multi(
    path: &Path,
    lines: &[(usize, Vec<String>)],
    wanted: Option<&str>,
) -> Result<Curve, LoadError> {
    let (name_line, names) = (lines[0].0, &lines[0].1);
    let starts: Vec<usize> = (0..names.len()).filter(|&i| !names[i].is_empty()).collect();
    let list = starts
        .iter()
        .map(|&i| format!("`{}`", names[i]))
        .collect::<Vec<_>>()
        .join(", ");
    let start = match wanted {
        Some(w) => starts
            .iter()
            .copied()
            .find(|&i| names[i] == w)
            .ok_or_else(|| {
                LoadError::at(
                    path,
                    Some(name_line),
                    None,
                    format!("no dataset named `{w}` in this export"),
                )
                .hint(format!("the sidecar's wpd_dataset must be one of {list}"))
            })?,
        None if starts.len() == 1 => starts[0],
        None => {
            return Err(LoadError::at(
                path,
                Some(name_line),
                None,
                format!(
                    "a WebPlotDigitizer export with {} datasets ({list})",
                    starts.len()
                ),
            )
            .hint("name the one to use with `wpd_dataset: <name>` in the sidecar"))
        }
    };
    let Some((label_line, labels)) = lines.get(1) else {
        return Err(LoadError::at(path, Some(name_line), None, "no axis-label row after the dataset names")
            .hint("a WebPlotDigitizer \"Export All Data\" file has a names row, a row `X,Y,...`, then values"));
    };
    let label_line = *label_line;
    let end = starts
        .iter()
        .copied()
        .find(|&i| i > start)
        .unwrap_or(labels.len().max(start + 2));
    if end - start != 2 || labels.len() < start + 2 {
        return Err(LoadError::at(
            path,
            Some(label_line),
            None,
            format!(
                "dataset `{}` has {} columns, expected 2 (X, Y)",
                names[start],
                end - start
            ),
        )
        .hint("digitise frequency-response curves on XY axes (frequency on X)"));
    }
    let mut rows = Vec::new();
    let mut ended: Option<usize> = None;
    for (line, c) in &lines[2..] {
        let line = *line;
        let cell = |k: usize| c.get(start + k).map(String::as_str).unwrap_or("");
        match (cell(0), cell(1)) {
            ("", "") => ended = ended.or(Some(line)),
            (x, y) => {
                if let Some(e) = ended {
                    return Err(LoadError::at(
                        path,
                        Some(line),
                        None,
                        format!("values after the empty row {e}"),
                    )
                    .hint("only trailing rows of a shorter dataset may be empty"));
                }
                rows.push(Row {
                    line,
                    f: number(path, line, x, &labels[start])?,
                    m: number(path, line, y, &labels[start + 1])?,
                    p: f64::NAN,
                    lo: f64::NAN,
                    hi: f64::NAN,
                });
            }
        }
    }
    Ok(Curve {
        rows,
        has_phase: false,
        has_range: false,
        layout: CsvLayout::WpdMulti,
    })
}

fn check_curve(path: &Path, c: &Curve) -> Result<(), LoadError> {
    let last_line = c.rows.last().map(|r| r.line);
    if c.rows.len() < MIN_POINTS {
        return Err(LoadError::at(
            path,
            last_line.or(Some(1)),
            None,
            format!(
                "{} data points; a curve needs at least {MIN_POINTS}",
                c.rows.len()
            ),
        )
        .hint("digitise more points, at least three around the peak"));
    }
    for (k, r) in c.rows.iter().enumerate() {
        let err =
            |msg: String, hint: &str| Err(LoadError::at(path, Some(r.line), None, msg).hint(hint));
        if !(r.f.is_finite() && r.f > 0.0) {
            return err(
                format!("frequency {} Hz is not positive", r.f),
                "frequencies are in Hz, > 0",
            );
        }
        if !(r.m.is_finite() && r.m >= 0.0) {
            return err(
                format!("magnitude {} is negative or not finite", r.m),
                "magnitudes are >= 0",
            );
        }
        if c.has_phase && !r.p.is_finite() {
            return err(
                format!("phase {} is not finite", r.p),
                "phases are in degrees",
            );
        }
        if c.has_range {
            if !(r.lo.is_finite() && r.hi.is_finite() && r.lo >= 0.0) {
                return err(
                    format!("range [{}, {}] is negative or not finite", r.lo, r.hi),
                    "lower and upper are magnitudes in the unit of `magnitude`, >= 0",
                );
            }
            if r.lo > r.hi {
                return err(
                    format!("lower {} is above upper {}", r.lo, r.hi),
                    "lower and upper bound the range at this frequency (lower <= upper, in the unit of \
                     `magnitude`); are the two columns exchanged in the header?",
                );
            }
        }
        if k > 0 && r.f <= c.rows[k - 1].f {
            return err(
                format!(
                    "frequency {} Hz does not increase (previous row {}: {} Hz)",
                    r.f,
                    c.rows[k - 1].line,
                    c.rows[k - 1].f
                ),
                "one row per frequency, sorted ascending; in WebPlotDigitizer's data view sort by X, ascending, \
                 before downloading",
            );
        }
    }
    Ok(())
}

/// A model's complex response on a frequency grid, read at other frequencies by linear interpolation.
#[derive(Debug, Clone)]
pub struct ModelCurve {
    /// Frequencies (Hz), increasing.
    pub frequencies_hz: Vec<f64>,
    /// Complex response, one per frequency.
    pub values: Vec<C64>,
}

impl ModelCurve {
    /// The model's response for `dataset`'s input and quantity, normalised as the dataset is. The FRF grid
    /// should be fine (the validation grid is 0.01 Hz): between grid points the response is interpolated.
    pub fn for_dataset(frf: &Frf, dataset: &Dataset) -> Result<ModelCurve, CompareError> {
        let h = frf.find(&dataset.input, &dataset.quantity).ok_or_else(|| {
            // The quantities of the same kind (T_, AM_, DPMI_): the likely intended ones.
            let family = dataset.quantity.family;
            let similar: Vec<&str> = frf
                .quantities
                .iter()
                .filter(|q| q.id.family == family)
                .map(|q| q.name.as_str())
                .collect();
            CompareError::MissingQuantity {
                quantity: dataset.quantity.to_string(),
                input: dataset.input.to_string(),
                inputs: frf
                    .input_ids
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(", "),
                similar: similar.join(", "),
                kind: family.prefix().to_string(),
            }
        })?;
        let curve = ModelCurve {
            frequencies_hz: frf.frequencies_hz.clone(),
            values: h.to_vec(),
        };
        if !dataset.normalised {
            return Ok(curve);
        }
        let n = curve
            .at(NORMALISATION_HZ)
            .ok_or(CompareError::NoNormalisationPoint)?;
        Ok(ModelCurve {
            values: curve.values.iter().map(|v| v / n).collect(),
            ..curve
        })
    }

    /// The response times `factor` (a real scale, e.g. a body-mass ratio).
    pub fn scaled(&self, factor: f64) -> ModelCurve {
        ModelCurve {
            frequencies_hz: self.frequencies_hz.clone(),
            values: self.values.iter().map(|v| v * factor).collect(),
        }
    }

    /// The response at `f` (linear interpolation of the complex values); None outside the grid.
    pub fn at(&self, f: f64) -> Option<C64> {
        let fs = &self.frequencies_hz;
        let (first, last) = (*fs.first()?, *fs.last()?);
        if !(first..=last).contains(&f) {
            return None;
        }
        if fs.len() == 1 {
            return Some(self.values[0]);
        }
        let i = fs.partition_point(|&x| x <= f).clamp(1, fs.len() - 1);
        let t = (f - fs[i - 1]) / (fs[i] - fs[i - 1]);
        Some(self.values[i - 1] + (self.values[i] - self.values[i - 1]) * t)
    }
}

/// How a model curve compares with a dataset, on the data points inside the model's frequency range.
/// Errors are model minus data; magnitudes are in the quantity's unit (kg for AM; none for T or a
/// normalised AM). Definitions in docs/validation.md.
#[derive(Debug, Clone, Serialize)]
pub struct CurveMetrics {
    /// Data points compared.
    pub points: usize,
    /// Data points outside the model's frequency range, not compared.
    pub excluded: usize,
    /// √(mean (|H(f_i)| − m_i)²).
    pub rms_error: f64,
    /// rms_error / √(mean m_i²).
    pub relative_rms_error: f64,
    /// Coefficient of determination 1 − Σ(|H(f_i)| − m_i)² / Σ(m_i − m̄)² (1 = identical; NaN for flat data).
    pub goodness_of_fit: f64,
    /// Peak frequency of the data (Hz).
    pub data_peak_hz: f64,
    /// Peak magnitude of the data.
    pub data_peak_magnitude: f64,
    /// Peak frequency of the model (Hz), found the same way on the data frequencies.
    pub model_peak_hz: f64,
    /// Peak magnitude of the model.
    pub model_peak_magnitude: f64,
    /// model_peak_hz − data_peak_hz.
    pub peak_frequency_error_hz: f64,
    /// model_peak_magnitude − data_peak_magnitude.
    pub peak_magnitude_error: f64,
    /// Whether a peak is at the first or last compared point (no interior peak).
    pub peak_at_edge: bool,
    /// √(mean Δφ_i²), Δφ the phase difference wrapped to (−180°, 180°], when the data have phase.
    pub phase_rms_error_deg: Option<f64>,
    /// Share of the compared points at which lower_i ≤ |H(f_i)| ≤ upper_i, when the data have a range.
    pub within_range_fraction: Option<f64>,
}

/// A comparison of an apparent mass in kg with the model scaled by the subjects' mean body mass over
/// the model's total mass: what remains of the error when the body is as heavy as the subjects were.
/// Reported beside the raw comparison, never instead of it.
#[derive(Debug, Clone, Serialize)]
pub struct MassScaled {
    /// The subjects' mean body mass (kg), from the sidecar.
    pub body_mass_kg: f64,
    /// The model's total mass (kg).
    pub model_mass_kg: f64,
    /// body_mass_kg / model_mass_kg, the factor on the model's response.
    pub factor: f64,
    /// The metrics of the scaled model (peak frequencies are those of the raw comparison).
    pub metrics: CurveMetrics,
}

/// Why a dataset cannot be compared with a model curve.
#[derive(Debug, Clone, thiserror::Error)]
pub enum CompareError {
    /// The model's FRF lacks the dataset's quantity or input.
    #[error("the model has no `{quantity}` for input `{input}` (its inputs: {inputs}; its {kind}_ quantities: {similar})")]
    MissingQuantity {
        /// The dataset's quantity.
        quantity: String,
        /// The dataset's input.
        input: String,
        /// The model's inputs, comma-separated.
        inputs: String,
        /// The quantity's kind (`T`, `AM`, `DPMI`).
        kind: String,
        /// The model's quantities of that kind, comma-separated.
        similar: String,
    },
    /// The model's grid does not reach the normalisation frequency.
    #[error("the model's frequency grid does not reach {NORMALISATION_HZ} Hz, where the AM is normalised")]
    NoNormalisationPoint,
    /// Too few data points fall inside the model's frequency range.
    #[error("only {inside} of {total} data points lie inside the model's {from}-{to} Hz range; at least {MIN_POINTS} are needed")]
    TooFewPoints {
        /// Points inside.
        inside: usize,
        /// All points.
        total: usize,
        /// Model range start (Hz).
        from: f64,
        /// Model range end (Hz).
        to: f64,
    },
}

/// Compares `dataset` with `model` (normalised as the dataset is: see [`ModelCurve::for_dataset`]) at the
/// data frequencies inside the model's range.
pub fn compare(dataset: &Dataset, model: &ModelCurve) -> Result<CurveMetrics, CompareError> {
    let inside: Vec<(usize, C64)> = (0..dataset.freqs.len())
        .filter_map(|i| model.at(dataset.freqs[i]).map(|h| (i, h)))
        .collect();
    let total = dataset.freqs.len();
    if inside.len() < MIN_POINTS {
        return Err(CompareError::TooFewPoints {
            inside: inside.len(),
            total,
            from: model.frequencies_hz.first().copied().unwrap_or(f64::NAN),
            to: model.frequencies_hz.last().copied().unwrap_or(f64::NAN),
        });
    }
    let n = inside.len() as f64;
    let f: Vec<f64> = inside.iter().map(|&(i, _)| dataset.freqs[i]).collect();
    let m: Vec<f64> = inside.iter().map(|&(i, _)| dataset.magnitude[i]).collect();
    let h: Vec<f64> = inside.iter().map(|(_, h)| h.norm()).collect();
    let ss_res: f64 = h.iter().zip(&m).map(|(h, m)| (h - m).powi(2)).sum();
    let mean = m.iter().sum::<f64>() / n;
    let ss_tot: f64 = m.iter().map(|m| (m - mean).powi(2)).sum();
    let rms_error = (ss_res / n).sqrt();
    let (data_peak_hz, data_peak_magnitude, edge_d) = parabolic_peak(&f, &m);
    let (model_peak_hz, model_peak_magnitude, edge_m) = parabolic_peak(&f, &h);
    let phase_rms_error_deg = dataset.phase_deg.as_ref().map(|p| {
        let s: f64 = inside
            .iter()
            .map(|&(i, h)| {
                let d = h.arg().to_degrees() - p[i];
                // Wrapped to (−180°, 180°]: unwrapping conventions differ between papers and the model.
                let w = d - 360.0 * ((d - 180.0) / 360.0).ceil();
                w * w
            })
            .sum();
        (s / n).sqrt()
    });
    let within_range_fraction = dataset.range.as_ref().map(|r| {
        let within = inside
            .iter()
            .zip(&h)
            .filter(|((i, _), h)| r.lower[*i] <= **h && **h <= r.upper[*i])
            .count();
        within as f64 / n
    });
    Ok(CurveMetrics {
        points: inside.len(),
        excluded: total - inside.len(),
        rms_error,
        relative_rms_error: rms_error / (m.iter().map(|m| m * m).sum::<f64>() / n).sqrt(),
        goodness_of_fit: if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            f64::NAN
        },
        data_peak_hz,
        data_peak_magnitude,
        model_peak_hz,
        model_peak_magnitude,
        peak_frequency_error_hz: model_peak_hz - data_peak_hz,
        peak_magnitude_error: model_peak_magnitude - data_peak_magnitude,
        peak_at_edge: edge_d || edge_m,
        phase_rms_error_deg,
        within_range_fraction,
    })
}

/// Whether `dataset` is compared mass-scaled too: an apparent mass in kg (not normalised) whose sidecar
/// states the subjects' mean body mass.
pub fn is_mass_scalable(dataset: &Dataset) -> bool {
    dataset.body_mass_kg.is_some()
        && dataset.quantity.family == Family::ApparentMass
        && !dataset.normalised
}

/// The comparison of `dataset` with `model` scaled by `body_mass_kg / model_mass_kg` (see [`MassScaled`]);
/// None when the dataset is not mass-scalable ([`is_mass_scalable`]) or the model has no mass.
pub fn compare_mass_scaled(
    dataset: &Dataset,
    model: &ModelCurve,
    model_mass_kg: f64,
) -> Result<Option<MassScaled>, CompareError> {
    let Some(body_mass_kg) = dataset.body_mass_kg.filter(|_| is_mass_scalable(dataset)) else {
        return Ok(None);
    };
    if !(model_mass_kg.is_finite() && model_mass_kg > 0.0) {
        return Ok(None);
    }
    let factor = body_mass_kg / model_mass_kg;
    Ok(Some(MassScaled {
        body_mass_kg,
        model_mass_kg,
        factor,
        metrics: compare(dataset, &model.scaled(factor))?,
    }))
}

/// The file stems of the datasets a posture file says it was fitted to: every `dataset:<path>` in its
/// comments, as `seatdyn fit` writes them (its provenance header lists the targets, each fitted value's
/// note names them; docs/fit.md), except on the `command:` line (whose arguments run on after the path).
/// The path ends at ` (`, `, ` or the end of the line.
pub fn fitted_dataset_stems(posture_text: &str) -> Vec<String> {
    let mut stems: Vec<String> = Vec::new();
    for line in posture_text.lines() {
        let Some((_, comment)) = line.split_once('#') else {
            continue;
        };
        if comment.trim_start().starts_with("command:") {
            continue;
        }
        for (at, _) in comment.match_indices("dataset:") {
            let rest = &comment[at + "dataset:".len()..];
            let end = [" (", ", "]
                .iter()
                .filter_map(|t| rest.find(t))
                .min()
                .unwrap_or(rest.len());
            let stem = Path::new(rest[..end].trim())
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned());
            if let Some(stem) = stem.filter(|s| !s.is_empty() && !stems.contains(s)) {
                stems.push(stem);
            }
        }
    }
    stems
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_provenance_names_the_datasets_by_file_stem() {
        // As `seatdyn fit` writes it: the command line (skipped), the target list, a value's note.
        let text =
            "# command: seatdyn fit p.yaml --target dataset:cmd.csv --param x=1:2 -o out.yaml\n\
                    #   dataset:curves/kg 98 normal.csv (weight 2): residuals +1e-2\n\
                    #   am_static (weight 1): residuals +1e-3\n\
                    schema: 1\n\
                    a: { stiffness: 1e4 }  # stiffness fitted by seatdyn fit against am_static, \
                    dataset:/abs/wang.csv, dataset:curves/kg 98 normal.csv (was 2e4)\n\
                    name: no-comment-dataset:here\n";
        assert_eq!(fitted_dataset_stems(text), ["kg 98 normal", "wang"]);
        assert!(fitted_dataset_stems("schema: 1\n# fitted to am_static\n").is_empty());
    }

    #[test]
    fn interpolation_is_exact_at_nodes_and_absent_outside() {
        let c = ModelCurve {
            frequencies_hz: vec![1.0, 2.0, 3.0],
            values: vec![C64::new(1.0, 0.0), C64::new(3.0, 1.0), C64::new(5.0, 0.0)],
        };
        assert_eq!(c.at(2.0), Some(C64::new(3.0, 1.0)));
        assert_eq!(c.at(3.0), Some(C64::new(5.0, 0.0)));
        assert_eq!(c.at(1.5), Some(C64::new(2.0, 0.5)));
        assert_eq!(c.at(0.5), None);
    }
}
