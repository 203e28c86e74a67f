//! Headless validation of a posture's linear model against the feature-level biodynamic targets of
//! `data/biodynamics/targets.yaml` (see docs/validation.md). Every check reports what the model gives,
//! the target and pass or fail; checks that need postures or models that do not exist yet are reported as
//! not applicable, never as passed.

use serde::{Deserialize, Serialize};

use super::datasets::{
    compare, compare_mass_scaled, fitted_dataset_stems, CurveMetrics, Dataset, MassScaled,
    ModelCurve,
};
use super::one_dof::fit_1dof;
use super::targets::{TargetError, Targets};
use crate::analysis::linear::eigen::C64;
use crate::analysis::{linearise, Frf, FrfError, FrfPlan, LinearModel, Linearised, Method};
use crate::mechanics::System;
use crate::model::{InputId, QuantityId};

/// The outcome of one check on one posture.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CheckResult {
    /// Target id (`am_principal_resonance`, …), as in targets.yaml.
    pub id: String,
    /// Posture name (the posture file's `name`); `*` for checks across postures.
    pub posture: String,
    /// What was measured, with its unit.
    pub quantity: String,
    /// The measured value (NaN when not applicable).
    pub measured: f64,
    /// The target, as text.
    pub target: String,
    /// Whether the check was computed (false: it needs postures or a model that are missing).
    pub applicable: bool,
    /// Pass (always false when not applicable).
    pub passed: bool,
    /// Details: secondary values, why it failed or why it is not applicable.
    pub note: String,
}

/// The fine grid of the checks: 0.5 to 20 Hz in 0.01 Hz steps.
pub fn grid() -> Vec<f64> {
    (0..=1950).map(|i| 0.5 + 0.01 * i as f64).collect()
}

/// Frequency of the largest magnitude, with a note when it sits on the edge of the grid or when another
/// peak comes within 1 % of it (a pick decided by a fraction of a per cent is no peak to trust).
fn peak(freqs: &[f64], h: &[C64]) -> (f64, f64, String) {
    let mag: Vec<f64> = h.iter().map(|z| z.norm()).collect();
    let (i, m) = mag
        .iter()
        .copied()
        .enumerate()
        .fold(
            (0, f64::NEG_INFINITY),
            |a, (i, m)| if m > a.1 { (i, m) } else { a },
        );
    if i == 0 || i + 1 == freqs.len() {
        return (
            freqs[i],
            m,
            "(the maximum is at the edge of the grid: no interior peak)".to_string(),
        );
    }
    // Another local maximum within 1 % of this one and more than 0.3 Hz away: the pick is a near-tie.
    let rival = (1..mag.len() - 1)
        .filter(|&j| mag[j] >= mag[j - 1] && mag[j] >= mag[j + 1])
        .filter(|&j| j != i && (freqs[j] - freqs[i]).abs() > 0.3 && mag[j] >= 0.99 * m)
        .max_by(|&a, &b| mag[a].total_cmp(&mag[b]));
    let note = match rival {
        Some(j) => format!(
            "(near-tie: another peak at {:.2} Hz is within {:.2} % of it)",
            freqs[j],
            100.0 * (1.0 - mag[j] / m)
        ),
        None => String::new(),
    };
    (freqs[i], m, note)
}

fn result(id: &str, posture: &str, quantity: &str, measured: f64, target: &str) -> CheckResult {
    CheckResult {
        id: id.into(),
        posture: posture.into(),
        quantity: quantity.into(),
        measured,
        target: target.into(),
        applicable: true,
        passed: false,
        note: String::new(),
    }
}

/// Why a posture has no linear response on the check grid.
#[derive(Debug, Clone, thiserror::Error)]
#[error("no frequency response: {0}")]
pub struct NoResponse(pub FrfError);

