//! `seatdyn ride`: a vehicle posture on a road at a speed, every sensor judged the ISO 2631-1 way; a
//! grid of roads × speeds is a sweep (rayon, `--shard K/N` + `seatdyn merge`). docs/ride.md.

use std::path::PathBuf;

use anyhow::Context;
use seatdyn::analysis::time::trajectory::Trajectory;
use seatdyn::batch::Shard;
use seatdyn::output::atomic::write_atomic;
use seatdyn::output::guard::ReadFiles;
use seatdyn::output::recording::{record_trajectory_with, FrameCap, RoadLine, TrajectoryOptions};
use seatdyn::output::ride::{self as files, RidePlan};
use seatdyn::ride::road::RoadSpec;
use seatdyn::ride::spectral::DEFAULT_POINTS;
use seatdyn::ride::speed::parse_speeds;
use seatdyn::ride::sweep::{evaluate_observed, sweep, RideMethod, Vehicle};
use seatdyn::ride::RideResult;

/// Arguments of `seatdyn ride`.
#[derive(clap::Args, Debug)]
pub struct RideArgs {
    /// The vehicle posture (YAML), or an assembly of an occupant on a vehicle (docs/ride.md): each input
    /// channel moves the road supports under one axle in z.
    pub posture: PathBuf,
    /// The road: `iso8608:C` (class A–H), `iso8608:gd=256e-6,w=2`, `bump:height=0.05,length=0.5`,
    /// `step:height=0.03`, `pothole:depth=0.05,length=0.4`, `polyline:0,0;10,0.05`, `csv:PROFILE.csv`;
    /// a class list `A,B,C,D` (or repeating --road) sweeps the roads.
    #[arg(long, required = true, value_name = "ROAD")]
    pub road: Vec<String>,
    /// Speed, m/s: `20`, a list `10,20,30` or a range `10:40:5` (a sweep).
    #[arg(long, value_name = "V|FROM:TO:STEP")]
    pub speed: String,
    /// Exact linear evaluation: FRF × road PSD with the axles' delays as cross-spectra (random roads).
    #[arg(long, conflicts_with_all = ["duration", "seed", "dt"])]
    pub spectral: bool,
    /// Frequencies of the spectral integration (log-spaced over the road's band).
    #[arg(long, default_value_t = DEFAULT_POINTS, requires = "spectral")]
    pub points: usize,
    /// Evaluated time (s) of the time domain: one period of the random road (default 600); on a profile,
    /// until the vehicle has passed it and settled.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Seed of a random road in the time domain: the same seed gives the same road on any machine.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Time step of the time domain (s); the weightings need 1/dt ≥ 160 Hz.
    #[arg(long)]
    pub dt: Option<f64>,
    /// Daily exposure (h): adds A(8) and the daily VDV of every sensor.
    #[arg(long = "exposure-h", value_name = "H")]
    pub exposure_h: Option<f64>,
    /// Write the ride as JSON (a list of rides for a sweep).
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    /// Write the results table (one row per road, speed, sensor and direction) as CSV.
    #[arg(short, long, value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    /// Write a sweep's files into DIR: ride.csv, ride.svg (a_w against speed per road), ride-plan.json.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// Compute only shard K of N of the grid (cells i with i mod N = K−1) into --report, for `seatdyn merge`.
    #[arg(long, value_name = "K/N", requires = "report")]
    pub shard: Option<Shard>,
    /// Worker threads of a sweep (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// The sensor whose vertical a_w the sweep's SVG plots (default: the first).
    #[arg(long, value_name = "SENSOR")]
    pub plot_sensor: Option<String>,
    /// Write a Rerun recording of a time-domain ride (`.rrd`, atomically): the vehicle on its road, a bare
    /// file name goes into `recordings/`, as `simulate --record`. One road and speed.
    #[arg(long, value_name = "RUN.rrd", conflicts_with = "spectral")]
    pub record: Option<PathBuf>,
    /// The recording's frame cap: at most this many frames per simulated second (the steps are thinned as
    /// the ride runs, so a 600 s ride does not keep 600 000 samples).
    #[arg(long, value_name = "HZ", default_value_t = seatdyn::output::recording::DEFAULT_FRAME_RATE_HZ, requires = "record")]
    pub record_rate: f64,
}

