//! The seeded pseudo-random generator of the workspace.
//!
//! The planner's samples, the random inputs of `lie bench` and of the
//! criterion benches, and the random start/goal pairs of the tests all come
//! from [`SeededRng`], so that a seed reproduces a run exactly. It is a
//! generator of Marsaglia's xorshift family on a 64-bit state `x`:
//!
//! - [`SeededRng::new`]`(seed)`: xorshift64* — the state steps by
//!   `x ^= x >> 12; x ^= x << 25; x ^= x >> 27` and the output is
//!   `x * 0x2545F4914F6CDD1D`; the initial state is the splitmix64 hash of
//!   the seed (odd, so never the fixed point `0`), so that nearby seeds
//!   give unrelated streams. This is the generator to use.
//! - [`SeededRng::from_state`]`(state)`: the plain xorshift64 —
//!   `x ^= x << 13; x ^= x >> 7; x ^= x << 17`, output `x` — from the raw
//!   state, which reproduces streams that were fixed by their raw state.
//!
//! Every floating-point draw is built on [`SeededRng::next_u64`]: the top
//! 53 bits give [`SeededRng::next_f64`] in `[0, 1)`, and
//! [`SeededRng::uniform`], [`SeededRng::grid`] and [`SeededRng::normal`]
//! (Box–Muller) are built on that; [`SeededRng::dyadic_controls`] draws
//! random piecewise-polynomial controls whose every value is dyadic, so
//! that an exact rational computation can serve as a reference. Not for
//! cryptography.
//!
//! # Examples
//!
//! ```
//! use lie_systems::SeededRng;
//!
//! let mut a = SeededRng::new(7);
//! let mut b = SeededRng::new(7);
//! let x = a.uniform(-1.0, 1.0);
//! assert_eq!(x, b.uniform(-1.0, 1.0));
//! assert!((-1.0..1.0).contains(&x));
//! // A multiple of 1/8 in [-1, 1].
//! let q = a.grid(-1.0, 1.0, 8.0);
//! assert_eq!((q * 8.0).fract(), 0.0);
//! ```

use lie_reduction::UPoly;

use crate::{ControlSegment, Controls, Input, SystemError};

/// A seeded xorshift generator (see the module docs for the two streams).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SeededRng {
    state: u64,
    /// xorshift64* (seeded by splitmix64) or the plain xorshift64.
    star: bool,
}

/// `2^53`, the number of `f64` values [`SeededRng::next_f64`] draws from.
const TWO_53: f64 = (1u64 << 53) as f64;

impl SeededRng {
    /// The xorshift64* generator seeded by the splitmix64 hash of `seed`
    /// (every seed is valid; nearby seeds give unrelated streams).
    pub fn new(seed: u64) -> SeededRng {
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        SeededRng {
            state: (z ^ (z >> 31)) | 1,
            star: true,
        }
    }

    /// The plain xorshift64 generator (shifts 13, 7, 17, the state is the
    /// output) from the raw `state`; `0`, the generator's fixed point, is
    /// replaced by `0x9E3779B97F4A7C15`.
    pub fn from_state(state: u64) -> SeededRng {
        SeededRng {
            state: if state == 0 {
                0x9E37_79B9_7F4A_7C15
            } else {
                state
            },
            star: false,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let x = &mut self.state;
        if self.star {
            *x ^= *x >> 12;
            *x ^= *x << 25;
            *x ^= *x >> 27;
            x.wrapping_mul(0x2545_F491_4F6C_DD1D)
        } else {
            *x ^= *x << 13;
            *x ^= *x >> 7;
            *x ^= *x << 17;
            *x
        }
    }

    /// Uniform in `[0, 1)`: the top 53 bits of [`SeededRng::next_u64`]
    /// over `2^53`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / TWO_53
    }

    /// Uniform in `[lo, hi)`: `lo + (hi - lo) u` with `u` from
    /// [`SeededRng::next_f64`].
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// A multiple of `1 / q` in `[lo, hi]`: [`SeededRng::uniform`] rounded
    /// to the nearest one (dyadic for `q` a power of two, so exact in
    /// rational arithmetic too).
    pub fn grid(&mut self, lo: f64, hi: f64, q: f64) -> f64 {
        (self.uniform(lo, hi) * q).round() / q
    }

    /// Standard normal, by Box–Muller from two [`SeededRng::next_f64`]
    /// draws.
    pub fn normal(&mut self) -> f64 {
        let u = 1.0 - self.next_f64();
        let v = self.next_f64();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    /// Random piecewise-polynomial controls with dyadic values: `segments`
    /// segments, each with a duration, a multiple of `1/16` in `durations`,
    /// then `inputs` polynomials of `degree` whose coefficients are
    /// multiples of `1/8` in `[-1, 1]` (drawn in that order by
    /// [`SeededRng::grid`]). Exact in rational arithmetic.
    ///
    /// # Errors
    ///
    /// As [`Controls::new`] (a duration that rounds to `0`, no segments).
    pub fn dyadic_controls(
        &mut self,
        segments: usize,
        inputs: usize,
        degree: usize,
        durations: [f64; 2],
    ) -> Result<Controls, SystemError> {
        let segments = (0..segments)
            .map(|_| {
                let duration = self.grid(durations[0], durations[1], 16.0);
                let u = (0..inputs)
                    .map(|_| {
                        Input::Poly(UPoly::new(
                            (0..=degree).map(|_| self.grid(-1.0, 1.0, 8.0)).collect(),
                        ))
                    })
                    .collect();
                ControlSegment::new(duration, u)
            })
            .collect();
        Ok(Controls::new(segments, None)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plain_stream_is_marsaglias_xorshift64() {
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        let mut r = SeededRng::from_state(x);
        for _ in 0..100 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            assert_eq!(r.next_u64(), x);
        }
        let mut z = SeededRng::from_state(0);
        assert_ne!(z.next_u64(), 0);
    }

    #[test]
    fn the_seeded_stream_is_the_planners() {
        // splitmix64 of the seed, then xorshift64*: the stream every plan
        // for seed 1 (the default) was made with.
        let mut r = SeededRng::new(1);
        assert_eq!(r.next_u64(), 0x4b46_a55d_f361_1b9b);
        assert_eq!(r.next_u64(), 0xd7e1_f141_0e76_3ef4);
        assert_eq!(r.next_u64(), 0x5f14_ec66_975f_9b06);
    }

    #[test]
    fn draws_are_in_their_ranges() {
        let mut r = SeededRng::new(0);
        for _ in 0..1000 {
            let u = r.next_f64();
            assert!((0.0..1.0).contains(&u));
            let g = r.grid(0.5, 1.0, 16.0);
            assert!((0.5..=1.0).contains(&g) && (g * 16.0).fract() == 0.0);
            assert!(r.normal().is_finite());
        }
        assert_ne!(SeededRng::new(1).next_u64(), SeededRng::new(2).next_u64());
    }
}
