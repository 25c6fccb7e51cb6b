//! `icub-sim`: the command-line front of icub-walk.
//!
//! Until the hybrid simulator lands (issue 3) it prints the model summary of
//! the default iCub parameters, or of a parameter file given as the argument.

use std::process::ExitCode;

use icub_dynamics::{Model, Params};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let params = match args.as_slice() {
        [] => Params::icub(),
        [flag] if flag == "-h" || flag == "--help" => {
            println!(
                "usage: icub-sim [PARAMS.json|PARAMS.toml]\n\nPrints the sagittal model summary (default: the embedded iCub 2.5)."
            );
            return ExitCode::SUCCESS;
        }
        [path] => match Params::from_file(path) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("icub-sim: {e}");
                return ExitCode::from(2);
            }
        },
        _ => {
            eprintln!("icub-sim: expected at most one argument (a parameter file); see --help");
            return ExitCode::from(2);
        }
    };
    match Model::new(params) {
        Ok(model) => {
            print!("{}", icub_sim::summary::model_summary(&model));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("icub-sim: {e}");
            ExitCode::from(2)
        }
    }
}
