//! `seatdyn.load` and `seatdyn.Posture`: a loaded posture at its static equilibrium, and the analyses the
//! CLI runs on one (`check`, `frf`, `modes`, `simulate`), with the same library calls.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{Complex64, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use seatdyn::analysis::linear::frequencies;
use seatdyn::analysis::linear::frf::{frequency_response, Method};
use seatdyn::analysis::linear::linearisation::linearise;
use seatdyn::analysis::linear::modes::{modes, undamped_modes};
use seatdyn::analysis::linear::stability::check_stability;
use seatdyn::analysis::time::integrator::{simulate_excited, SimulationOptions};
use seatdyn::analysis::time::monitor::{rest_warnings, Monitor};
use seatdyn::analysis::time::trajectory::{signal_names, signal_values};
use seatdyn::excitation::Excitations;
use seatdyn::mechanics::{ContactLaw, System};
use seatdyn::model::parameters::Parameter;

use crate::{detached, json_to_py, runtime_error, value_error, warn, LoadError};

/// Loads, validates and prepares a posture, as every CLI command does first; warns as the CLI does.
pub(crate) fn load_system(py: Python<'_>, path: PathBuf) -> PyResult<System> {
    let sys =
        detached(py, || System::load(&path))?.map_err(|e| LoadError::new_err(e.to_string()))?;
    let prefix = path.display().to_string();
    let messages: Vec<String> = rest_warnings(&sys)
        .into_iter()
        .map(|m| format!("{prefix}: {m}"))
        .collect();
    warn(py, &messages)?;
    Ok(sys)
}

/// load(path) -> Posture
///
/// Loads a posture (or an assembly of an occupant on a vehicle), validates it and solves its static
/// equilibrium, as every `seatdyn` command does first. Raises `seatdyn.LoadError` (a `ValueError`) whose
/// message is the CLI's: `file:line:col: what` and a hint.
#[pyfunction]
pub fn load(py: Python<'_>, path: PathBuf) -> PyResult<Posture> {
    Ok(Posture {
        sys: Arc::new(load_system(py, path.clone())?),
        path,
    })
}

/// A posture at its static equilibrium (immutable: `set` returns a new one).
#[pyclass(frozen, module = "seatdyn")]
pub struct Posture {
    sys: Arc<System>,
    path: PathBuf,
}

#[pymethods]
impl Posture {
    /// The posture's `name:`.
    #[getter]
    fn name(&self) -> String {
        self.sys.model.name.clone()
    }

    /// The posture file it was loaded from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The generalised coordinates' names (the columns of the mode shapes).
    #[getter]
    fn dofs(&self) -> Vec<String> {
        self.sys.model.dofs.iter().map(|d| d.name.clone()).collect()
    }

