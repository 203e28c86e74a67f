//! Posture comparison (`seatdyn compare`, docs/compare.md): one row of features per posture — apparent
//! mass and seat-to-head transmissibility peaks, the 1-DoF fit of the normalised apparent mass, the first
//! modes, static support loads and, for an input spectrum, a SEAT value — plus the curves to plot.

use std::path::{Path, PathBuf};

use crate::analysis::linear::eigen::C64;
use crate::analysis::{frequency_response, linearise, modes, FrfError, Method};
use crate::exposure::seat::{seat_from_frf, SeatError};
use crate::exposure::weighting::Weighting;
use crate::mechanics::System;
use crate::model::csv_rows::{CsvError, CsvRows};
use crate::model::{Direction, Family, InputId, LoadError, QuantityId};
use crate::validation::checks::grid;
use crate::validation::features::{features_of, FeatureError, Features};

/// The supports that get load columns (DESIGN.md's names); a posture without one leaves its cells empty.
pub const LOAD_SUPPORTS: [&str; 4] = ["seat_pan", "backrest", "floor", "steering_wheel"];

/// Number of modes reported.
pub const MODES: usize = 3;

/// A floor (input) acceleration spectrum: PSD (m/s²)²/Hz at increasing frequencies.
#[derive(Debug, Clone)]
pub struct Spectrum {
    /// The file it came from.
    pub path: PathBuf,
    /// Frequencies (Hz), positive, strictly increasing.
    pub frequencies_hz: Vec<f64>,
    /// PSD, (m/s²)²/Hz, ≥ 0.
    pub psd: Vec<f64>,
}

impl Spectrum {
    /// Reads CSV `frequency_hz,psd_m2s4_per_hz` (that header, then one row per frequency; blank lines and
    /// lines starting with `#` are skipped).
    pub fn load(path: impl AsRef<Path>) -> Result<Spectrum, LoadError> {
        let path = path.as_ref();
        let text = crate::model::input::read_bounded(
            path,
            "the spectrum",
            crate::model::input::MAX_TABLE_BYTES,
        )
        .map_err(|e| LoadError::at(path, None, None, e.to_string()))?;
        Spectrum::parse(path, &text)
    }

    /// Parses the text of a spectrum file (see [`Spectrum::load`]).
    pub fn parse(path: &Path, text: &str) -> Result<Spectrum, LoadError> {
        let hint = "a spectrum is CSV: the header `frequency_hz,psd_m2s4_per_hz`, then rows \
                    `f,G` with f > 0 strictly increasing (Hz) and G ≥ 0 ((m/s²)²/Hz)";
        let err = |line: usize, msg: String| LoadError::at(path, Some(line), None, msg).hint(hint);
        let table_error = |e: CsvError| err(e.line.unwrap_or(1) as usize, e.message);
        let mut rows = match CsvRows::new(text.as_bytes(), 1 << 16).map_err(table_error)? {
            Some(r) if r.columns() == ["frequency_hz", "psd_m2s4_per_hz"] => r,
            Some(r) => {
                let h = r.columns().join(",");
                return Err(err(
                    r.header_line() as usize,
                    format!("unexpected header `{h}`"),
                ));
            }
            None => return Err(err(1, "the spectrum is empty".into())),
        };
        let (mut frequencies_hz, mut psd) = (Vec::new(), Vec::new());
        while let Some(row) = rows.next().map_err(table_error)? {
            let n = row.line as usize;
            let v: Vec<Option<f64>> = row.cells().map(|x| x.parse().ok()).collect();
            let (f, g) = match v[..] {
                [Some(f), Some(g)] => (f, g),
                _ => {
                    let l = row.cells().collect::<Vec<_>>().join(",");
                    return Err(err(n, format!("`{l}` is not two numbers `f,G`")));
                }
            };
            let last = frequencies_hz.last().copied().unwrap_or(0.0);
            if !(f.is_finite() && f > last) {
                return Err(err(
                    n,
                    format!("frequency {f} is not positive and above the previous one"),
                ));
            }
            if !(g.is_finite() && g >= 0.0) {
                return Err(err(n, format!("PSD {g} is not a finite number ≥ 0")));
            }
            frequencies_hz.push(f);
            psd.push(g);
        }
        if frequencies_hz.len() < 2 {
            return Err(err(1, "the spectrum needs at least two rows".into()));
        }
        Ok(Spectrum {
            path: path.to_path_buf(),
            frequencies_hz,
            psd,
        })
    }
}

/// What the comparison computes beyond the fixed columns.
#[derive(Debug, Clone, Default)]
pub struct CompareOptions {
    /// Input spectrum for the SEAT column.
    pub spectrum: Option<Spectrum>,
    /// Transmissibility under `seat:z` whose Wk-weighted ratio is the SEAT value (e.g. `T_head_z`).
    /// Default: `T_seat_pan_z` when the posture has a `seat_pan` sensor (a compliant seat modelled as
    /// bodies); otherwise the seat pan is a rigid support moving with the input, |H| ≡ 1.
    pub seat_response: Option<QuantityId>,
}

