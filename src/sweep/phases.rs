//! Random wobble phases for the combined case (`sweep.phase_samples`).
//!
//! The relative phases φ_m of the orders are not known at design time; the
//! worst case over them is what a collision check needs. Sample k ≥ 1 of
//! the case at load M draws φ_m uniformly in [0, 2π) from a SplitMix64
//! stream seeded with (phase_seed, M, k): the phases are a function of the
//! case alone, identical for any thread count, shard or re-run.

/// SplitMix64 (Steele, Lea, Flood 2014): one 64-bit output per call.
pub(crate) struct SplitMix64(pub(crate) u64);

impl SplitMix64 {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) from the top 53 bits.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The phases [rad] of `orders` orders for sample `k` of the case at
/// `load` [kg] (k = 0: all zero, the papers' case).
pub fn sample(seed: u64, load: f64, k: u32, orders: usize) -> Vec<f64> {
    if k == 0 {
        return vec![0.0; orders];
    }
    let mut g = SplitMix64(seed);
    let mut mix = SplitMix64(g.next() ^ load.to_bits());
    let mut r = SplitMix64(mix.next() ^ u64::from(k).wrapping_mul(0xD1B5_4A32_D192_ED03));
    (0..orders).map(|_| std::f64::consts::TAU * r.unit()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_are_a_function_of_the_case() {
        let a = sample(7, 2500.0, 3, 3);
        assert_eq!(a, sample(7, 2500.0, 3, 3));
        assert_ne!(a, sample(7, 2500.0, 4, 3));
        assert_ne!(a, sample(7, 2550.0, 3, 3));
        assert_ne!(a, sample(8, 2500.0, 3, 3));
        assert!(a.iter().all(|p| (0.0..std::f64::consts::TAU).contains(p)));
        assert_eq!(sample(7, 2500.0, 0, 2), vec![0.0, 0.0]);
    }

    #[test]
    fn phases_are_uniform() {
        // 4000 draws in 8 bins: each within 15 % of 500.
        let mut bins = [0usize; 8];
        for k in 1..=2000 {
            for p in sample(1, 0.0, k, 2) {
                bins[(p / std::f64::consts::TAU * 8.0) as usize] += 1;
            }
        }
        assert!(bins.iter().all(|&b| (425..=575).contains(&b)), "{bins:?}");
    }
}
