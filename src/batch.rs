//! What a batch or sweep is (its plan, its `--vary` perturbations) and how it is cut into shards; validation
//! batches and ride sweeps share it, and `merge` checks shards against it.
//!
//! Batches: what a batch or a sweep is (its plan) and how it is cut into shards for a cluster's array job.
//! Validation batches (`validate --variants`) and ride sweeps (`ride --road A,B --speed ...`) share these,
//! and `seatdyn merge` checks with them that shards belong together. Nothing here computes anything.

use serde::{Deserialize, Serialize};

/// One `--vary PATH=±PCT` request; `path` may end in `*` or contain one `*` (a glob over the posture's
/// parameter paths, e.g. `joints.*.stiffness`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vary {
    /// Parameter path or glob.
    pub path: String,
    /// Half-width of the uniform relative perturbation, percent (0 < pct < 100).
    pub pct: f64,
}

/// A `--vary` or `--shard` text that does not parse: what is wrong and how to write it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ArgumentError(pub String);

impl std::str::FromStr for Vary {
    type Err = ArgumentError;
    fn from_str(s: &str) -> Result<Self, ArgumentError> {
        let hint =
            "write PATH=±PCT, e.g. `joints.lumbar.stiffness=±20` or `couplings.*.damping=±30`";
        let bad = |what: String| ArgumentError(format!("`{s}`: {what}"));
        let (path, pct) = s
            .split_once('=')
            .ok_or_else(|| bad(format!("no `=`; {hint}")))?;
        let pct = pct
            .trim()
            .trim_start_matches(['±', '+'])
            .trim_end_matches('%');
        let pct: f64 = pct
            .parse()
            .map_err(|_| bad(format!("`{pct}` is not a percentage; {hint}")))?;
        if !(pct > 0.0 && pct < 100.0) {
            return Err(bad(
                "the perturbation must be between 0 and 100 % (a factor 1 ± pct/100 stays positive)"
                    .into(),
            ));
        }
        Ok(Vary {
            path: path.trim().to_string(),
            pct,
        })
    }
}

/// `--shard K/N`: this process computes the variants `i` with `i % N == K − 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = ArgumentError;
    fn from_str(s: &str) -> Result<Self, ArgumentError> {
        let bad = || {
            ArgumentError(format!(
                "`{s}`: write K/N with 1 ≤ K ≤ N, e.g. `--shard 3/16` (array job 3 of 16)"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

impl Shard {
    /// The whole run as one shard.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// The variant indices of this shard.
    pub fn indices(&self, variants: usize) -> impl Iterator<Item = usize> + '_ {
        (self.k - 1..variants).step_by(self.n)
    }
}

/// What a batch run is: the same plan on every shard, so `seatdyn merge` can check they belong together.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Number of variants in the whole study.
    pub variants: usize,
    /// The perturbations.
    pub vary: Vec<Vary>,
    /// The seed.
    pub seed: u64,
    /// Posture names, in run order.
    pub postures: Vec<String>,
}