/// A posture's linear response on the check grid, computed once and shared by the checks, the plots and
/// the dataset comparisons.
#[derive(Debug, Clone)]
pub struct PostureResponse {
    /// Posture name (the posture file's `name`).
    pub name: String,
    /// The grid ([`grid`]).
    pub frequencies_hz: Vec<f64>,
    /// FRFs to every input of the model, or why there are none.
    pub frf: Result<Frf, NoResponse>,
    /// Static seat-pan load / g (kg), when the posture has a `seat_pan`.
    pub static_seat_pan_kg: Option<f64>,
    /// The model's total mass (kg).
    pub total_mass_kg: f64,
    /// File stems of the datasets the posture file's fit provenance names (`dataset:<path>` in its
    /// comments, as `seatdyn fit` writes them); read by [`posture_response`] only, empty otherwise.
    pub fitted_datasets: Vec<String>,
}

impl PostureResponse {
    /// The response named `quantity` to `input`, when the FRF exists and has it.
    pub fn get(&self, input: &InputId, quantity: &QuantityId) -> Option<&[C64]> {
        self.frf.as_ref().ok()?.find(input, quantity)
    }
}

/// Linearises `sys` about its equilibrium and computes its FRFs to every input on [`grid`]; reads the
/// datasets its posture file says it was fitted to (none when the file cannot be read back).
pub fn posture_response(sys: &System) -> PostureResponse {
    let lin = linearise(sys);
    validation_response(sys, &lin, FrfPlan::new(&lin, Method::Auto).as_ref())
}

/// [`posture_response`] of a system linearised and checked stable already (validate's postures: one
/// linearisation and one decomposition for both).
pub fn linearised_response(l: &Linearised) -> PostureResponse {
    validation_response(&l.sys, &l.lin, l.plan.as_ref())
}

fn validation_response(
    sys: &System,
    lin: &LinearModel,
    plan: Result<&FrfPlan, &FrfError>,
) -> PostureResponse {
    let inputs: Vec<usize> = (0..sys.model.inputs.len()).collect();
    let mut r = posture_response_of(sys, lin, plan, &grid(), &inputs);
    if let Ok(text) = std::fs::read_to_string(&sys.model.posture_file) {
        r.fitted_datasets = fitted_dataset_stems(&text);
    }
    r
}

/// The response of `sys` from its linear model and FRF plan, on `freqs` (which must start at 0.5 Hz:
/// the checks read the first point) for the model inputs `inputs` (the checks need `seat:z`; batches
/// compute only that).
pub fn posture_response_of(
    sys: &System,
    lin: &LinearModel,
    plan: Result<&FrfPlan, &FrfError>,
    freqs: &[f64],
    inputs: &[usize],
) -> PostureResponse {
    let frf = plan
        .map_err(Clone::clone)
        .and_then(|p| p.evaluate(&sys.model, lin, freqs, inputs))
        .map_err(NoResponse);
    let static_seat_pan_kg = sys
        .model
        .find_support("seat_pan")
        .map(|p| lin.static_forces[p][1] / sys.model.gravity);
    PostureResponse {
        name: sys.model.name.clone(),
        frequencies_hz: freqs.to_vec(),
        frf,
        static_seat_pan_kg,
        total_mass_kg: sys.model.total_mass(),
        fitted_datasets: Vec::new(),
    }
}

/// Every single-posture check on `sys` (linear model, input `seat:z`, grid 0.5–20 Hz).
pub fn validate_posture(sys: &System) -> Vec<CheckResult> {
    posture_checks(&posture_response(sys))
}

/// What a single-posture check reads: the posture's response under `seat:z` and the targets.
pub struct CheckInput<'a> {
    /// Posture name.
    pub posture: &'a str,
    /// The check grid (Hz, from 0.5 Hz).
    pub freqs: &'a [f64],
    /// The FRFs, which hold input `seat:z`.
    pub frf: &'a Frf,
    /// Static seat-pan load / g (kg), when the posture has a `seat_pan`.
    pub static_seat_pan_kg: Option<f64>,
    /// The targets (normally [`Targets::shipped`]).
    pub targets: &'a Targets,
}

impl CheckInput<'_> {
    fn seat_z(&self, quantity: &QuantityId) -> Option<&[C64]> {
        self.frf.find(&InputId::SEAT_Z, quantity)
    }
}

/// A single-posture check: its result row from the posture's response, or why its target is unusable.
pub type PostureCheck = fn(&CheckInput) -> Result<CheckResult, TargetError>;

