//! A vehicle driven over a road (`road/`: ISO 8608 and profiles), spectrally or in time, every sensor judged
//! by ISO 2631-1.
//!
//! Ride: a vehicle (with or without a seat and an occupant) driven over a road at a speed, every sensor
//! judged the ISO 2631-1 way. Two methods on the same model:
//!
//! - [`spectral`]: exact for the linear model. With the road's temporal acceleration PSD G_a(f) =
//!   (2πf)⁴ Gd(f/v)/v and each axle's delay τᵢ, the inputs' cross-spectral matrix is
//!   G_a(f)·e^{−j2πf(τᵢ−τₖ)}, so a sensor's PSD is G_a(f)·|Σᵢ Hᵢ(f) e^{−j2πfτᵢ}|² and its r.m.s. the
//!   integral of that (times |W(f)|² for a_w) over the road's band.
//! - [`time`]: the nonlinear model stepped by the implicit integrator under the road profile at every
//!   axle (lift-off of a unilateral tyre, spring laws), evaluated with the ISO 2631-1 digital weightings.
//!
//! The axles are the model's input channels: each moves the supports under one wheel in z; its delay
//! comes from where those supports are ([`axles`]). docs/ride.md.

pub mod axles;
pub mod error;
pub mod result;
pub mod road;
pub mod spectral;
pub mod speed;
pub mod sweep;
pub mod time;

pub use axles::{axles, Axle};
pub use error::RideError;
pub use result::{
    comfort, daily, health_factor, seat, weighting_of, Comfort, RideResult, RoadLoad, Seat,
    SensorResult, TimeMetrics, FLOOR_SENSOR, SEAT_PAN_SENSOR,
};
pub(crate) use result::{responding, road_supports};
