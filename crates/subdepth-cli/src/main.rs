//! The `subdepth` command-line tool.

mod args;
mod constants_cmd;
mod depth_cmd;
mod explain_cmd;
mod output;
mod plot_cmd;
mod progress;
mod refine_cmd;
mod reproduce_cmd;
mod schemes_cmd;
mod sweep_cmd;
mod verify_cmd;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = match args::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            eprintln!("{}", one_line(&e.to_string()));
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}

/// Clap's message as one line: its first paragraph (what is wrong, the missing arguments, the
/// possible values), without the usage and help hints.
fn one_line(text: &str) -> String {
    let mut parts: Vec<&str> = Vec::new();
    for line in text.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with("Usage:") || line.starts_with("For more information")
        {
            if parts.is_empty() {
                continue;
            }
            break;
        }
        parts.push(line);
    }
    let mut msg = parts.join(" ");
    if msg.is_empty() {
        msg = "error: invalid arguments".to_string();
    }
    // A preset or hand-typed rules: say every way.
    if msg.contains("required arguments were not provided") && msg.contains("--scheme") {
        msg.push_str(" (or --a0 and --a1, or --rules)");
    }
    msg
}

fn run(cli: args::Cli) -> Result<(), String> {
    if let Some(n) = cli.threads {
        subdepth_core::convolution::set_default_threads(n as usize);
    }
    match cli.command {
        args::Command::Schemes(a) => schemes_cmd::run(&a),
        args::Command::Constants(a) => constants_cmd::run(&a),
        args::Command::Depth(a) => depth_cmd::run(&a),
        args::Command::Reproduce(a) => reproduce_cmd::run(&a),
        args::Command::Plot(a) => plot_cmd::run(&a),
        args::Command::Verify(a) => verify_cmd::run(&a),
        args::Command::Refine(a) => refine_cmd::run(&a),
        args::Command::Explain(a) => explain_cmd::run(&a),
        args::Command::Sweep(a) => sweep_cmd::run(&a),
    }
}
