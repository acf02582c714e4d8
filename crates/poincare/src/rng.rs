//! A tiny seeded pseudo-random generator (SplitMix64), so that every randomised
//! analysis (the 0-1 test's frequencies, the clone's initial direction) is reproducible
//! from a `u64` seed without a dependency.
//!
//! ```text
//!     s_{k+1} = s_k + 0x9E3779B97F4A7C15,
//!     z = s_{k+1};  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9;
//!     z = (z ^ (z >> 27)) * 0x94D049BB133111EB;  out = z ^ (z >> 31),
//!     u = (out >> 11) * 2^-53  in [0, 1).
//! ```

/// SplitMix64 (Steele, Lea and Flood 2014): 64 bits of state, full period `2^64`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// An integer in `lo..hi` (`lo < hi`), by reduction modulo `hi - lo` (its bias, below
    /// `(hi - lo) / 2^64`, is far below anything a seeded test choice can notice).
    ///
    /// # Panics
    ///
    /// If the range is empty.
    pub fn index(&mut self, lo: usize, hi: usize) -> usize {
        assert!(lo < hi, "empty range {lo}..{hi}");
        lo + (self.next_u64() % (hi - lo) as u64) as usize
    }

    /// A uniform sample in `[0, 1)` with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform sample in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// A standard normal sample (Box-Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.next_f64(); // in (0, 1]
        let u2 = self.next_f64();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_values_and_range() {
        // First output of SplitMix64 from seed 0 (reference implementation).
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        let mut r = SplitMix64::new(42);
        let mut mean = 0.0;
        for _ in 0..10_000 {
            let u = r.next_f64();
            assert!((0.0..1.0).contains(&u));
            mean += u;
        }
        assert!((mean / 10_000.0 - 0.5).abs() < 0.01);
    }
}