/// The single-posture checks by target id, in report order. `cross_axis_am_reported` is informational and
/// has no entry in targets.yaml.
pub const POSTURE_CHECKS: [(&str, PostureCheck); 6] = [
    ("am_principal_resonance", am_principal_resonance),
    ("stht_principal_resonance", stht_principal_resonance),
    ("static_apparent_mass", static_apparent_mass),
    ("no_low_frequency_am_peak", no_low_frequency_am_peak),
    ("am_normalised_1dof", am_normalised_1dof),
    ("cross_axis_am_reported", cross_axis_am_reported),
];

/// Every single-posture check on a computed response, against the shipped targets.
pub fn posture_checks(resp: &PostureResponse) -> Vec<CheckResult> {
    posture_checks_against(resp, Targets::shipped())
}

/// Every single-posture check on a computed response against `targets`. A check whose target entry is
/// unusable fails with the reason in its note.
pub fn posture_checks_against(resp: &PostureResponse, targets: &Targets) -> Vec<CheckResult> {
    let name = resp.name.as_str();
    let fail_all = |why: &str| {
        POSTURE_CHECKS
            .iter()
            .map(|(id, _)| CheckResult {
                note: why.to_string(),
                ..result(id, name, "", f64::NAN, "")
            })
            .collect::<Vec<_>>()
    };
    let frf = match &resp.frf {
        Ok(f) => f,
        Err(e) => return fail_all(&e.to_string()),
    };
    if !frf.input_ids.contains(&InputId::SEAT_Z) {
        return fail_all("the posture has no input `seat:z`");
    }
    let input = CheckInput {
        posture: name,
        freqs: &resp.frequencies_hz,
        frf,
        static_seat_pan_kg: resp.static_seat_pan_kg,
        targets,
    };
    POSTURE_CHECKS
        .iter()
        .map(|(id, check)| {
            check(&input)
                .map(|r| judged(r, targets))
                .unwrap_or_else(|e| CheckResult {
                    note: e.to_string(),
                    ..result(id, name, "", f64::NAN, "")
                })
        })
        .collect()
}

/// A check whose target names the postures of its data's condition (`judged_on`) judges only those:
/// on any other posture it reports its value as information (passed when it could be computed), as a
/// curve dataset does for the postures its acceptance does not name.
fn judged(mut r: CheckResult, targets: &Targets) -> CheckResult {
    let Some(postures) = targets.get(&r.id).ok().and_then(|e| e.judged_on.as_ref()) else {
        return r;
    };
    r.target = format!("{} (judged for {} only)", r.target, postures.join(", "));
    if r.applicable && !targets.judges(&r.id, &r.posture) {
        r.passed = r.measured.is_finite();
        r.note = format!(
            "informational: the data's condition is not this posture's; {}",
            r.note
        );
    }
    r
}

/// `lo-hi Hz`, as the reports write a band.
fn band_text(b: [f64; 2]) -> String {
    format!("{:.1}-{:.1} Hz", b[0], b[1])
}

/// A resonance check: the peak of `quantity` under seat:z lies in the target's band.
fn resonance_in_band(
    c: &CheckInput,
    id: &str,
    quantity: &QuantityId,
    described: &str,
    magnitude: impl Fn(f64) -> String,
    missing: &str,
) -> Result<CheckResult, TargetError> {
    let band = c.targets.band_hz(id)?;
    let mut r = result(id, c.posture, described, f64::NAN, &band_text(band));
    match c.seat_z(quantity) {
        Some(h) => {
            let (f, m, note) = peak(c.freqs, h);
            r.measured = f;
            r.passed = (band[0]..=band[1]).contains(&f);
            r.note = format!("{} {note}", magnitude(m)).trim().to_string();
        }
        None => r.note = missing.into(),
    }
    Ok(r)
}

const NO_SEAT_PAN: &str = "the posture has no `seat_pan` support";

