//! `seatdyn validate --variants N --vary PARAM=±PCT … [--seed S] [--shard K/N]` and `seatdyn merge`:
//! Monte Carlo sensitivity of every validation check (docs/batches.md).

use std::path::{Path, PathBuf};

use anyhow::Context;
use seatdyn::batch::{Plan, Shard, Vary};
use seatdyn::model::Model;
use seatdyn::output::variants;
use seatdyn::validation::sensitivity::{self, batch_checks, batch_grid};

/// Options of a Monte Carlo batch (part of `seatdyn validate`).
#[derive(clap::Args, Debug, Clone)]
pub struct BatchArgs {
    /// Run N random variants of every posture instead of the nominal validation (needs --vary and
    /// --report). Each variant is judged by every check on 300 log-spaced frequencies, 0.5–20 Hz.
    #[arg(long, value_name = "N")]
    pub variants: Option<usize>,
    /// Perturb a parameter uniformly within ±PCT % of its posture value, e.g.
    /// `joints.lumbar.stiffness=±20`; one `*` globs (`couplings.*.damping=±30`). Repeatable; a later,
    /// more specific entry overrides a glob for its parameter. `seatdyn fit --help` lists the paths.
    #[arg(long, value_name = "PATH=±PCT")]
    pub vary: Vec<Vary>,
    /// Seed of the variants: the same seed gives the same variants on any machine and any sharding.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Compute only shard K of N (variants i with i mod N = K−1) and write partial files for
    /// `seatdyn merge`, e.g. `--shard $SLURM_ARRAY_TASK_ID/16`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// The most variants one process computes: each holds its check rows (about 1 kB), so 10⁷ is ~10 GB at
/// most; larger studies are split into shards.
pub const MAX_VARIANTS_PER_RUN: usize = 10_000_000;

/// The worker threads for `--threads`: 0 (or none) is every core; more than 8 per core is refused (the
/// work is CPU-bound, so they would only contend).
pub fn threads(requested: Option<usize>) -> anyhow::Result<usize> {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let n = requested.unwrap_or(0);
    anyhow::ensure!(
        n <= 8 * cores,
        "--threads {n}: at most {} on this machine (8 per core; {cores} cores)\n  hint: the batch is CPU-bound: one thread per core (the default) is fastest",
        8 * cores
    );
    Ok(n)
}

/// Runs the batch over the postures at `paths` and writes its files into `report`.
pub fn run(paths: &[PathBuf], args: &BatchArgs, report: Option<&Path>) -> anyhow::Result<()> {
    let variants = args.variants.unwrap_or(0);
    anyhow::ensure!(variants > 0, "--variants must be at least 1");
    anyhow::ensure!(
        !args.vary.is_empty(),
        "--variants needs at least one --vary PATH=±PCT (e.g. --vary 'joints.*.stiffness=±20')"
    );
    let report = report.context("--variants needs --report DIR (where the batch files go)")?;
    // Each variant is judged by `batch_checks` alone, so it carries only the sensors they read.
    let models = paths
        .iter()
        .map(|p| Model::load(p).map(|m| sensitivity::batch_model(&m)))
        .collect::<Result<Vec<_>, _>>()?;
    let plan = Plan {
        variants,
        vary: args.vary.clone(),
        seed: args.seed,
        postures: models.iter().map(|m| m.name.clone()).collect(),
    };
    let shard = args.shard.unwrap_or(Shard::ALL);
    let count = shard.indices(variants).count();
    anyhow::ensure!(
        count <= MAX_VARIANTS_PER_RUN,
        "--variants {variants}: {count} variants in one run; at most {MAX_VARIANTS_PER_RUN} (their results are held in memory)\n  hint: split the study with --shard K/N into runs of at most {MAX_VARIANTS_PER_RUN} variants each and join them with `seatdyn merge` (docs/cluster.md)"
    );
    let threads = threads(args.threads)?;
    let bar = super::count_bar(count as u64, "variants");
    let freqs = batch_grid();
    let check = |systems: &[&seatdyn::analysis::Linearised]| batch_checks(systems, &freqs);
    let tick = || bar.inc(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let started = std::time::Instant::now();
    let results = pool.install(|| sensitivity::run(&models, &plan, shard, &check, &tick))?;
    bar.finish_and_clear();
    let (checks, params) = sensitivity::rows(&results);
    let unstable = |r: &&sensitivity::VariantResult| {
        r.error
            .as_deref()
            .is_some_and(|e| e.contains("statically unstable"))
    };
    let n_unstable = results.iter().filter(unstable).count();
    if n_unstable > 0 {
        eprintln!(
            "warning: {n_unstable} of {count} variants are statically unstable (a motion grows away from the equilibrium): they have no FRF to judge and are left out of the statistics"
        );
    }
    let failed_equilibrium = results.iter().filter(|r| r.error.is_some()).count() - n_unstable;
    let written = pool.install(|| variants::write(report, &plan, args.shard, &checks, &params))?;
    eprintln!(
        "{count} variants x {} postures in {:.2} s ({failed_equilibrium} without equilibrium); wrote {}",
        models.len(),
        started.elapsed().as_secs_f64(),
        super::list_paths(&written.paths)
    );
    if args.shard.is_none() {
        print_summary(&written.summaries)?;
    }
    Ok(())
}

fn print_summary(summaries: &[sensitivity::Summary]) -> anyhow::Result<()> {
    say!(
        "{:<26} {:<26} {:>6} {:>7} {:>10} {:>10} {:>10}  most correlated parameter",
        "check",
        "posture",
        "n",
        "passed",
        "p05",
        "p50",
        "p95"
    )?;
    for s in summaries {
        if s.n == 0 {
            say!(
                "{:<26} {:<26} {:>6} {:>7}  not applicable in this batch",
                s.id,
                s.posture,
                0,
                "n/a"
            )?;
            continue;
        }
        let top = s
            .correlations
            .iter()
            .filter(|(_, r)| r.is_finite())
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|(p, r)| format!("{p} (r = {r:+.2})"))
            .unwrap_or_default();
        // No finite measured value (every variant unstable or without an equilibrium): no percentiles.
        let stat = |v: f64| {
            if v.is_finite() {
                format!("{v:>10.4}")
            } else {
                format!("{:>10}", "n/a")
            }
        };
        say!(
            "{:<26} {:<26} {:>6} {:>6.1}% {} {} {}  {top}",
            s.id,
            s.posture,
            s.n,
            100.0 * s.pass_rate,
            stat(s.p05),
            stat(s.p50),
            stat(s.p95)
        )?;
    }
    Ok(())
}

/// Combines the partial files of the shards of one study.
///
/// Reads every `plan-K-of-N.json` (and its `variants-`/`parameters-K-of-N.csv`) in the given
/// directories, checks that all N shards of one study are there (same plan, none missing or twice), and
/// writes the whole study's variants.csv, parameters.csv, summary.csv, sensitivity.csv and plan.json.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// Directories holding shard files (the --report directories of the shards).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Where the merged study goes.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Runs `seatdyn merge`.
pub fn merge(args: &MergeArgs) -> anyhow::Result<()> {
    seatdyn::output::ride::refuse_mixed_shards(&args.dirs)?;
    let written = if seatdyn::output::ride::holds_ride_shards(&args.dirs) {
        seatdyn::output::ride::merge_sweep(&args.dirs, &args.output)?
    } else {
        variants::merge(&args.dirs, &args.output)?
    };
    eprintln!("merged into {}", super::list_paths(&written));
    Ok(())
}
