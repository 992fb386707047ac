//! The `engine` command: a thin binary over the engine library.
//!
//! Each subcommand lives in its own module here, maps its arguments to library options and
//! prints what the library returns. Errors are rendered once, in `main`, with their exit code:
//! 2 for bad input (`file:line:col: message`), 3 for numerical failures, 1 for I/O.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod analyze;
mod compare;
mod contact;
mod convert;
mod model_cmds;
mod schema;
mod stability;
mod track;
mod validate;

#[derive(Parser, Debug)]
#[command(
    name = "engine",
    version,
    about = "Railway vehicle dynamics from declarative model files"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Validate a model and print its bodies, degrees of freedom and elements
    Check(model_cmds::CheckArgs),
    /// Print the assembled equations of motion and the Jacobian's size
    Equations(model_cmds::EquationsArgs),
    /// Simulate a model and write channels.csv and summary.json
    Run(model_cmds::RunArgs),
    /// Post-process a results directory: PSDs with peaks, ride comfort, running safety.
    Analyze(analyze::AnalyzeArgs),
    /// Track geometry: generate, analyse, filter and chord-process records (EN 13848-1).
    Track(track::TrackArgs),
    /// Wheel–rail contact table from a profile pair: Δr, roll, contact angles and points,
    /// curvatures (writes contact_table.csv and plots).
    Contact(contact::ContactArgs),
    /// Equivalent conicity per EN 15302 from a Δr table or a profile pair (writes conicity.csv).
    Conicity(contact::ConicityArgs),
    /// Run every integrator at every tolerance against a reference: table, compare.csv and a
    /// work-precision plot
    Compare(compare::CompareArgs),
    /// Linearise at the static equilibrium: modes, a speed sweep and the linear critical speed
    /// (writes modes.csv, scan.csv, damping.svg and stability.md)
    Stability(stability::StabilityArgs),
    /// Write a model in another format (yaml or dsl), to standard output or --out FILE
    Convert(convert::ConvertArgs),
    /// Run the validation cases against the literature and print value, reference, tolerance,
    /// pass/fail and source per check (exit code 1 if any check fails).
    Validate(validate::ValidateArgs),
    /// Print the JSON Schema of the YAML model file (for editors and validators)
    #[command(long_about = schema::LONG_ABOUT)]
    Schema(schema::SchemaArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: Result<(), engine::diag::Error> = match cli.command {
        Command::Check(a) => model_cmds::check(&a),
        Command::Equations(a) => model_cmds::equations(&a),
        Command::Run(a) => model_cmds::run(&a),
        Command::Analyze(a) => analyze::run(&a),
        Command::Track(args) => track::run(args),
        Command::Contact(a) => contact::run_contact(&a),
        Command::Conicity(a) => contact::run_conicity(&a),
        Command::Compare(a) => compare::run(&a),
        Command::Stability(a) => stability::run(&a),
        Command::Convert(a) => convert::run(&a),
        Command::Schema(a) => schema::run(&a),
        Command::Validate(a) => match validate::run(&a) {
            Ok(true) => Ok(()),
            // failed checks are a result, not an error: reported in the table, exit code 1
            Ok(false) => return ExitCode::FAILURE,
            Err(e) => Err(e),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let text = if std::io::stderr().is_terminal() {
                e.render()
            } else {
                e.to_string()
            };
            eprintln!("error: {text}");
            ExitCode::from(e.exit_code())
        }
    }
}
