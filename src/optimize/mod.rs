//! Design optimisation: the outer loops over design variables — sheave
//! wobble tolerances by convex optimisation on the per-order gains of a
//! load sweep ([`tolerance`]), the smallest added preload ([`preload`]), the
//! multi-variable design ([`design`]) and the interface for external
//! drivers ([`external`]).

pub mod design;
pub mod external;
pub mod preload;
pub mod refine;
pub mod tolerance;