fn am_principal_resonance(c: &CheckInput) -> Result<CheckResult, TargetError> {
    resonance_in_band(
        c,
        "am_principal_resonance",
        &QuantityId::AM_SEAT_PAN_Z,
        "frequency of the |AM_seat_pan_z| peak (Hz)",
        |m| format!("peak |AM| {m:.2} kg"),
        NO_SEAT_PAN,
    )
}

fn stht_principal_resonance(c: &CheckInput) -> Result<CheckResult, TargetError> {
    resonance_in_band(
        c,
        "stht_principal_resonance",
        &QuantityId::T_HEAD_Z,
        "frequency of the |T_head_z| peak (Hz)",
        |m| format!("peak |T| {m:.3}"),
        "the posture has no `head` sensor",
    )
}

fn static_apparent_mass(c: &CheckInput) -> Result<CheckResult, TargetError> {
    let id = "static_apparent_mass";
    let tol = c.targets.relative_tolerance(id)?;
    let pct = 100.0 * tol;
    let mut r = result(
        id,
        c.posture,
        "|AM_seat_pan_z(0.5 Hz)| (kg)",
        f64::NAN,
        &format!("seat-pan static load / g, within {pct:.0} % (tolerance ours)"),
    );
    match (c.seat_z(&QuantityId::AM_SEAT_PAN_Z), c.static_seat_pan_kg) {
        (Some(h), Some(static_kg)) => {
            r.measured = h[0].norm();
            r.target = format!("{static_kg:.3} kg = seat-pan load / g, ±{pct:.0} % (ours)");
            let rel = (r.measured - static_kg) / static_kg;
            r.passed = rel.abs() <= tol;
            r.note = format!(
                "static seat-pan load / g = {static_kg:.3} kg; difference {:+.1} %",
                100.0 * rel
            );
        }
        _ => r.note = NO_SEAT_PAN.into(),
    }
    Ok(r)
}

/// No apparent-mass peak inside the target's low band: a seated body has no rigid-body-like rocking mode
/// in its vertical apparent mass. A peak is a local maximum of |AM_seat_pan_z| (the first grid point counts:
/// the AM then falls from the static mass) followed by a dip deeper than the target's `max_dip` share of
/// it before |AM| climbs back; measured mean curves dip by a few per cent (targets.yaml).
fn no_low_frequency_am_peak(c: &CheckInput) -> Result<CheckResult, TargetError> {
    let id = "no_low_frequency_am_peak";
    let band = c.targets.band_hz(id)?;
    let tol = c.targets.relative_tolerance(id)?;
    let mut r = result(
        id,
        c.posture,
        "largest dip after a local maximum of |AM_seat_pan_z| in the band, share of the maximum",
        f64::NAN,
        &format!(
            "no peak in {} (a dip of at most {:.0} %, ours)",
            band_text(band),
            100.0 * tol
        ),
    );
    let Some(h) = c.seat_z(&QuantityId::AM_SEAT_PAN_Z) else {
        r.note = NO_SEAT_PAN.into();
        return Ok(r);
    };
    let mag: Vec<f64> = h.iter().map(|z| z.norm()).collect();
    let (dip, at) = deepest_dip(c.freqs, &mag, band);
    r.measured = dip;
    r.passed = dip <= tol;
    r.note = match at {
        Some(i) => format!(
            "|AM| {:.2} kg at {:.2} Hz, then {:.1} % lower before rising",
            mag[i],
            c.freqs[i],
            100.0 * dip
        ),
        None => format!("|AM| never falls in {}", band_text(band)),
    };
    Ok(r)
}

/// The deepest relative fall of `mag` after a local maximum at a frequency inside `band`, measured to the
/// lowest value before `mag` regains the maximum (or the grid ends): (share, index of the maximum).
fn deepest_dip(freqs: &[f64], mag: &[f64], band: [f64; 2]) -> (f64, Option<usize>) {
    let mut best = (0.0, None);
    for i in 0..mag.len().saturating_sub(1) {
        let is_max = mag[i] > mag[i + 1] && (i == 0 || mag[i] >= mag[i - 1]);
        if !is_max || !(band[0]..=band[1]).contains(&freqs[i]) {
            continue;
        }
        let low = mag[i + 1..]
            .iter()
            .take_while(|&&m| m < mag[i])
            .copied()
            .fold(f64::INFINITY, f64::min);
        let dip = 1.0 - low / mag[i];
        if dip > best.0 {
            best = (dip, Some(i));
        }
    }
    best
}

