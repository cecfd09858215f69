//! A progress bar with ETA on stderr (indicatif), hidden with `-q` or when
//! stderr is not a terminal. One step at a time starts and finishes it
//! (on whichever thread runs the step); worker threads only advance it;
//! notes go to stderr unless `-q`.

use hoist::progress::Progress;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

pub struct Bar {
    bar: ProgressBar,
    quiet: bool,
    /// Drawn at all (a terminal, not `-q`); nothing is drawn before the
    /// first step starts.
    visible: bool,
}

impl Bar {
    pub fn new(quiet: bool) -> Self {
        let visible = !quiet && std::io::stderr().is_terminal();
        let bar = ProgressBar::hidden();
        if let Ok(style) = ProgressStyle::with_template("{msg:>20} [{bar:40}] {pos}/{len} {elapsed_precise} ETA {eta}")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        Bar { bar, quiet, visible }
    }
}

impl Progress for Bar {
    fn start(&self, total: u64, what: &str) {
        if self.visible && self.bar.is_hidden() {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        self.bar.reset();
        self.bar.set_length(total);
        self.bar.set_message(what.to_string());
    }
    fn advance(&self) {
        self.bar.inc(1);
    }
    fn finish(&self) {
        self.bar.finish_and_clear();
    }
    fn note(&self, message: &str) {
        if !self.quiet {
            self.bar.suspend(|| eprintln!("{message}"));
        }
    }
}
