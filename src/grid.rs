//! Uniform grids of payloads, preloads and frequencies: one definition for
//! every sweep and scan.

/// lo, lo + step, … up to hi (hi itself only if it falls on the grid, within
/// 1e-9 of a step); one point when hi ≤ lo or step ≤ 0.
pub fn uniform(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let count = if hi > lo && step > 0.0 {
        ((hi - lo) / step + 1e-9).floor() as usize + 1
    } else {
        1
    };
    (0..count).map(|i| lo + i as f64 * step).collect()
}

/// [`uniform`] with hi appended when the grid stops short of it.
pub fn covering(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let mut g = uniform(lo, hi, step);
    if g.last().is_some_and(|&x| x < hi) {
        g.push(hi);
    }
    g
}

/// The step of a grid: its first spacing (None with fewer than two points).
pub fn step(grid: &[f64]) -> Option<f64> {
    match grid {
        [a, b, ..] => Some(b - a),
        _ => None,
    }
}

/// `points` values from lo to hi inclusive (points ≥ 2).
pub fn linspace(lo: f64, hi: f64, points: usize) -> Vec<f64> {
    (0..points)
        .map(|i| lo + (hi - lo) * i as f64 / (points - 1).max(1) as f64)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids() {
        assert_eq!(uniform(0.0, 1000.0, 500.0), vec![0.0, 500.0, 1000.0]);
        assert_eq!(uniform(0.0, 1100.0, 500.0), vec![0.0, 500.0, 1000.0]);
        assert_eq!(covering(0.0, 1100.0, 500.0), vec![0.0, 500.0, 1000.0, 1100.0]);
        assert_eq!(uniform(5.0, 5.0, 1.0), vec![5.0]);
        assert_eq!(linspace(1.0, 2.0, 3), vec![1.0, 1.5, 2.0]);
    }
}
