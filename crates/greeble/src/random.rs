//! Keyed random streams.
//!
//! Every random decision draws from a stream named by (seed, the key of the
//! placement it is made at, the key of the node making it). Keys chain down
//! the tree (a placement's key mixes its parent's key, its node's key and its
//! point index), so a decision depends only on its own ancestry: editing one
//! subtree never re-rolls another. The generator itself is PCG32 from
//! `rand_pcg`, whose output is specified and so identical on every platform.

use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg32;

/// Mixes two keys into one (the splitmix64 finaliser over their combination).
#[inline]
pub fn mix(a: u64, b: u64) -> u64 {
    let mut z = a ^ b.wrapping_add(0x9E37_79B9_7F4A_7C15).wrapping_add(a << 6).wrapping_add(a >> 2);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A stable key for a sequence of 32-bit words (used for parameter hashes).
pub fn key_of_words(words: impl IntoIterator<Item = u32>) -> u64 {
    words.into_iter().fold(0x6A09_E667_F3BC_C908, |key, word| mix(key, word as u64))
}

/// A stable key for a string (used for document node ids).
pub fn key_of_str(text: &str) -> u64 {
    key_of_words(text.bytes().map(u32::from))
}

/// The random stream for one decision.
pub fn stream(seed: u64, key: u64) -> Pcg32 {
    Pcg32::seed_from_u64(mix(seed, key))
}

/// A uniform sample in [0, 1).
#[inline]
pub fn unit(rng: &mut impl Rng) -> f32 {
    // The top 24 bits fill an f32 mantissa exactly.
    (rng.next_u32() >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// A uniform sample in [-1, 1).
#[inline]
pub fn signed_unit(rng: &mut impl Rng) -> f32 {
    2.0 * unit(rng) - 1.0
}
