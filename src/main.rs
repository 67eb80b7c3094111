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
            // `check`'s own statuses: 1 a case failed (the table said which), 2 nothing ran.
            if let Some(exit) = e.downcast_ref::<relieflab::cli::Exit>() {
                if !exit.message.is_empty() {
                    eprintln!("{}", relieflab::files::shown(&exit.message));
                }
                return std::process::ExitCode::from(exit.code);
            }
            eprintln!("error: {}", relieflab::cli::message(&e));
            std::process::ExitCode::FAILURE
        }
    }
}
