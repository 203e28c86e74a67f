//! `seatdyn check --json` (DESIGN.md): `{"dofs", "series_nodes", "total_mass_kg", "support_loads_n":
//! {support: {"x", "z"}}, "joints_outside_limits": [{"joint", "where", "value", "lower", "upper"}]}`, the
//! static forces the supports exert on the body (seat frame, N), values in rad or m. The CLI prints it, the
//! Python bindings return it as a dict.

use crate::analysis::linear::linearisation::LinearModel;
use crate::analysis::time::monitor::limits_at_rest;
use crate::mechanics::System;

/// The check of a prepared posture and its linearisation, as JSON.
pub fn check_json(sys: &System, lin: &LinearModel) -> serde_json::Value {
    let loads: serde_json::Map<String, serde_json::Value> = sys
        .model
        .supports
        .iter()
        .zip(&lin.static_forces)
        .map(|(s, f)| (s.name.clone(), serde_json::json!({"x": f[0], "z": f[1]})))
        .collect();
    // The joints the posture puts outside their URDF limit (also warned of on stderr).
    let outside: Vec<serde_json::Value> = limits_at_rest(sys)
        .into_iter()
        .map(|(pose, o)| {
            serde_json::json!({"joint": o.joint, "where": pose, "value": o.value, "lower": o.limit.lower, "upper": o.limit.upper})
        })
        .collect();
    serde_json::json!({"dofs": sys.model.body_dofs(), "series_nodes": sys.model.ndof() - sys.model.body_dofs(), "total_mass_kg": sys.model.total_mass(), "support_loads_n": loads, "joints_outside_limits": outside})
}
