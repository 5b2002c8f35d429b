//! `coopdyn`: the default demo, and the inspection / generation commands.
//!
//! `coopdyn pairs` lists compiled-in pairs; `coopdyn eval --pair NAME` evaluates kernels on JSON
//! states from stdin; `coopdyn gen PAIR.toml --out DIR` writes a standalone no_std crate that builds where it is written.

mod cli;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "coopdyn",
    version,
    about = "Generated closed-chain dynamics and control for dual-arm manipulation"
)]
struct Args {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// List the compiled-in pairs (name, joints per arm, distribution).
    Pairs,
    /// Read `{"states": [{"q": [...], "qd": [...]}, ...]}` from stdin, write the kernels' values as JSON.
    Eval {
        /// The pair's name (see `coopdyn pairs`).
        #[arg(long)]
        pair: String,
    },
    /// Time the full control tick (p50/p99/max over a long run) and every kernel of a pair.
    Bench {
        /// The pair's name (see `coopdyn pairs`); required unless `--table`.
        #[arg(long)]
        pair: Option<String>,
        /// Ticks timed one by one for the latency percentiles.
        #[arg(long, default_value_t = 200_000)]
        iterations: usize,
        /// Closure-consistent states cycled through.
        #[arg(long, default_value_t = 256)]
        states: usize,
        /// Print the README's performance table (markdown) for every compiled-in pair instead.
        #[arg(long)]
        table: bool,
        /// `PAIR=FILE`: output of the Pinocchio baseline (pin_tick) to compare PAIR with (repeatable).
        #[arg(long)]
        pinocchio: Vec<String>,
        /// The table's date line.
        #[arg(long)]
        date: Option<String>,
        /// The table's machine line.
        #[arg(long)]
        machine: Option<String>,
        /// How coopdyn and the baseline were built, for the table's first line (default: the
        /// plain `cargo build --release` and the baseline's C++ -O3).
        #[arg(long)]
        build: Option<String>,
    },
    /// Run a scenario on a bundled pair in the closed-loop simulator; write a CSV and PNG plots.
    Simulate {
        /// The pair's name (see `coopdyn pairs`); default ur5_pair (for depascali_bar: P's own
        /// end-effector set-up unless a pair is given).
        #[arg(long)]
        pair: Option<String>,
        /// lift_translate_rotate, hold, decoupling, circle and egeland_sagli (planar pairs), or
        /// depascali_bar.
        #[arg(long, default_value = "lift_translate_rotate")]
        scenario: String,
        /// The output folder.
        #[arg(long, default_value = "out/simulate")]
        out: PathBuf,
        /// Plant mismatch: factor on the object's mass (the controller keeps the nominal one).
        #[arg(long, default_value_t = 1.0)]
        mass_factor: f64,
        /// Plant mismatch: factor on the object's rotational inertia.
        #[arg(long, default_value_t = 1.0)]
        inertia_factor: f64,
        /// Standard deviation of white joint-torque noise (N m), seeded.
        #[arg(long, default_value_t = 0.0)]
        torque_noise: f64,
        /// For a pair with a moving `[base]`: run it welded, floating or thruster-driven
        /// (default: its pair.toml kind).
        #[arg(long, value_parser = ["fixed", "free_floating", "free_flying"])]
        base: Option<String>,
    },
    /// Generate the kernels of one pair as a standalone no_std crate.
    Gen {
        /// The pair.toml to read.
        config: PathBuf,
        /// The folder to write the crate into.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the resolved model (joints, frames, lumped masses) instead of / besides generating.
        #[arg(long)]
        emit_model: bool,
        /// The `coopdyn-runtime` dependency written into the crate's Cargo.toml, for a runtime
        /// you publish yourself (e.g. `'{ version = "0.1", registry = "ours" }'`); by default the
        /// runtime's sources are copied into the crate (`vendor/`), which then builds anywhere.
        #[arg(long)]
        runtime_dep: Option<String>,
        /// With `--runtime-dep`: the `coopdyn-tools` dependency of the crate's `std` feature
        /// (without it the crate has no `std` feature).
        #[arg(long)]
        tools_dep: Option<String>,
    },
}

fn main() -> ExitCode {
    let args = Args::parse();
    let result = match args.command {
        None => cli::demo::run(),
        Some(Command::Pairs) => cli::pairs::run(),
        Some(Command::Eval { pair }) => cli::eval::run(&pair),
        Some(Command::Bench {
            pair,
            iterations,
            states,
            table,
            pinocchio,
            date,
            machine,
            build,
        }) => cli::bench::dispatch(
            pair.as_deref(),
            &cli::bench::Options { iterations, states },
            table,
            &pinocchio,
            &cli::bench_table::Sitting {
                date: date.as_deref(),
                machine: machine.as_deref(),
                build: build.as_deref(),
            },
        ),
        Some(Command::Simulate {
            pair,
            scenario,
            out,
            mass_factor,
            inertia_factor,
            torque_noise,
            base,
        }) => cli::simulate::run(
            pair.as_deref(),
            &scenario,
            base.as_deref(),
            &out,
            &cli::simulate::PlantOptions {
                mass_factor,
                inertia_factor,
                torque_noise,
            },
        ),
        Some(Command::Gen {
            config,
            out,
            emit_model,
            runtime_dep,
            tools_dep,
        }) => cli::gen_crate::run(
            &config,
            out.as_deref(),
            emit_model,
            runtime_dep.as_deref(),
            tools_dep.as_deref(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
