//! The random starts' generator: SplitMix64 (Steele, Lea & Flood, "Fast splittable
//! pseudorandom number generators", OOPSLA 2014), written here rather than taken from a
//! crate because the map needs only uniform numbers, and their sequence must never change
//! under a dependency update: a map's file records its seed, and the same seed must give
//! the same starts on every machine and in every shard.
//!
//! Each start has a stream of its own, keyed by (seed, row, column, sample), so a start
//! does not depend on which shard or thread draws it, nor on the order.

/// The SplitMix64 state.
#[derive(Clone, Copy, Debug)]
pub struct SplitMix64(u64);

/// The golden-ratio increment of SplitMix64 (2⁶⁴/φ, odd).
const GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

/// The output mix of SplitMix64 (the finaliser of MurmurHash3 with Stafford's "Mix13"
/// constants): a bijection of u64 that spreads every input bit over the output.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl SplitMix64 {
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    /// The stream of one start: the seed and the start's indices mixed one after the
    /// other, so that neighbouring indices give unrelated streams.
    pub fn for_start(seed: u64, row: usize, column: usize, sample: u32) -> SplitMix64 {
        let mut s = mix(seed);
        for k in [row as u64, column as u64, sample as u64] {
            s = mix(s ^ mix(k.wrapping_add(GAMMA)));
        }
        SplitMix64(s)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GAMMA);
        mix(self.0)
    }

    /// Uniform in [0, 1): the top 53 bits over 2⁵³.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The outputs for seed 1234567 of the C reference implementation (splitmix64.c of
    /// Vigna's xoshiro page, compiled and run for this test).
    #[test]
    fn matches_the_reference_sequence() {
        let mut g = SplitMix64::new(1234567);
        let got: Vec<u64> = (0..5).map(|_| g.next_u64()).collect();
        assert_eq!(
            got,
            [
                6457827717110365317,
                3203168211198807973,
                9817491932198370423,
                4593380528125082431,
                16408922859458223821
            ]
        );
    }

    /// Mean and variance of the uniform numbers: 1/2 and 1/12, within five standard
    /// errors of the estimates for 10⁵ draws (σ of the mean 0.0009, of the variance 0.0003).
    #[test]
    fn uniform_has_the_moments_of_the_unit_interval() {
        let mut g = SplitMix64::for_start(7, 3, 2, 1);
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|_| g.uniform()).collect();
        assert!(xs.iter().all(|x| (0.0..1.0).contains(x)));
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 5.0 * 0.000_913, "mean {mean}");
        assert!((var - 1.0 / 12.0).abs() < 5.0 * 0.000_265, "variance {var}");
    }

    #[test]
    fn streams_of_neighbouring_starts_differ() {
        let a = SplitMix64::for_start(1, 0, 0, 0).next_u64();
        let b = SplitMix64::for_start(1, 0, 0, 1).next_u64();
        let c = SplitMix64::for_start(1, 0, 1, 0).next_u64();
        let d = SplitMix64::for_start(1, 1, 0, 0).next_u64();
        let e = SplitMix64::for_start(2, 0, 0, 0).next_u64();
        let all = [a, b, c, d, e];
        for i in 0..5 {
            for j in i + 1..5 {
                assert_ne!(all[i], all[j]);
            }
        }
    }
}