/// Spacing of the road line's points (m): finer than a tyre's contact, coarse enough for a long ride.
const ROAD_LINE_STEP_M: f64 = 0.02;

/// Runs `seatdyn ride`.
pub fn run(args: &RideArgs) -> anyhow::Result<()> {
    if let Some(h) = args.exposure_h {
        super::check_exposure_h(h)?;
    }
    let sys = super::load_system(&args.posture)?;
    let mut read = ReadFiles::of_model(&sys.model);
    let mut roads: Vec<RoadSpec> = Vec::new();
    for text in &args.road {
        if let Some(path) = text.strip_prefix("csv:") {
            read.add_as(std::path::Path::new(path.trim()), "the road profile");
        }
        roads.extend(RoadSpec::parse_list(text)?);
    }
    let record = args
        .record
        .as_deref()
        .map(super::simulate::recording_path)
        .transpose()?;
    super::refuse_inputs(
        &read,
        [&args.json, &args.output, &record]
            .into_iter()
            .flatten()
            .map(|p| p.as_path()),
    )?;
    refuse_report_and_warn_steps(args, &read, &roads)?;
    let speeds = parse_speeds(&args.speed)?;
    if record.is_some() && roads.len() * speeds.len() != 1 {
        anyhow::bail!(
            "--record: a recording is of one ride; give one --road and one --speed (this is a sweep of {} rides)",
            roads.len() * speeds.len()
        );
    }
    let method = method_of(args);
    let vehicle = Vehicle::new(&sys)?;
    check_vehicle_stability(args, &sys, &vehicle)?;
    let plot_sensor = plot_sensor(args, &sys.model)?;
    let plan = RidePlan {
        posture: sys.model.name.clone(),
        roads: roads.iter().map(RoadSpec::label).collect(),
        speeds: speeds.clone(),
        method,
        exposure_h: args.exposure_h,
        plot_sensor,
    };
    let threads = super::batch::threads(args.threads)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let started = std::time::Instant::now();
    let shard = args.shard.unwrap_or(Shard::ALL);
    let results = match &record {
        Some(path) => vec![(
            0,
            record_ride(
                &vehicle,
                (&roads[0], speeds[0]),
                method,
                (args.exposure_h, args.record_rate),
                path,
            )?,
        )],
        None => {
            pool.install(|| sweep(&vehicle, &roads, &speeds, method, args.exposure_h, shard))?
        }
    };
    let elapsed = started.elapsed().as_secs_f64();
    ensure_finite(&sys, &results)?;
    let rows: Vec<seatdyn::output::table::Record> = results
        .iter()
        .flat_map(|(i, r)| files::csv_rows(*i, r))
        .collect();
    match results.as_slice() {
        [(_, one)] if args.shard.is_none() => print_summary(one)?,
        _ if args.shard.is_none() => print_sweep(&results, &plan.plot_sensor)?,
        _ => {}
    }
    write_outputs(args, &plan, &results, &rows, elapsed)
}

/// How the rides are evaluated, from the arguments.
fn method_of(args: &RideArgs) -> RideMethod {
    if args.spectral {
        RideMethod::Spectral {
            points: args.points,
        }
    } else {
        RideMethod::Time {
            duration: args.duration,
            seed: args.seed.unwrap_or(1),
            dt: args.dt.unwrap_or(1e-3),
        }
    }
}

/// Writes what was asked for: `--json`, `-o` (the table) and `--report` (a sweep's folder).
fn write_outputs(
    args: &RideArgs,
    plan: &RidePlan,
    results: &[(usize, RideResult)],
    rows: &[seatdyn::output::table::Record],
    elapsed: f64,
) -> anyhow::Result<()> {
    if let Some(path) = &args.json {
        let value = match results {
            [(_, one)] => files::ride_json(one),
            many => {
                serde_json::Value::Array(many.iter().map(|(_, r)| files::ride_json(r)).collect())
            }
        };
        write_atomic(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &value)?;
            writeln!(w)
        })
        .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.output {
        write_atomic(path, |w| files::write_csv(w, rows))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(dir) = &args.report {
        let written = files::write_sweep(dir, plan, args.shard, rows)?;
        eprintln!(
            "{} rides in {elapsed:.2} s; wrote {}",
            results.len(),
            super::list_paths(&written)
        );
    }
    Ok(())
}

