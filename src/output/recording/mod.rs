//! Rerun recordings (`.rrd`, rerun 0.36.3): a simulated trajectory ([`record_trajectory`],
//! [`record_trajectory_with`]) or the animated vibration modes ([`record_modes`]) of a posture, drawn in 3-D
//! from the URDF visuals, with time series of inputs, sensor accelerations and support and coupling forces,
//! and a blueprint that lays them out with the 3-D view looking at the sagittal plane from the right (−y).
//!
//! The entity tree (docs/recordings.md has the full table):
//!
//! ```text
//! world                                 ViewCoordinates FLU (x forward, y left, z up), static
//! world/body/<body>                     Transform3D: the body frame (x, 0, z), pitch about +y
//! world/body/<body>/{boxes,cylinders,spheres}   the URDF visuals in the body frame, static
//! world/body/<body>/surfaces/<support>  assemblies: an occupant support (seat pan, backrest, floor) fixed
//!                                       on the vehicle body or seat that carries it, static
//! world/supports/<support>              Transform3D: the support frame (moved by its input)
//! world/supports/<support>/surface      a thin translucent box under the surface (its z axis is the normal), static
//! world/road, world/road/profile        rides: the road line (static) in a frame moving back at the speed
//! world/couplings/<coupling>            LineStrips3D: a spring (zig-zag) from behind b's surface to the body point a,
//!                                       coloured by force (trajectories) or by the mode's force change (modes)
//! world/couplings/<coupling>/force      Arrows3D from a: the force on the body (modes: the linear force, preload +
//!                                       the mode's change, scaled per mode); no arrow while lifted off / in tension
//! world/couplings/<coupling>/tension    Points3D, modes only: a label while the linear mode puts a one-sided
//!                                       contact in tension ("in tension (lift-off in the nonlinear body)")
//! world/joint_springs/<dof>             LineStrips3D: a seat suspension's spring (a prismatic joint's)
//! world/colour_scale                    Points3D: labelled colour swatches (the colour scales, N) beside the body
//!                                       (an assembly's trajectory: `…/vehicle`, `…/occupant`, one per view)
//! world/sensors                         Points3D, labelled with the sensor names (an assembly's: the vehicle's)
//! world/sensor_labels[/leaders]         assemblies: the occupant's sensor labels in a column behind it, lines
//!                                       to their sensors (the occupant's view only)
//! world/mode_label                      Points3D, modes only: "mode k of N: f Hz, ζ" above the head
//! info                                  TextDocument (markdown), static
//! modes/current                         TextDocument, modes only: the current mode
//! plots/inputs/u_<channel>_<dir>        Scalars: input acceleration (m/s², rad/s²); rides: <channel>_elevation (m)
//! plots/sensors/a_<sensor>_<x|z|pitch>  Scalars: sensor acceleration
//! plots/supports/F_<support>_<x|z>      Scalars: force the support exerts on the body (N)
//! plots/couplings/<coupling>_<normal|shear>   Scalars: coupling spring–damper force (N)
//! plots/coordinates/q_<dof>             Scalars, modes only: coordinate − equilibrium (m or rad)
//! modes/timeline                        StateChange, modes only: one labelled segment per mode
//! ```
//!
//! A series that is identically zero over the recording (e.g. `u_seat_x` when only z is excited) is not
//! logged, and one identical to another of its plot (a rigid body's pitch at several sensors) is drawn
//! once; `info` names both. A trajectory keeps at most [`DEFAULT_FRAME_RATE_HZ`] frames per simulated
//! second unless told otherwise ([`TrajectoryOptions`]). Everything that moves is on the `sim_time`
//! timeline (seconds); mode recordings also have a `frame` sequence timeline; the `log_time` timeline is
//! disabled. Files are written atomically ([`file`]).
//!
//! The files: `style` (sizes, colours, scales), `scene` (the drawing of a model and its motion),
//! `assembly` (a vehicle with its occupant: the occupant's view, label column and the parts' scales),
//! `framing` (eyes that fit a box, label columns that do not crowd),
//! `blueprint` (plots and layout), `file` (paths and atomic writing), `trajectory` and `modes` (the two
//! kinds of recording), `error`.

mod assembly;
mod blueprint;
mod error;
pub mod file;
mod framing;
mod modes;
mod scene;
mod style;
mod trajectory;

pub use error::RecordingError;
pub use file::{default_path, resolve_path, DEFAULT_DIR};
pub use modes::record_modes;
pub use style::{
    DEFAULT_FRAME_RATE_HZ, FRAME, MODES_APP_ID, SIMULATION_APP_ID, SIM_TIME, TENSION_LABEL,
};
pub use trajectory::{
    record_trajectory, record_trajectory_with, FrameCap, RoadLine, TrajectoryOptions,
};