fn am_normalised_1dof(c: &CheckInput) -> Result<CheckResult, TargetError> {
    let t = c.targets.one_dof()?;
    let mut r = result(
        "am_normalised_1dof",
        c.posture,
        "natural frequency f0 of the 1-DoF fit to the normalised AM (Hz)",
        f64::NAN,
        &format!(
            "f0 {:?} ± {:?} Hz, zeta {:?} ± {:?}, fit rms ≤ {:?} (ours)",
            t.f0_hz, t.f0_tolerance_hz, t.zeta, t.zeta_tolerance, t.max_fit_rms
        ),
    );
    let Some(h) = c.seat_z(&QuantityId::AM_SEAT_PAN_Z) else {
        r.note = NO_SEAT_PAN.into();
        return Ok(r);
    };
    let n: Vec<C64> = h.iter().map(|z| z / h[0]).collect();
    let fit = fit_1dof(c.freqs, &n);
    r.measured = fit.f0_hz;
    // f0 and zeta of a 1-DoF model mean something only when it describes the curve: the r.m.s. of the
    // complex residual of the normalised AM must stay below the target's limit (10 % of the static value).
    let rms = (fit.residual / c.freqs.len() as f64).sqrt();
    r.passed = (fit.f0_hz - t.f0_hz).abs() <= t.f0_tolerance_hz
        && (fit.zeta - t.zeta).abs() <= t.zeta_tolerance
        && rms <= t.max_fit_rms;
    r.note = format!(
        "zeta = {:.4}; m1/(m0+m1) = {:.3}; fit rms residual {rms:.3} (sum |e|^2 = {:.3e})",
        fit.zeta, fit.suspended_share, fit.residual
    );
    Ok(r)
}

fn cross_axis_am_reported(c: &CheckInput) -> Result<CheckResult, TargetError> {
    let mut r = result(
        "cross_axis_am_reported",
        c.posture,
        "peak |AM_seat_pan_x| under seat:z (kg)",
        f64::NAN,
        "reported (informational)",
    );
    let nan = vec![C64::new(f64::NAN, f64::NAN); c.freqs.len()];
    let hx = c.seat_z(&QuantityId::AM_SEAT_PAN_X).unwrap_or(&nan);
    let (f, m, _) = peak(c.freqs, hx);
    r.measured = m;
    r.passed = m.is_finite();
    r.note = format!("at {f:.2} Hz");
    Ok(r)
}

/// The comparisons across postures, from the single-posture results `single` (reported as not applicable
/// when the postures they need are missing). Magnitude softening needs a time simulation: see
/// `validation::softening::softening_check`.
pub fn cross_posture_checks(single: &[CheckResult]) -> Vec<CheckResult> {
    let t = Targets::shipped();
    let mut out: Vec<CheckResult> = CROSS_POSTURE_CHECKS
        .iter()
        .map(|id| higher_resonance(single, id, t))
        .collect();
    out.push(resonance_shift(single, "backrest_angle_effect", t));
    out
}

/// The comparisons across postures, by target id: the AM resonance of the entry's `higher` posture
/// exceeds that of its `lower` one.
pub const CROSS_POSTURE_CHECKS: [&str; 3] = [
    "backrest_raises_resonance",
    "erect_raises_resonance",
    "hands_in_lap_raises_resonance",
];

/// The AM resonance of posture `name` among the single-posture results.
fn am_peak(single: &[CheckResult], name: &str) -> Option<f64> {
    single
        .iter()
        .find(|r| r.id == "am_principal_resonance" && r.posture == name)
        .map(|r| r.measured)
}

