//! Command-line solver: reads a problem (file or stdin), prints the motion as JSON.
//!
//! Exit status: 0 on success; 2 when the input cannot be used (unreadable file,
//! invalid problem, method not applicable, solver not converged), with exactly
//! one line `field: reason` on stderr; 1 when the result cannot be written.

use std::ffi::OsString;
use std::io::{self, Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

const HELP: &str = "\
se3-motion: energy-optimal rigid-body motions on SE(3) (Belta & Kumar)

Usage:
  se3-motion [--pretty] [PROBLEM.json]
  se3-motion [--pretty] < PROBLEM.json

Reads a problem in the JSON problem format from the file, or from standard
input when no file (or `-`) is given, solves it and prints the motion as JSON
on standard output.

Problem (camelCase; see the README for every field and default):
  { \"kind\": \"geodesic\" | \"minimum-acceleration\",
    \"method\": \"auto\" | \"closed-form\" | \"projection\" | \"relaxation\",
    \"body\": { \"inertia\": [Gxx, Gyy, Gzz], \"mass\": m }  or  { \"box\": [a, b, c], \"mass\": m },
    \"start\": { \"rotation\": [σx, σy, σz]  or  \"quaternion\": [x, y, z, w],
               \"position\": [x, y, z], \"angularVelocity\": [..], \"velocity\": [..] },
    \"end\": { ... },
    \"samples\": 101, \"mesh\": .., \"tolerance\": .., \"maxIterations\": .., \"kinematics\": \"exact\" }

Result: kind, method, samples, times, poses (16 per sample, column-major 4x4), positions,
quaternions ([x, y, z, w]), rotationVectors, angularVelocities (body frame),
velocities, energy, iterations, residual; mesh and branch (relaxation),
singularityMargin (projection).

Options:
  --pretty      indent the output
  -h, --help    print this help
  -V, --version print the version

Exit status: 0 success; 2 bad input, with one line `field: reason` on stderr;
1 the output could not be written.
";

/// Where the problem comes from.
enum Input {
    Stdin,
    File(PathBuf),
}

struct Args {
    input: Input,
    pretty: bool,
}

enum Command {
    Solve(Args),
    Help,
    Version,
}

fn parse_args(args: impl Iterator<Item = OsString>) -> Result<Command, String> {
    let mut input = None;
    let mut pretty = false;
    let mut only_files = false;
    for arg in args {
        // Paths need not be UTF-8; options are.
        let text = arg.to_str();
        if !only_files {
            match text {
                Some("-h" | "--help") => return Ok(Command::Help),
                Some("-V" | "--version") => return Ok(Command::Version),
                Some("--pretty") => {
                    pretty = true;
                    continue;
                }
                Some("--") => {
                    only_files = true;
                    continue;
                }
                Some(option) if option.starts_with('-') && option != "-" => {
                    return Err(format!(
                        "arguments: unknown option {option:?}; see se3-motion --help"
                    ))
                }
                _ => {}
            }
        }
        if input.is_some() {
            return Err(format!(
                "arguments: expected at most one problem file, got another: {:?}",
                arg.to_string_lossy()
            ));
        }
        input = Some(if text == Some("-") && !only_files {
            Input::Stdin
        } else {
            Input::File(PathBuf::from(arg))
        });
    }
    Ok(Command::Solve(Args {
        input: input.unwrap_or(Input::Stdin),
        pretty,
    }))
}

fn read_input(input: &Input) -> Result<String, String> {
    match input {
        Input::Stdin => {
            let mut text = String::new();
            io::stdin()
                .read_to_string(&mut text)
                .map_err(|e| format!("stdin: cannot read the problem: {e}"))?;
            Ok(text)
        }
        Input::File(path) => std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the problem: {e}", path.display())),
    }
}

/// One line on stderr, whatever the message holds.
fn report(message: &str) {
    let line = message.replace(['\r', '\n'], " ");
    // If stderr itself is gone there is no one left to tell.
    let _ = writeln!(io::stderr().lock(), "{line}");
}

fn run(args: Args) -> ExitCode {
    let text = match read_input(&args.input) {
        Ok(text) => text,
        Err(message) => {
            report(&message);
            return ExitCode::from(2);
        }
    };
    let motion = match se3_motion::Problem::from_json(&text).and_then(|p| se3_motion::solve(&p)) {
        Ok(motion) => motion,
        Err(e) => {
            report(&e.to_string());
            return ExitCode::from(2);
        }
    };
    let stdout = io::stdout().lock();
    let mut out = io::BufWriter::with_capacity(1 << 16, stdout);
    let written = motion
        .write_json(&mut out, args.pretty)
        .and_then(|()| writeln!(out))
        .and_then(|()| out.flush());
    match written {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            report(&format!("stdout: cannot write the result: {e}"));
            ExitCode::from(1)
        }
    }
}

fn main() -> ExitCode {
    match parse_args(std::env::args_os().skip(1)) {
        Ok(Command::Help) => {
            print!("{HELP}");
            ExitCode::SUCCESS
        }
        Ok(Command::Version) => {
            println!("se3-motion {}", env!("CARGO_PKG_VERSION"));
            ExitCode::SUCCESS
        }
        Ok(Command::Solve(args)) => run(args),
        Err(message) => {
            report(&message);
            ExitCode::from(2)
        }
    }
}
