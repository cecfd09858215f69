//! Helpers shared by the integration tests.
#![allow(dead_code)]

use hoist::model::catenary::Catenary;
use hoist::solve::Stats;
use hoist::solve::harmonic::{Harmonic, max_midspan};
use std::path::{Path, PathBuf};

/// Path of a bundled study.
pub fn study_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)
}

/// Text of a bundled study.
pub fn study_text(name: &str) -> String {
    std::fs::read_to_string(study_path(name)).unwrap()
}

/// max |y(L/2)| over [t0, t1] at constant c², V under e = A sin(Ωt).
#[allow(clippy::too_many_arguments)]
pub fn run_harmonic(
    cat: &Catenary,
    c2: f64,
    v: f64,
    a: f64,
    omega: f64,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    rtol: f64,
) -> f64 {
    let h = Harmonic {
        c2,
        v,
        amplitude: a,
        omega,
    };
    max_midspan(cat, &h, y, t0, t1, rtol, &mut Stats::default()).unwrap()
}
