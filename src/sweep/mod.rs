//! Many cases at once: the load sweep (P16 Figs. 10–12), the resonance map
//! (a hoist Campbell diagram) and the amplitude–frequency curve (Fig. 19b).
//!
//! Loops over cases live here, not in `model` or `solve`. Cases run in
//! parallel with rayon across cases (never inside one solve); results come
//! back in grid order, identical bit for bit to a sequential run.

pub mod deviation;
pub mod frequency;
pub mod journal;
pub mod lhs;
pub mod load;
pub mod orders;
pub mod phases;
pub mod resonance;
pub mod row;
pub mod uncertainty;

pub use crate::progress::{Progress, Silent};

/// Map `f` over `items`, in parallel or not, keeping the order.
pub fn map_cases<T: Sync, R: Send>(
    items: &[T],
    parallel: bool,
    progress: &dyn Progress,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    use rayon::prelude::*;
    let run = |t: &T| {
        let r = f(t);
        progress.advance();
        r
    };
    if parallel {
        items.par_iter().map(run).collect()
    } else {
        items.iter().map(run).collect()
    }
}