/// One posture's row.
#[derive(Debug, Clone)]
pub struct Row {
    /// Posture name.
    pub name: String,
    /// Posture file.
    pub file: PathBuf,
    /// Degrees of freedom.
    pub dofs: usize,
    /// Body mass (kg).
    pub mass_kg: f64,
    /// The features (0.01 Hz grid, 0.5–20 Hz, peaks interpolated).
    pub features: Features,
    /// First modes, ascending: (undamped natural frequency Hz, damping ratio); fewer when the model has
    /// fewer.
    pub modes: Vec<(f64, f64)>,
    /// Static force of each [`LOAD_SUPPORTS`] support on the body, (x, z) in N, seat frame.
    pub loads: Vec<Option<[f64; 2]>>,
    /// SEAT (ratio), with the response it was computed for.
    pub seat: Option<(f64, String)>,
}

/// Magnitude curves under `seat:z` on the comparison grid, for plotting.
#[derive(Debug, Clone)]
pub struct Curves {
    /// Posture name.
    pub name: String,
    /// Frequencies (Hz).
    pub frequencies_hz: Vec<f64>,
    /// |AM_seat_pan_z| (kg).
    pub am: Vec<f64>,
    /// |T_head_z| (empty without a `head` sensor).
    pub stht: Vec<f64>,
}

/// Why a posture cannot be compared.
#[derive(Debug, Clone, thiserror::Error)]
pub enum ComparisonError {
    /// The posture is not excited vertically at the seat.
    #[error("the posture has no input `seat:z` (the comparison is for vertical seat vibration)")]
    NoSeatInput,
    /// The FRF cannot be computed.
    #[error("no frequency response: {0}")]
    NoResponse(#[from] FrfError),
    /// The features cannot be computed.
    #[error(transparent)]
    Features(#[from] FeatureError),
    /// The mass matrix is singular.
    #[error("no modes (singular mass matrix)")]
    NoModes,
    /// The FRF at the spectrum's frequencies cannot be computed.
    #[error("{}: {source}", path.display())]
    SpectrumResponse {
        /// The spectrum file.
        path: PathBuf,
        /// Why.
        source: FrfError,
    },
    /// The seat response quantity is not in the FRF.
    #[error("the posture has no quantity `{0}` under seat:z (use a T_<sensor>_z)")]
    NoSeatResponse(String),
    /// SEAT cannot be computed from the spectrum.
    #[error("{}: {source}", path.display())]
    Seat {
        /// The spectrum file.
        path: PathBuf,
        /// Why.
        source: SeatError,
    },
}

/// The row and curves of one posture.
pub fn compare_posture(
    sys: &System,
    options: &CompareOptions,
) -> Result<(Row, Curves), ComparisonError> {
    let m = &sys.model;
    let input = m
        .find_input(&InputId::SEAT_Z)
        .ok_or(ComparisonError::NoSeatInput)?;
    let lin = linearise(sys);
    let freqs = grid();
    let frf = frequency_response(m, &lin, &freqs, &[input], Method::Auto)?;
    let features = features_of(m, &lin, &frf, true)?;
    let mags = |q: &QuantityId| {
        frf.find(&InputId::SEAT_Z, q)
            .map(|h| h.iter().map(|z| z.norm()).collect::<Vec<_>>())
            .unwrap_or_default()
    };
    let modes = modes(&lin)
        .ok_or(ComparisonError::NoModes)?
        .iter()
        .take(MODES)
        .map(|m| (m.undamped_frequency_hz, m.damping_ratio))
        .collect();
    let loads = LOAD_SUPPORTS
        .iter()
        .map(|s| m.find_support(s).map(|i| lin.static_forces[i]))
        .collect();
    let seat = match &options.spectrum {
        None => None,
        Some(sp) => {
            let response = options.seat_response.clone().or_else(|| {
                m.sensors
                    .iter()
                    .any(|s| s.name == "seat_pan")
                    .then(|| QuantityId::new(Family::Transmissibility, "seat_pan", Direction::Z))
            });
            let f = &sp.frequencies_hz;
            // |H| at the spectrum's own frequencies: no interpolation, and any band the spectrum covers.
            let (mag, label) = match response {
                None => (vec![1.0; f.len()], "rigid seat pan (|H| = 1)".to_string()),
                Some(q) => {
                    let h = frequency_response(m, &lin, f, &[input], Method::Auto).map_err(
                        |source| ComparisonError::SpectrumResponse {
                            path: sp.path.clone(),
                            source,
                        },
                    )?;
                    let h: &[C64] = h
                        .find(&InputId::SEAT_Z, &q)
                        .ok_or_else(|| ComparisonError::NoSeatResponse(q.to_string()))?;
                    (
                        h.iter().map(|z| z.norm()).collect(),
                        format!("{q} under seat:z"),
                    )
                }
            };
            let v = seat_from_frf(f, &mag, f, &sp.psd, Weighting::Wk).map_err(|source| {
                ComparisonError::Seat {
                    path: sp.path.clone(),
                    source,
                }
            })?;
            Some((v, label))
        }
    };
    let row = Row {
        name: m.name.clone(),
        file: m.posture_file.clone(),
        dofs: m.ndof(),
        mass_kg: m.total_mass(),
        features,
        modes,
        loads,
        seat,
    };
    let curves = Curves {
        name: m.name.clone(),
        am: mags(&QuantityId::AM_SEAT_PAN_Z),
        stht: mags(&QuantityId::T_HEAD_Z),
        frequencies_hz: freqs,
    };
    Ok((row, curves))
}
