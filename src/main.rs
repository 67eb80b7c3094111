use clap::Parser;

fn main() -> std::process::ExitCode {
    relieflab::cli::install_progress_bars();
    match relieflab::cli::run(relieflab::cli::Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", relieflab::cli::message(&e));
            std::process::ExitCode::FAILURE
        }
    }
}
