//! Progress of long work, reported through a small trait (the CLI gives an
//! indicatif bar with ETA, tests and library callers a no-op), the way
//! argmin's observers work. One step at a time drives it (`start`, `note`,
//! `finish`), from whichever thread runs that step; the step's worker threads
//! only `advance`. Work run beside a reporting step reports to [`Silent`].

/// Receives progress from long loops.
pub trait Progress: Sync {
    /// A step of `total` units of work named `what` is about to run.
    fn start(&self, _total: u64, _what: &str) {}
    /// One unit done.
    fn advance(&self) {}
    /// The step is done.
    fn finish(&self) {}
    /// A one-line message between steps (from the thread driving the steps).
    fn note(&self, _message: &str) {}
}

/// Progress that shows nothing.
pub struct Silent;

impl Progress for Silent {}
