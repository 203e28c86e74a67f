//! The excitation kinds a spec may name: `sine`, `sweep`, `random`, `pulse`, `file`, with their keys and
//! usage lines (shown in hints). A closed enum, so every place that builds or describes a kind is checked
//! by the compiler.

/// One excitation kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A sine of fixed frequency and acceleration amplitude.
    Sine,
    /// A sine sweep (log or linear).
    Sweep,
    /// Band-limited Gaussian random vibration.
    Random,
    /// One transient (half-sine or bump).
    Pulse,
    /// A measured acceleration record from a CSV file.
    File,
}

impl Kind {
    /// Every kind, in the order hints list them.
    pub const ALL: [Kind; 5] = [
        Kind::Sine,
        Kind::Sweep,
        Kind::Random,
        Kind::Pulse,
        Kind::File,
    ];

    /// The name written in a spec.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Sine => "sine",
            Kind::Sweep => "sweep",
            Kind::Random => "random",
            Kind::Pulse => "pulse",
            Kind::File => "file",
        }
    }

    /// The kind a spec names, if any.
    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Every key the kind takes.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            Kind::Sine => &["freq", "accel", "phase_deg", "ramp"],
            Kind::Sweep => &["f0", "f1", "accel", "duration", "law", "ramp"],
            Kind::Random => &["band", "rms", "seed", "duration", "ramp"],
            Kind::Pulse => &["peak", "duration", "shape", "start"],
            Kind::File => &["path", "column", "time", "scale", "ramp"],
        }
    }

    /// The usage line, listing the keys with their units and defaults.
    pub fn usage(self) -> &'static str {
        match self {
            Kind::Sine => "sine(freq=Hz, accel=m/s² amplitude, [phase_deg=0], [ramp=s, default 2/freq])",
            Kind::Sweep => {
                "sweep(f0=Hz, f1=Hz, accel=m/s² amplitude, duration=s, [law=log|lin, default log], \
                 [ramp=s, default 2/f0 in and 2/f1 out])"
            }
            Kind::Random => {
                "random(band=A:B Hz, rms=m/s², seed=integer, [duration=s, default endless], \
                 [ramp=s, default 2/A])"
            }
            Kind::Pulse => {
                "pulse(peak=m/s², duration=s, [shape=halfsine|bump, default halfsine], [start=s, default 0])"
            }
            Kind::File => {
                "file(path=CSV, column=NAME (m/s²), [time=time_s], [scale=1], \
                 [ramp=s, default min(1, length/10)])"
            }
        }
    }

    /// `sine, sweep, random, pulse, file`.
    pub fn names() -> String {
        Kind::ALL.map(Kind::name).join(", ")
    }
}
