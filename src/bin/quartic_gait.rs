//! `quartic_gait`: design, analyse and simulate the quartic running model.
use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = quartic_gait::cli::Cli::parse();
    let stdout = std::io::stdout();
    match quartic_gait::cli::run(cli, &mut stdout.lock()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("quartic_gait: error: {e}");
            std::process::ExitCode::from(2)
        }
    }
}
