//! Latin-hypercube sampling (McKay, Beckman, Conover 1979) for the
//! uncertainty bands: n samples in d dimensions such that, in every
//! dimension, each of the n equal strata [k/n, (k+1)/n) holds exactly one
//! sample (docs/model.md eq. (55)).
//!
//! Dimension j draws a permutation π_j of 0..n (Fisher–Yates) and offsets
//! r_ij ∈ [0, 1) from a SplitMix64 stream seeded with (seed, j), and
//! u_ij = (π_j(i) + r_ij)/n. The samples are a function of (seed, n, d)
//! alone: the same for any thread count, shard or re-run.

use super::phases::SplitMix64;

/// `n` samples of `d` coordinates in [0, 1): `result[i][j]` is u_ij.
pub fn latin_hypercube(seed: u64, n: usize, d: usize) -> Vec<Vec<f64>> {
    let mut u = vec![vec![0.0; d]; n];
    for j in 0..d {
        let mut g = SplitMix64(seed);
        let mut r = SplitMix64(g.next() ^ (j as u64 + 1).wrapping_mul(0xA24B_AED4_963E_E407));
        let mut perm: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let k = (r.next() % (i as u64 + 1)) as usize;
            perm.swap(i, k);
        }
        for (i, row) in u.iter_mut().enumerate() {
            row[j] = (perm[i] as f64 + r.unit()) / n as f64;
        }
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stratum_holds_one_sample() {
        let n = 37;
        let u = latin_hypercube(5, n, 4);
        for j in 0..4 {
            let mut hit = vec![0; n];
            for row in &u {
                assert!((0.0..1.0).contains(&row[j]));
                hit[(row[j] * n as f64) as usize] += 1;
            }
            assert!(hit.iter().all(|&h| h == 1), "dimension {j}: {hit:?}");
        }
    }

    #[test]
    fn samples_are_a_function_of_the_seed() {
        assert_eq!(latin_hypercube(3, 10, 2), latin_hypercube(3, 10, 2));
        assert_ne!(latin_hypercube(3, 10, 2), latin_hypercube(4, 10, 2));
        // Dimensions are not copies of each other.
        let u = latin_hypercube(3, 10, 2);
        assert!(u.iter().any(|r| (r[0] * 10.0).floor() != (r[1] * 10.0).floor()));
    }
}
