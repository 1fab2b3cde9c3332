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
            // One line on stderr: the first line of clap's message.
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("error: invalid arguments");
            eprintln!("{first}");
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

fn run(cli: args::Cli) -> Result<(), String> {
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
