//! The `grainkit` command line: parse (`cli`), dispatch to one command (`commands`), report
//! the error and the exit code (0 success, 1 failure).

mod cli;
mod commands;
mod common;
mod report;

use clap::Parser;
use cli::{Cli, Command, DemCommand, ExportCommand, StudyCommand};
use grainkit::GkError;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("grainkit: error: {e}");
            ExitCode::from(1)
        }
    }
}

fn run(cmd: Command) -> Result<(), GkError> {
    match cmd {
        Command::Info(a) => commands::mesh::info(a),
        Command::Hull(a) => commands::mesh::hull(a),
        Command::Subdivide(a) => commands::meshing::subdivide(a),
        Command::Decimate(a) => commands::meshing::decimate(a),
        Command::Hausdorff(a) => commands::meshing::hausdorff(a),
        Command::Convert(a) => commands::mesh::convert(a),
        Command::Repair(a) => commands::mesh::repair_command(a),
        Command::Demo(a) => commands::demo::demo_command(a),
        Command::Pipeline(args) => commands::pipeline::run(args),
        Command::Dem(DemCommand::Compress(a)) => commands::dem::compress_command(a),
        Command::Dem(DemCommand::Run(a)) => commands::deck::run_command(a),
        Command::Export(ExportCommand::Lmgc90(a)) => commands::dem::export_command(a),
        Command::Study(StudyCommand::Simplification(a)) => {
            commands::study::simplification_command(a)
        }
        Command::Study(StudyCommand::Generation(a)) => commands::study::generation_command(a),
        Command::Sh(cmd) => commands::sh::run(cmd),
        Command::Pod(cmd) => commands::pod::run(cmd),
        Command::Scan(cmd) => commands::scan::run(cmd),
        Command::Alpha(a) => commands::meshing::alpha(a),
        Command::Generate(a) => commands::generate::generate_command(a),
        Command::Synth(a) => commands::scan::synth(a),
        Command::Describe(a) => commands::describe::describe_command(a),
        Command::Compare(a) => commands::describe::compare_command(a),
    }
}