/// The shift of the AM resonance from the entry's `lower` posture to its `higher` one, against the
/// data's shift (`value_hz`) and the accepted range (`acceptance.shift_hz`, ours).
fn resonance_shift(single: &[CheckResult], id: &str, targets: &Targets) -> CheckResult {
    let entry = (|| {
        let e = targets.get(id)?;
        let pair = targets.postures(id)?;
        let data = e.value_hz.ok_or(TargetError::Missing {
            id: id.into(),
            field: "value_hz",
        })?;
        let range = e.acceptance.shift_hz.ok_or(TargetError::Missing {
            id: id.into(),
            field: "shift_hz",
        })?;
        Ok::<_, TargetError>((pair, data, range))
    })();
    let (pair, data, range) = match entry {
        Ok(x) => x,
        Err(e) => {
            return CheckResult {
                note: e.to_string(),
                ..result(id, "*", "", f64::NAN, "")
            }
        }
    };
    let (higher, lower) = (pair.higher.as_str(), pair.lower.as_str());
    let mut r = result(
        id,
        "*",
        &format!("AM resonance of {higher} minus that of {lower} (Hz)"),
        f64::NAN,
        &format!(
            "{:+.1} to {:+.1} Hz (ours; the data's shift {data:+.2} Hz)",
            range[0], range[1]
        ),
    );
    match (am_peak(single, higher), am_peak(single, lower)) {
        (Some(a), Some(b)) => {
            r.measured = a - b;
            r.passed = (range[0]..=range[1]).contains(&r.measured);
            r.note = format!(
                "{higher}: {a:.2} Hz, {lower}: {b:.2} Hz; the data's shift {data:+.2} Hz, model minus data {:+.2} Hz",
                r.measured - data
            );
        }
        _ => {
            r.applicable = false;
            r.note = format!("not applicable (needs postures {higher} and {lower})");
        }
    }
    r
}

fn higher_resonance(single: &[CheckResult], id: &str, targets: &Targets) -> CheckResult {
    let pair = match targets.postures(id) {
        Ok(p) => p,
        Err(e) => {
            return CheckResult {
                note: e.to_string(),
                ..result(id, "*", "", f64::NAN, "")
            }
        }
    };
    let (higher, lower) = (pair.higher.as_str(), pair.lower.as_str());
    let am_peak = |posture: &str| am_peak(single, posture);
    let mut r = result(
        id,
        "*",
        &format!("AM resonance of {higher} minus that of {lower} (Hz)"),
        f64::NAN,
        "> 0 Hz",
    );
    match (am_peak(higher), am_peak(lower)) {
        (Some(a), Some(b)) => {
            r.measured = a - b;
            r.passed = a > b;
            r.note = format!("{higher}: {a:.2} Hz, {lower}: {b:.2} Hz");
        }
        _ => {
            r.applicable = false;
            r.note = format!("not applicable (needs postures {higher} and {lower})");
        }
    }
    r
}

/// Whether a dataset was used to fit the posture it is compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FitUse {
    /// Not used to fit the posture: the comparison is independent evidence.
    HeldOut,
    /// The sidecar's `fitted` names the posture.
    Sidecar,
    /// The posture file's fit provenance (`seatdyn fit`) names the dataset.
    FitProvenance,
}

impl FitUse {
    /// Whether the dataset was used to fit the posture.
    pub fn fitted(self) -> bool {
        self != FitUse::HeldOut
    }

    /// How the report states it.
    pub fn describe(self) -> &'static str {
        match self {
            FitUse::HeldOut => "held out",
            FitUse::Sidecar => "fitted (sidecar)",
            FitUse::FitProvenance => "fitted (the posture's fit provenance)",
        }
    }

    /// Whether `dataset` was used to fit `resp`'s posture: by its sidecar, or by the posture file's fit
    /// provenance (matched by the dataset's file stem).
    pub fn of(dataset: &Dataset, resp: &PostureResponse) -> FitUse {
        if dataset.fitted.contains(&resp.name) {
            FitUse::Sidecar
        } else if resp.fitted_datasets.contains(&dataset.stem()) {
            FitUse::FitProvenance
        } else {
            FitUse::HeldOut
        }
    }
}

