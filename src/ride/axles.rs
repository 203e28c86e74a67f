//! The axles of a vehicle model: its input channels, each moving the road supports under one wheel (or
//! one axle: left and right are one in the sagittal plane) in z, and how far behind the front axle each
//! is, so that it sees the front profile `lag_m / v` later.

use super::error::RideError;
use crate::model::{Direction, Model};

/// One road input of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Axle {
    /// The model input it drives (index in `model.inputs`).
    pub input: usize,
    /// The channel's name (`road`, `front_road`).
    pub name: String,
    /// Where its supports are, seat-frame x (m, forward).
    pub x: f64,
    /// Distance behind the foremost axle (m, ≥ 0): the delay is lag_m / v.
    pub lag_m: f64,
}

impl Axle {
    /// The delay (s) at `speed` m/s.
    pub fn delay(&self, speed: f64) -> f64 {
        self.lag_m / speed
    }
}

/// Tolerance on the x of the supports one channel moves (m).
const SAME_X: f64 = 1e-9;

/// Every input of `model` as an axle. Each input must be a channel's z and all the channel's supports
/// must stand at one x (one axle), else the road has no single place to act.
pub fn axles(model: &Model) -> Result<Vec<Axle>, RideError> {
    let mut out = Vec::new();
    for (i, input) in model.inputs.iter().enumerate() {
        let channel = &model.channels[input.channel];
        if input.direction != Direction::Z {
            return Err(RideError::Model {
                message: format!(
                    "input `{}:{}`: a road moves its supports in z only",
                    channel.name,
                    input.direction.as_str()
                ),
                hint: "give each wheel's road support its own channel with `inputs: { front_road: [z] }` (docs/ride.md)".into(),
            });
        }
        let xs: Vec<f64> = model
            .supports
            .iter()
            .filter(|s| s.channel == input.channel)
            .map(|s| s.frame.x)
            .collect();
        let Some(&x) = xs.first() else {
            return Err(RideError::Model {
                message: format!("channel `{}` moves no support", channel.name),
                hint:
                    "a tyre is a coupling from a wheel to a support of that channel (docs/ride.md)"
                        .into(),
            });
        };
        if let Some(other) = xs.iter().find(|o| (*o - x).abs() > SAME_X) {
            return Err(RideError::Model {
                message: format!(
                    "channel `{}` moves supports at x = {x} m and x = {other} m: they would see the road at different times",
                    channel.name
                ),
                hint: "give each axle its own channel, its supports at the axle's x (`origin: [x, 0, 0]`)".into(),
            });
        }
        out.push(Axle {
            input: i,
            name: channel.name.clone(),
            x,
            lag_m: 0.0,
        });
    }
    let front = out.iter().map(|a| a.x).fold(f64::NEG_INFINITY, f64::max);
    for a in &mut out {
        a.lag_m = front - a.x;
    }
    if out.is_empty() {
        return Err(RideError::Model {
            message: "the model has no inputs".into(),
            hint: "a vehicle rides on road supports moved by input channels (postures/vehicles/quarter-car.yaml)".into(),
        });
    }
    Ok(out)
}
