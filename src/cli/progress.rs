//! The command line's progress bars (the library reports to whatever its host installs).

/// The command line's progress bars: indicatif on stderr, drawn only once a bake has taken a
/// second (and only on a terminal: indicatif stays quiet otherwise).
pub fn install_progress_bars() {
    crate::assets::bakers::set_reporter(|label| Box::new(Bar::new(label)));
}

struct Bar {
    bar: indicatif::ProgressBar,
    start: std::time::Instant,
    shown: std::sync::atomic::AtomicBool,
}

impl Bar {
    fn new(label: &str) -> Bar {
        use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:30}] {percent}% ({eta} left)") {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(label.to_owned());
        Bar { bar, start: std::time::Instant::now(), shown: std::sync::atomic::AtomicBool::new(false) }
    }
}

impl crate::assets::bakers::ProgressSink for Bar {
    fn start(&self, total: u64) {
        self.bar.set_length(total);
    }

    fn advance(&self, n: u64) {
        use std::sync::atomic::Ordering;
        self.bar.inc(n);
        if self.start.elapsed() > std::time::Duration::from_secs(1)
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