/// One dataset compared with one posture's model (or, when none of its postures is in the run, the row
/// saying so): the result row, and the metrics and model curve when the comparison could be made (for
/// `curves.csv` and the plots).
#[derive(Debug, Clone)]
pub struct CurveComparison {
    /// The dataset.
    pub dataset: Dataset,
    /// Its result row (id `curve:<file stem>`, the posture compared).
    pub check: CheckResult,
    /// Whether the dataset was used to fit the posture; None when no posture of the dataset was loaded.
    pub fit_use: Option<FitUse>,
    /// The metrics, when computed.
    pub metrics: Option<CurveMetrics>,
    /// The metrics of the model scaled to the subjects' body mass, for an apparent mass in kg whose
    /// sidecar states `body_mass_kg`.
    pub scaled: Option<MassScaled>,
    /// The model curve it was compared with, normalised as the dataset is.
    pub model: Option<ModelCurve>,
}

impl CurveComparison {
    /// Whether a posture of the run was compared (false: none of the dataset's postures was loaded).
    pub fn compared(&self) -> bool {
        self.fit_use.is_some()
    }
}

/// Compares every dataset with the response of each of its postures that is among `responses` (in the
/// sidecar's order). A dataset none of whose postures is loaded gives one row, not applicable ("not
/// compared"); a comparison that cannot be made (the model lacks the quantity, no data in the model's
/// range) fails; otherwise it passes when the sidecar's acceptance criteria hold, and is informational
/// (reported as passed) when the sidecar states none.
pub fn dataset_checks(responses: &[PostureResponse], datasets: &[Dataset]) -> Vec<CurveComparison> {
    let mut out = Vec::new();
    for d in datasets {
        let paired: Vec<&PostureResponse> = d
            .postures
            .iter()
            .filter_map(|p| responses.iter().find(|r| &r.name == p))
            .collect();
        if paired.is_empty() {
            let mut r = curve_result(d, &d.postures.join(", "));
            let names: Vec<&str> = responses.iter().map(|p| p.name.as_str()).collect();
            r.applicable = false;
            r.note = format!(
                "not compared: none of its postures ({}) is among the loaded postures ({})",
                d.postures.join(", "),
                names.join(", ")
            );
            out.push(CurveComparison {
                dataset: d.clone(),
                check: r,
                fit_use: None,
                metrics: None,
                scaled: None,
                model: None,
            });
        }
        out.extend(paired.into_iter().map(|resp| compare_curve(d, resp)));
    }
    out
}

/// The result row of `d` on `posture`, before the comparison (NaN, not passed).
fn curve_result(d: &Dataset, posture: &str) -> CheckResult {
    let q = format!(
        "r.m.s. error of |{}|{} ({})",
        d.quantity,
        if d.normalised {
            " normalised at 0.5 Hz"
        } else {
            ""
        },
        d.quantity.unit(d.normalised)
    );
    let target = if d.acceptance.is_empty() {
        "informational (the sidecar states no acceptance criterion)".to_string()
    } else {
        acceptance_text(d)
    };
    result(
        &format!("curve:{}", d.stem()),
        posture,
        &q,
        f64::NAN,
        &target,
    )
}

/// `d` compared with the response of one of its postures.
fn compare_curve(d: &Dataset, resp: &PostureResponse) -> CurveComparison {
    let mut r = curve_result(d, &resp.name);
    let fit_use = FitUse::of(d, resp);
    let compared = match &resp.frf {
        Ok(frf) => ModelCurve::for_dataset(frf, d)
            .and_then(|m| {
                let x = compare(d, &m)?;
                let scaled = compare_mass_scaled(d, &m, resp.total_mass_kg)?;
                Ok((m, x, scaled))
            })
            .map_err(|e| e.to_string()),
        Err(e) => Err(e.to_string()),
    };
    let mut out = CurveComparison {
        dataset: d.clone(),
        check: r.clone(),
        fit_use: Some(fit_use),
        metrics: None,
        scaled: None,
        model: None,
    };
    match compared {
        Ok((m, x, scaled)) => {
            r.measured = x.rms_error;
            r.passed = if d.acceptance.judges(&resp.name) {
                // A mass-scaled criterion without a body mass cannot pass (the loader refuses it).
                let judged = if d.acceptance.mass_scaled {
                    scaled.as_ref().map(|s| &s.metrics)
                } else {
                    Some(&x)
                };
                judged.is_some_and(|m| d.acceptance.passes(m))
            } else {
                x.rms_error.is_finite()
            };
            r.note = metrics_note(&x, scaled.as_ref(), d, fit_use);
            out.metrics = Some(x);
            out.scaled = scaled;
            out.model = Some(m);
        }
        Err(e) => r.note = format!("{}; {e}", fit_use.describe()),
    }
    out.check = r;
    out
}

