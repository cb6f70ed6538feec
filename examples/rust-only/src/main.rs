//! `rust-only [SIZE] [T_END] [OUT]`: build the plane silo in Rust
//! ([`rust_only::plane_silo`]; default element size 0.047 m, 1 s) and run
//! it into `OUT` (default `runs/rust-only`), writing the files `mpm run`
//! writes; prints the mean flow rate against Beverloo's.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let mut number = |default: f64| {
        args.next().map_or(Ok(default), |a| {
            a.parse::<f64>().map_err(|e| format!("{a}: {e}"))
        })
    };
    let (size, t_end) = match (number(0.047), number(1.0)) {
        (Ok(s), Ok(t)) => (s, t),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let out = std::env::args()
        .nth(3)
        .map_or_else(|| PathBuf::from("runs/rust-only"), PathBuf::from);
    let mut built = match rust_only::plane_silo(size, t_end).build() {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let beverloo = built.beverloo;
    let mut shown = 0.0;
    let run = mpm_io::run(&mut built, "", &out, &mut |p| {
        if p.time >= shown {
            println!("t = {:.2} / {:.2} s, step {}", p.time, p.t_end, p.step);
            shown += 0.1;
        }
    });
    match run {
        Ok((summary, None)) => {
            println!(
                "done: {} steps, mean flow rate {:.1} kg/(m s) (Beverloo {:.1}), output in {}",
                summary.steps,
                summary.flow_rate_mean.unwrap_or(0.0),
                beverloo.unwrap_or(f64::NAN),
                out.display()
            );
            ExitCode::SUCCESS
        }
        Ok((_, Some(e))) => {
            eprintln!("error: the run stopped early: {e}");
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
