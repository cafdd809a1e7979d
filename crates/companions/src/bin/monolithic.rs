//! `spurdyn-monolithic`: the paper drive with the default motor and wing,
//! integrated as one ODE, written as CSV (the co-simulation's reference).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use spurdyn_companions::defaults::{MOTOR, WING, drive};
use spurdyn_companions::system::{Coupled, Monolithic};

/// Runs the drive + motor + wing system monolithically from rest.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    /// End of the run (s).
    #[arg(long, default_value_t = 6.0)]
    stop: f64,
    /// Time between output rows (s).
    #[arg(long, default_value_t = 1e-3)]
    interval: f64,
    /// Multiplies the integrator's tolerances.
    #[arg(long, default_value_t = 1.0)]
    tolerance_scale: f64,
    /// CSV file to write.
    out: PathBuf,
}

fn run(args: &Args) -> Result<(), String> {
    for (name, value) in [
        ("--stop", args.stop),
        ("--interval", args.interval),
        ("--tolerance-scale", args.tolerance_scale),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(format!("{name} = {value} is out of range: allowed > 0"));
        }
    }
    let drive = drive(&WING)?;
    let mut run = Monolithic::new(
        Coupled::new(drive, MOTOR, WING)?,
        0.0,
        0.0,
        args.tolerance_scale,
    );
    let file = std::fs::File::create(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let mut out = std::io::BufWriter::new(file);
    let write_error = |e: std::io::Error| format!("cannot write {}: {e}", args.out.display());
    writeln!(out, "t,motor_speed,speed_reference,motor_torque,current,load_angle,load_speed,lte,reaction_torque,tip_displacement")
        .map_err(write_error)?;
    let rows = (args.stop / args.interval).round() as u64;
    for k in 0..=rows {
        let t = k as f64 * args.interval;
        run.advance_to(t, 0.0).map_err(|e| e.to_string())?;
        let s = run.sample(0.0);
        writeln!(
            out,
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            s.t,
            s.motor_speed,
            s.speed_reference,
            s.motor_torque,
            s.current,
            s.load_angle,
            s.load_speed,
            s.lte,
            s.reaction_torque,
            s.tip_displacement
        )
        .map_err(write_error)?;
    }
    out.flush().map_err(write_error)
}

fn main() -> ExitCode {
    match run(&Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("spurdyn-monolithic: {e}");
            ExitCode::FAILURE
        }
    }
}
