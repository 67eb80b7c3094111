use clap::Parser;

fn main() -> std::process::ExitCode {
    // Rust ignores SIGPIPE, so that printing into a closed pipe (`relieflab list | head`)
    // panics; the default ends the program quietly, as every Unix tool does.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to its default before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    relieflab::cli::install_progress_bars();
    match relieflab::cli::run(relieflab::cli::Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", relieflab::cli::message(&e));
            std::process::ExitCode::FAILURE
        }
    }
}