    /// The inputs, `channel:direction` (what `frf(input=...)` and excitations name).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        (0..self.sys.model.inputs.len())
            .map(|i| self.sys.model.input_name(i))
            .collect()
    }

    /// The parameter paths `set` accepts (those of `fit --param` and `validate --vary`), with their values
    /// in SI units (N/m, N·s/m, N·m/rad, N·m·s/rad).
    fn parameters(&self) -> Vec<(String, f64)> {
        seatdyn::model::parameters::list(&self.sys.model)
            .into_iter()
            .map(|p| {
                let v = p.get(&self.sys.model);
                (p.path, v)
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Posture({:?}, name={:?}, dofs={})",
            self.path.display().to_string(),
            self.sys.model.name,
            self.sys.model.ndof()
        )
    }

    /// check() -> dict
    ///
    /// What `seatdyn check --json` prints: `dofs`, `series_nodes`, `total_mass_kg` (kg),
    /// `support_loads_n` ({support: {"x", "z"}}, N, the static force each support exerts on the body, seat
    /// frame) and `joints_outside_limits`.
    fn check<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let sys = &self.sys;
        let value = detached(py, || {
            seatdyn::output::check::check_json(sys, &linearise(sys))
        })?;
        json_to_py(py, &value)
    }

    /// set(path, value) -> Posture
    ///
    /// A new posture with one spring parameter changed (`joints.<joint>.stiffness`,
    /// `couplings.<coupling>.<normal|shear|pitch>.<stiffness|damping>`, ...; the paths of `fit --param` and
    /// `validate --vary`, SI units), its equilibrium solved again. This posture is unchanged.
    fn set(&self, py: Python<'_>, path: &str, value: f64) -> PyResult<Posture> {
        let mut model = self.sys.model.clone();
        let parameter = Parameter::find(&model, path).map_err(value_error)?;
        parameter.check_value(value).map_err(value_error)?;
        parameter.set(&mut model, value);
        let sys = detached(py, || System::new(model))?.map_err(|e| {
            LoadError::new_err(format!(
                "{}: no static equilibrium with {path} = {value}: {e}",
                self.path.display()
            ))
        })?;
        Ok(Posture {
            sys: Arc::new(sys),
            path: self.path.clone(),
        })
    }

    /// frf(freqs, input="seat:z") -> dict[str, numpy.ndarray[complex128]]
    ///
    /// Frequency responses of the linearised posture at `freqs` (Hz) for one input (`channel:direction`),
    /// keyed by quantity as `seatdyn frf`'s `quantity` column: `T_<sensor>_<x|z|pitch>` (transmissibility,
    /// dimensionless; rad/s² per m/s² for pitch), `AM_<support>_<x|z>` (apparent mass, kg),
    /// `DPMI_<support>_<x|z>` (driving-point impedance, N·s/m). Each value is the CLI's `real + 1j*imag`.
    #[pyo3(signature = (freqs, input = "seat:z"))]
    fn frf<'py>(
        &self,
        py: Python<'py>,
        freqs: Vec<f64>,
        input: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        frequencies::check_values(&freqs).map_err(value_error)?;
        let model = &self.sys.model;
        let inputs = model
            .input_indices(&[input.to_string()])
            .map_err(value_error)?;
        let sys = &self.sys;
        let frf = detached(py, || {
            let lin = linearise(sys);
            check_stability(&sys.model, &lin).map_err(|e| e.to_string())?;
            frequency_response(&sys.model, &lin, &freqs, &inputs, Method::Auto)
                .map_err(|e| e.to_string())
        })?
        .map_err(runtime_error)?;
        let out = PyDict::new(py);
        for (q, quantity) in frf.quantities.iter().enumerate() {
            let values: Vec<Complex64> = frf
                .get(0, q)
                .iter()
                .map(|c| Complex64::new(c.re, c.im))
                .collect();
            out.set_item(&quantity.name, PyArray1::from_vec(py, values))?;
        }
        Ok(out)
    }

    /// modes(undamped=False) -> dict[str, numpy.ndarray]
    ///
    /// The damped modes, as `seatdyn modes`: `frequency_hz` (Im λ/2π, Hz; 0 for an overdamped mode),
    /// `damping_ratio` (−Re λ/|λ|; 1 overdamped), `undamped_frequency_hz` (|λ|/2π, Hz), `eigenvalue`
    /// (λ, rad/s, complex), ascending by `undamped_frequency_hz`; `shapes` (modes × dofs, complex, the
    /// largest component 1, as `modes --shapes`) and `dofs` (the coordinates' names).
    ///
    /// `undamped=True`: the conservative modes, √eig(K, M)/2π as the papers quote them (`frequency_hz`,
    /// ascending) with mass-normalised real `shapes` (φᵀMφ = 1).
    #[pyo3(signature = (undamped = false))]
    fn modes<'py>(&self, py: Python<'py>, undamped: bool) -> PyResult<Bound<'py, PyDict>> {
        let sys = &self.sys;
        let out = PyDict::new(py);
        out.set_item("dofs", self.dofs())?;
        if undamped {
            let found = detached(py, || undamped_modes(&linearise(sys)))?.map_err(runtime_error)?;
            let f: Vec<f64> = found.iter().map(|m| m.frequency_hz).collect();
            let shapes: Vec<Vec<f64>> = found
                .iter()
                .map(|m| m.shape.iter().copied().collect())
                .collect();
            out.set_item("frequency_hz", PyArray1::from_vec(py, f))?;
            out.set_item("shapes", shapes_array(py, shapes, sys.model.ndof())?)?;
            return Ok(out);
        }
        let found = detached(py, || {
            let lin = linearise(sys);
            check_stability(&sys.model, &lin).map_err(|e| e.to_string())?;
            modes(&lin).ok_or_else(|| {
                "the mass matrix is singular or the eigenvalue iteration failed".to_string()
            })
        })?
        .map_err(runtime_error)?;
        let column = |f: fn(&seatdyn::analysis::linear::modes::Mode) -> f64| {
            PyArray1::from_vec(py, found.iter().map(f).collect())
        };
        out.set_item("frequency_hz", column(|m| m.frequency_hz))?;
        out.set_item("damping_ratio", column(|m| m.damping_ratio))?;
        out.set_item("undamped_frequency_hz", column(|m| m.undamped_frequency_hz))?;
        let lambda: Vec<Complex64> = found
            .iter()
            .map(|m| Complex64::new(m.eigenvalue.re, m.eigenvalue.im))
            .collect();
        out.set_item("eigenvalue", PyArray1::from_vec(py, lambda))?;
        let shapes: Vec<Vec<Complex64>> = found
            .iter()
            .map(|m| m.shape.iter().map(|c| Complex64::new(c.re, c.im)).collect())
            .collect();
        out.set_item("shapes", shapes_array(py, shapes, sys.model.ndof())?)?;
        Ok(out)
    }

    /// simulate(excitation, duration=None, dt=None, *, output_every=1, adaptive=None, rho_inf=None,
    /// contact="unilateral") -> dict[str, numpy.ndarray]
    ///
    /// Steps the nonlinear body in time as `seatdyn simulate`, from rest at its equilibrium. `excitation`
    /// is one spec or a list in the CLI's syntax (`seat:z=sine(freq=4,accel=1)`, docs/excitation.md);
    /// `duration` (s) defaults to the excitation's own length or 10 s, `dt` (s) to 1e-3. Returns `time_s`
    /// and the CSV's columns: `a_<sensor>_<x|z|pitch>` (m/s², rad/s²), `F_<support>_<x|z>` (N, force on the
    /// body), `q_<joint>` (m or rad), `u_<channel>_<dir>` (input acceleration). The monitor's findings
    /// (a body leaving the seat, joints past their limits) come as `seatdyn.SeatdynWarning`s.
    #[pyo3(signature = (excitation, duration = None, dt = None, *, output_every = 1, adaptive = None, rho_inf = None, contact = "unilateral"))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        excitation: Bound<'py, PyAny>,
        duration: Option<f64>,
        dt: Option<f64>,
        output_every: usize,
        adaptive: Option<f64>,
        rho_inf: Option<f64>,
        contact: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let specs: Vec<String> = match excitation.extract::<String>() {
            Ok(one) => vec![one],
            Err(_) => excitation.extract()?,
        };
        let sys = &self.sys;
        let exc = Excitations::parse(&specs, &sys.model, std::path::Path::new("."))
            .map_err(value_error)?;
        let mut warnings = exc.warnings();
        let contact: ContactLaw = contact.parse().map_err(value_error)?;
        let defaults = SimulationOptions::default();
        let opts = SimulationOptions {
            duration: exc.duration_or_default(duration),
            dt: dt.unwrap_or(defaults.dt),
            output_every,
            rho_inf: rho_inf.unwrap_or(defaults.rho_inf),
            contact,
            adaptive,
            ..defaults
        };
        let names = signal_names(&sys.model);
        let (run, columns, findings) = detached(py, || {
            let mut stability = Vec::new();
            if let Err(e) = check_stability(&sys.model, &linearise(sys)) {
                stability.push(format!(
                    "{e}\n  (the simulation runs, but the body will move away from the posture)"
                ));
            }
            let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len() + 1];
            let mut monitor = Monitor::new(&sys.model);
            let mut values = Vec::new();
            let run = simulate_excited(sys, &exc, &opts, &mut |_| {}, &mut |s| {
                monitor.observe(&s);
                signal_values(&s, &mut values);
                columns[0].push(s.t);
                for (c, v) in columns[1..].iter_mut().zip(&values) {
                    c.push(*v);
                }
                Ok(())
            });
            stability.extend(monitor.findings().messages());
            (run, columns, stability)
        })?;
        warnings.extend(findings);
        warn(py, &warnings)?;
        run.map_err(runtime_error)?;
        let out = PyDict::new(py);
        for (name, column) in std::iter::once(&"time_s".to_string())
            .chain(&names)
            .zip(columns)
        {
            out.set_item(name, PyArray1::from_vec(py, column))?;
        }
        Ok(out)
    }
}

/// Rows of mode shapes as a (modes × dofs) array.
fn shapes_array<'py, T: numpy::Element + Clone>(
    py: Python<'py>,
    rows: Vec<Vec<T>>,
    ndof: usize,
) -> PyResult<Bound<'py, PyAny>> {
    if rows.is_empty() {
        return Ok(numpy::PyArray2::<T>::zeros(py, [0, ndof], false).into_any());
    }
    Ok(PyArray2::from_vec2(py, &rows)
        .map_err(runtime_error)?
        .into_any())
}
