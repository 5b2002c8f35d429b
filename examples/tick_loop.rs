//! `track_tick_in` (its state kept from tick to tick) of one compiled-in pair in a plain loop, for
//! instruction counts and profilers (`scripts/tick_instructions.sh` runs it under callgrind twice
//! and prints instructions per tick: deterministic, unlike wall time on a shared machine).
//!
//! `cargo run --release --features all-pairs --example tick_loop -- PAIR TICKS [VIA]`
//! (environment: `STATES`, closure-consistent states cycled through, default 64; `SEED`, default
//! 7; `PART`, `track_tick` (default), `tick` or `impedance_tick`). `VIA` is `registry` (default:
//! the registry's timed `PART`), `c` (`coopdyn_<pair>_track_tick` through its pointer, the C ABI)
//! or `rust` (`ClosedChain::track_tick` on the C run's ring), so that callgrind can count the C
//! ABI's cost per tick (`c` and `rust` time `track_tick` whatever `PART` says).

use coopdyn_tools::registry::{TimedPart, closed_state_ring};

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "ur5_pair".into());
    let ticks: u64 = match args.next().map(|s| s.parse()) {
        None => 10_000,
        Some(Ok(n)) => n,
        Some(Err(e)) => {
            eprintln!("error: TICKS must be a count: {e}");
            std::process::exit(2);
        }
    };
    let Some(cc) = coopdyn_generated::PAIRS
        .iter()
        .find(|c| c.model().name == name)
    else {
        eprintln!("error: no compiled-in pair `{name}` (build with --features all-pairs?)");
        std::process::exit(2);
    };
    let states = match closed_state_ring(
        cc.model(),
        std::env::var("STATES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(64),
        std::env::var("SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(7),
    ) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let part = match std::env::var("PART").as_deref() {
        Ok("impedance_tick") => TimedPart::ImpedanceTick,
        Ok("tick") => TimedPart::Tick,
        _ => TimedPart::TrackTick,
    };
    use coopdyn_capi::bench::Via;
    let timed = match args.next().as_deref() {
        None | Some("registry") => cc.time_part(part, &states, ticks),
        Some(via @ ("c" | "rust")) => match coopdyn_capi::bench::find(&name) {
            Some(time) => time(&states, ticks, if via == "c" { Via::C } else { Via::Rust }),
            None => Err(format!("pair `{name}` has no C ABI in this build")),
        },
        Some(other) => Err(format!("VIA must be registry, c or rust, not `{other}`")),
    };
    match timed {
        Ok(d) => println!("{name}: {ticks} ticks in {:.3} ms", d.as_secs_f64() * 1e3),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