fn acceptance_text(d: &Dataset) -> String {
    let a = &d.acceptance;
    let u = d.quantity.unit(d.normalised);
    let mut v = Vec::new();
    if let Some(x) = a.max_rms_error {
        v.push(format!("rms error <= {x} {u}"));
    }
    if let Some(x) = a.max_peak_frequency_error_hz {
        v.push(format!("|peak frequency error| <= {x} Hz"));
    }
    if let Some(x) = a.max_peak_magnitude_error {
        v.push(format!("|peak magnitude error| <= {x} {u}"));
    }
    if let Some(x) = a.min_goodness_of_fit {
        v.push(format!("R2 >= {x}"));
    }
    if let Some(x) = a.max_relative_rms_error {
        v.push(format!("relative rms error <= {:.0} %", 100.0 * x));
    }
    if let Some(x) = a.max_relative_peak_magnitude_error {
        v.push(format!(
            "|peak magnitude error| <= {:.0} % of the data's",
            100.0 * x
        ));
    }
    if let Some(x) = a.min_within_range_fraction {
        v.push(format!(">= {:.0} % of points within range", 100.0 * x));
    }
    let mut s = v.join(" and ");
    if a.mass_scaled {
        s.push_str(" (mass-scaled)");
    }
    if let Some(p) = &a.postures {
        s.push_str(&format!(
            " (judged for {}; informational for others)",
            p.join(", ")
        ));
    }
    s
}

fn metrics_note(
    x: &CurveMetrics,
    scaled: Option<&MassScaled>,
    d: &Dataset,
    fit_use: FitUse,
) -> String {
    let u = d.quantity.unit(d.normalised);
    let mut s = format!(
        "{}; R2 = {:.3}; peak {:.2} Hz / {:.3} {u} (data {:.2} Hz / {:.3} {u}): errors {:+.2} Hz, {:+.3} {u}; {} points",
        fit_use.describe(),
        x.goodness_of_fit,
        x.model_peak_hz,
        x.model_peak_magnitude,
        x.data_peak_hz,
        x.data_peak_magnitude,
        x.peak_frequency_error_hz,
        x.peak_magnitude_error,
        x.points
    );
    if let Some(w) = x.within_range_fraction {
        s += &format!("; {:.0} % of the points within the range", 100.0 * w);
    }
    if let Some(m) = scaled {
        s += &format!(
            "; scaled to the subjects' {:.1} kg (model {:.1} kg, x{:.3}): rms error {:.4} {u}, R2 = {:.3}",
            m.body_mass_kg, m.model_mass_kg, m.factor, m.metrics.rms_error, m.metrics.goodness_of_fit
        );
        if let Some(w) = m.metrics.within_range_fraction {
            s += &format!(", {:.0} % within the range", 100.0 * w);
        }
    }
    if let Some(p) = x.phase_rms_error_deg {
        s += &format!("; phase rms error {p:.1} deg");
    }
    if x.excluded > 0 {
        s += &format!("; {} data points outside the frequencies the model is evaluated at (validation's 0.5–20 Hz), not compared", x.excluded);
    }
    if x.peak_at_edge {
        s += "; a peak is at the edge of the compared range";
    }
    s
}

/// Whether every applicable check passed.
pub fn all_passed(results: &[CheckResult]) -> bool {
    results.iter().all(|r| !r.applicable || r.passed)
}

/// `passed`, `FAILED` or `n/a`.
pub fn status(r: &CheckResult) -> &'static str {
    match (r.applicable, r.passed) {
        (false, _) => "n/a",
        (true, true) => "passed",
        (true, false) => "FAILED",
    }
}