/// A linear result of a model that grows away from its equilibrium is meaningless (`--spectral` is
/// refused); a time run is still what the nonlinear model does (warned).
fn check_vehicle_stability(
    args: &RideArgs,
    sys: &seatdyn::mechanics::System,
    vehicle: &Vehicle,
) -> anyhow::Result<()> {
    if let Err(e) = seatdyn::analysis::linear::stability::check_stability(&sys.model, &vehicle.lin)
    {
        if args.spectral {
            return Err(e.into());
        }
        eprintln!("warning: {e}\n  (the ride is stepped in time, but the body will move away from the posture)");
    }
    Ok(())
}

/// The sensor the sweep plot shows: `--plot-sensor`, or the model's first.
fn plot_sensor(args: &RideArgs, model: &seatdyn::model::Model) -> anyhow::Result<String> {
    Ok(match &args.plot_sensor {
        Some(s) if model.sensors.iter().any(|x| &x.name == s) => s.clone(),
        Some(s) => anyhow::bail!(
            "--plot-sensor {s}: no such sensor (the posture has {})",
            model
                .sensors
                .iter()
                .map(|x| x.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        None => model
            .sensors
            .first()
            .map(|s| s.name.clone())
            .unwrap_or_default(),
    })
}

/// Refuses a `--report` folder whose files would replace an input, and warns of a profile that does not
/// start at the vehicle's rest height (a step under every tyre at t = 0).
fn refuse_report_and_warn_steps(
    args: &RideArgs,
    read: &ReadFiles,
    roads: &[RoadSpec],
) -> anyhow::Result<()> {
    if let Some(dir) = &args.report {
        let sfx = seatdyn::output::ride::shard_suffix(args.shard);
        let names = [
            format!("ride{sfx}.csv"),
            format!("ride-plan{sfx}.json"),
            "ride.svg".to_string(),
        ];
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        super::refuse_report_dir(read, dir, &names, &[])?;
    }
    for road in roads {
        if let RoadSpec::Profile(p) = road {
            let z0 = p.start_elevation();
            if z0 != 0.0 {
                eprintln!(
                    "warning: --road {}: the profile starts at {z0} m, but the vehicle stands at rest on z = 0: every tyre meets a step of {z0} m at t = 0\n  hint: give elevations relative to the start (subtract {z0} m)",
                    road.label()
                );
            }
        }
    }
    Ok(())
}

/// Refuses results that hold a number that is not finite, naming it and the ride.
fn ensure_finite(
    sys: &seatdyn::mechanics::System,
    results: &[(usize, RideResult)],
) -> anyhow::Result<()> {
    for (_, r) in results {
        seatdyn::output::finite::ensure_finite(
            r,
            &format!(
                "{} on road {} at {} m/s",
                sys.model.posture_file.display(),
                r.road.label(),
                r.speed_m_s
            ),
            "an input far out of range (a unit error) or a model that cannot be evaluated gives this",
        )?;
    }
    Ok(())
}

/// One time-domain ride whose run is written to the Rerun recording `path`, with the road the front axle
/// met drawn under the wheels.
fn record_ride(
    vehicle: &Vehicle,
    (road, speed): (&RoadSpec, f64),
    method: RideMethod,
    (exposure_h, rate): (Option<f64>, f64),
    path: &std::path::Path,
) -> anyhow::Result<RideResult> {
    let RideMethod::Time { dt, .. } = method else {
        anyhow::bail!("--record: only the time domain has a run to record (drop --spectral)");
    };
    super::check_record_rate(rate)?;
    let mut cap = FrameCap::new(Some(rate));
    let mut kept = Trajectory::default();
    // The front axle (no lag): its input is the road it meets, at s = v·t.
    let front = vehicle
        .axles
        .iter()
        .min_by(|a, b| a.lag_m.total_cmp(&b.lag_m))
        .context("the vehicle has no axle")?;
    let behind = vehicle.axles.iter().map(|a| a.lag_m).fold(0.0, f64::max) + 3.0;
    let mut profile: Vec<[f64; 2]> = Vec::new();
    let result = evaluate_observed(vehicle, road, speed, method, exposure_h, &mut |s| {
        let at = speed * s.t;
        if profile.is_empty() {
            profile.push([at - behind, s.u[front.input]]); // flat under the rear axle at the start
        }
        if profile
            .last()
            .is_some_and(|p| at - p[0] >= ROAD_LINE_STEP_M)
        {
            profile.push([at, s.u[front.input]]);
        }
        if cap.keep(s.t) {
            kept.samples.push(s.clone());
        }
    })?;
    let sys = vehicle.sys;
    let opts = TrajectoryOptions {
        max_frame_rate_hz: Some(rate),
        road: Some(RoadLine {
            speed_m_s: speed,
            front_x: front.x,
            profile,
            label: road.label(),
        }),
        note: format!(
            "The ride was stepped at {dt} s and thinned to the frame cap as it ran (fade-in and settling \
             included)."
        ),
        ..TrajectoryOptions::new(&sys.model.name)
    };
    super::write_recording(path, |p| record_trajectory_with(sys, &kept, p, &opts))?;
    Ok(result)
}

fn print_summary(r: &RideResult) -> anyhow::Result<()> {
    let duration = r
        .duration_s
        .map_or(String::new(), |d| format!(", {d:.1} s evaluated"));
    say!(
        "road {}, {} m/s, {}{duration}",
        r.road.label(),
        r.speed_m_s,
        r.method
    )?;
    say!(
        "  {:<14} {:>5} {:>3} {:>10} {:>10} {:>10} {:>10} {:>7}",
        "sensor",
        "dir",
        "W",
        "rms",
        "a_w",
        "VDV",
        "MTVV",
        "crest"
    )?;
    let opt = |x: Option<f64>, p: usize| x.map_or("-".to_string(), |x| format!("{x:.p$}"));
    for s in &r.sensors {
        say!(
            "  {:<14} {:>5} {:>3} {:>10.4} {:>10.4} {:>10} {:>10} {:>7}",
            s.sensor,
            s.direction.as_str(),
            s.weighting,
            s.rms,
            s.a_w,
            opt(s.time.map(|t| t.vdv), 4),
            opt(s.time.map(|t| t.mtvv), 4),
            opt(s.time.map(|t| t.crest_factor), 2)
        )?;
    }
    for c in &r.comfort {
        say!(
            "  comfort at {}: a_v = {:.4} m/s², {}",
            c.sensor,
            c.a_v,
            c.category
        )?;
    }
    for l in &r.road_loads {
        say!(
            "  road load at {}: static {:.0} N, dynamic r.m.s. {:.0} N (dynamic load coefficient {:.3})",
            l.support,
            l.static_n,
            l.rms_n,
            l.dlc
        )?;
    }
    if let Some(s) = &r.seat {
        say!(
            "  SEAT = a_w(seat_pan) / a_w(floor) = {:.4} / {:.4} = {:.4}",
            s.seat_pan_a_w,
            s.floor_a_w,
            s.seat
        )?;
    }
    if let Some((n, length)) = r.road_periods {
        say!(
            "  note: the road is {n} periods of one random road of {:.1} km (a table of one is bounded in memory); each period is an exact ISO 8608 sample, and the {:.1} s evaluated are the {n} periods whole",
            length / 1e3,
            r.duration_s.unwrap_or(0.0)
        )?;
    }
    for (c, f) in r.lift_off.iter().filter(|(_, f)| *f > 0.0) {
        say!(
            "  note: `{c}` lost contact {:.2} % of the time: the ride is nonlinear, the spectral result does not hold",
            100.0 * f
        )?;
    }
    for (s, d) in &r.daily {
        say!("  daily at {s} {}", super::exposure::daily_line(d))?;
    }
    Ok(())
}

/// One line per cell: the plotted sensor's vertical a_w and comfort.
fn print_sweep(results: &[(usize, RideResult)], sensor: &str) -> anyhow::Result<()> {
    say!(
        "{:<10} {:>8} {:>12}  comfort at {sensor}",
        "road",
        "v m/s",
        "a_w z m/s²"
    )?;
    for (_, r) in results {
        let a_w = r
            .sensors
            .iter()
            .find(|s| s.sensor == sensor && s.direction == seatdyn::model::Direction::Z)
            .map_or(f64::NAN, |s| s.a_w);
        let comfort = r
            .comfort
            .iter()
            .find(|c| c.sensor == sensor)
            .map_or("", |c| c.category.as_str());
        say!(
            "{:<10} {:>8} {:>12.4}  {comfort}",
            r.road.label(),
            r.speed_m_s,
            a_w
        )?;
    }
    Ok(())
}
