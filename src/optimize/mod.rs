//! Design optimisation: the outer loops over design variables (issue 5).
//! So far: sheave wobble tolerances by convex optimisation on the per-order
//! gains of a load sweep ([`tolerance`]).

pub mod design;
pub mod external;
pub mod preload;
pub mod tolerance;
