//! Ziegler–Nichols tuning on the linear closed loop (`seatdyn tune`).
//!
//! With the actuator under P-only control (its lag kept, integral and derivative action off), the
//! ultimate gain K_u is the smallest K_P at which the rightmost pole of the closed loop's state matrix
//! reaches the imaginary axis, found by bisection on the spectral abscissa; the ultimate period is
//! T_u = 2π/ω of that pole. The rules (Ziegler & Nichols 1942, Trans. ASME 64:759, table of the
//! ultimate-sensitivity method; Pessen's integral rule and the "no overshoot" rule as tabulated in
//! Åström & Hägglund, *PID Controllers*, 2nd ed. 1995, and the common tables) give the parallel-form gains.

use std::fmt::Write as _;

use nalgebra::DMatrix;

use crate::analysis::linear::eigen::state_matrix;
use crate::analysis::linear::linearisation::linearise;
use crate::mechanics::System;
use crate::model::actuator::Controller;
use crate::model::yaml_index::YamlIndex;
use crate::model::Model;

/// A Ziegler–Nichols rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// K_P = 0.6 K_u, T_i = T_u/2, T_d = T_u/8.
    Classic,
    /// Pessen integral rule: K_P = 0.7 K_u, T_i = 0.4 T_u, T_d = 0.15 T_u.
    Pessen,
    /// No overshoot: K_P = 0.2 K_u, T_i = T_u/2, T_d = T_u/3.
    NoOvershoot,
}

impl Rule {
    /// `classic`, `pessen`, `no-overshoot`.
    pub fn as_str(self) -> &'static str {
        match self {
            Rule::Classic => "classic",
            Rule::Pessen => "pessen",
            Rule::NoOvershoot => "no-overshoot",
        }
    }

    /// (K_P, T_i, T_d) from the ultimate gain and period.
    pub fn gains(self, ku: f64, tu: f64) -> Gains {
        let (kp, ti, td) = match self {
            Rule::Classic => (0.6, 0.5, 0.125),
            Rule::Pessen => (0.7, 0.4, 0.15),
            Rule::NoOvershoot => (0.2, 0.5, 1.0 / 3.0),
        };
        Gains {
            kp: kp * ku,
            ti: ti * tu,
            td: td * tu,
        }
    }
}

/// Parallel-form PID gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// K_P.
    pub kp: f64,
    /// T_i (s).
    pub ti: f64,
    /// T_d (s).
    pub td: f64,
}

/// The ultimate point of a loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ultimate {
    /// K_u (N per unit of the signal).
    pub gain: f64,
    /// ω_u (rad/s) of the pole on the imaginary axis.
    pub omega: f64,
    /// T_u = 2π/ω_u (s).
    pub period: f64,
}

/// Why a loop cannot be tuned.
#[derive(Debug, Clone, thiserror::Error)]
pub enum TuneError {
    /// No actuator of that name.
    #[error("no actuator `{name}` in the posture (actuators: {known})")]
    NoActuator {
        /// The name asked for.
        name: String,
        /// The posture's actuators.
        known: String,
    },
    /// Not a PID actuator.
    #[error("actuator `{0}` is not a PID controller: Ziegler–Nichols tunes K_P, T_i and T_d")]
    NotPid(String),
    /// The open loop (K_P = 0) is already unstable.
    #[error("the loop is unstable without control (spectral abscissa {0:.3e} 1/s): there is no ultimate gain")]
    OpenLoopUnstable(f64),
    /// No gain up to the largest tried destabilises the loop.
    #[error("the P-only loop stays stable up to K_P = {0:e}: it has no ultimate gain (a phase lag below 180° at every frequency), so Ziegler–Nichols does not apply\n  hint: an actuator lag `tau` (and a feedback with enough phase lag) gives the loop an ultimate gain")]
    NoUltimate(f64),
    /// The loop loses stability through a real pole: no oscillation.
    #[error("at K_u = {0:e} the loop loses stability through a real pole (no oscillation, no ultimate period)")]
    RealCrossing(f64),
    /// The state matrix could not be formed.
    #[error("the closed loop at K_P = {0:e} has no state matrix (singular mass matrix or an undamped first-order state)")]
    NoStateMatrix(f64),
    /// The posture text cannot be edited in place (the controller is not written one key per line).
    #[error("{0}")]
    NotBlockStyle(String),
    /// The model failed in the mechanics.
    #[error("{0}")]
    Mechanics(#[from] crate::mechanics::MechanicsError),
}

/// The largest P gain tried when looking for instability.
const MAX_GAIN: f64 = 1e12;

/// The index of the actuator `name`.
pub fn find_actuator(model: &Model, name: &str) -> Result<usize, TuneError> {
    model
        .actuators
        .iter()
        .position(|a| a.name == name)
        .ok_or_else(|| TuneError::NoActuator {
            name: name.to_string(),
            known: crate::model::error::name_list(model.actuators.iter().map(|a| a.name.as_str())),
        })
}

/// The closed loop's state matrix with actuator `index` under P-only control of gain `kp`.
pub fn p_only_state_matrix(
    model: &Model,
    index: usize,
    kp: f64,
) -> Result<DMatrix<f64>, TuneError> {
    let mut m = model.clone();
    m.actuators[index] = m.actuators[index]
        .proportional(kp)
        .ok_or_else(|| TuneError::NotPid(model.actuators[index].name.clone()))?;
    let sys = System::new(m)?;
    state_matrix(&linearise(&sys)).ok_or(TuneError::NoStateMatrix(kp))
}

/// The rightmost eigenvalue (re, |im|) of `a`.
pub fn rightmost(a: &DMatrix<f64>) -> (f64, f64) {
    a.complex_eigenvalues()
        .iter()
        .map(|l| (l.re, l.im.abs()))
        .fold((f64::NEG_INFINITY, 0.0), |best, l| {
            if l.0 > best.0 {
                l
            } else {
                best
            }
        })
}

/// K_u and T_u of actuator `index`'s loop.
pub fn ultimate(model: &Model, index: usize) -> Result<Ultimate, TuneError> {
    let abscissa = |k: f64| p_only_state_matrix(model, index, k).map(|a| rightmost(&a));
    let scale = |k: f64, a: &DMatrix<f64>| a.amax().max(k * f64::EPSILON);
    let open = p_only_state_matrix(model, index, 0.0)?;
    let (re0, _) = rightmost(&open);
    if re0 > 1e-9 * scale(0.0, &open) {
        return Err(TuneError::OpenLoopUnstable(re0));
    }
    let (mut lo, mut hi) = (0.0, 1e-3);
    while abscissa(hi)?.0 <= 0.0 {
        lo = hi;
        hi *= 2.0;
        if hi > MAX_GAIN {
            return Err(TuneError::NoUltimate(MAX_GAIN));
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if abscissa(mid)?.0 > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 1e-13 * hi {
            break;
        }
    }
    let gain = 0.5 * (lo + hi);
    let (_, omega) = abscissa(gain)?;
    if omega <= 1e-9 * scale(gain, &p_only_state_matrix(model, index, gain)?) {
        return Err(TuneError::RealCrossing(gain));
    }
    Ok(Ultimate {
        gain,
        omega,
        period: 2.0 * std::f64::consts::PI / omega,
    })
}

/// The posture text with actuator `index`'s `kp`, `ti` and `td` set to `gains` and a provenance comment
/// above its `controller:` line. The controller must be written in block style (one key per line).
pub fn retuned_text(
    text: &str,
    index: usize,
    gains: Gains,
    provenance: &str,
) -> Result<String, TuneError> {
    let idx = YamlIndex::new(text);
    let base = format!("actuators.{index}.controller");
    let own = |key: &str| {
        let full = format!("{base}.{key}");
        let here = idx.find(&full)?;
        (Some(here) != idx.find(&base)).then_some(here)
    };
    let (Some((ctrl_line, _)), Some(anchor)) = (idx.find(&base), own("type")) else {
        return Err(TuneError::NotBlockStyle(format!(
            "cannot find `{base}` written in block style (one key per line)"
        )));
    };
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if anchor.0 == ctrl_line {
        return Err(TuneError::NotBlockStyle(format!("`{base}` is written in flow style (`{{ ... }}`); write it one key per line to let `seatdyn tune -o` edit it")));
    }
    let values = [("kp", gains.kp), ("ti", gains.ti), ("td", gains.td)];
    let mut inserts = Vec::new();
    for (key, v) in values {
        let text_v = format!("{key}: {v:.6e}");
        match own(key) {
            Some((line, col)) => {
                let raw = &lines[line - 1];
                let comment = raw
                    .find(" #")
                    .map(|c| raw[c..].to_string())
                    .unwrap_or_default();
                lines[line - 1] = format!("{}{text_v}{comment}", " ".repeat(col - 1));
            }
            None => inserts.push(format!("{}{text_v}", " ".repeat(anchor.1 - 1))),
        }
    }
    for (k, l) in inserts.into_iter().enumerate() {
        lines.insert(anchor.0 + k, l);
    }
    let indent: String = lines[ctrl_line - 1]
        .chars()
        .take_while(|c| *c == ' ')
        .collect();
    // A retuned posture keeps one provenance line: the previous tuning's is replaced.
    let line = format!("{indent}# {provenance}");
    match ctrl_line
        .checked_sub(2)
        .filter(|&i| lines[i].contains("tuned by seatdyn tune"))
    {
        Some(i) => lines[i] = line,
        None => lines.insert(ctrl_line - 1, line),
    }
    let mut out = String::new();
    for l in lines {
        let _ = writeln!(out, "{l}");
    }
    Ok(out)
}

/// Whether the actuator is a PID controller.
pub fn is_pid(model: &Model, index: usize) -> bool {
    matches!(model.actuators[index].controller, Controller::Pid { .. })
}
