//! The one random generator type of gatebot: a ChaCha8 stream, portable and seekable by key.
//! Randomness is always passed in; `learn::ga::stream` keys it for the GA, the world generator
//! seeds it from a world's seed, and the keys of legs, trials and noise are mixed here
//! ([`mix`], [`fnv1a`]).

/// The random generator of every draw in gatebot.
pub type Prng = rand_chacha::ChaCha8Rng;

/// A standard normal draw from `rng` (Box–Muller: two uniform draws, the cosine branch).
pub fn normal(rng: &mut Prng) -> f64 {
    use rand::RngExt;
    let u: f64 = rng.random_range(f64::EPSILON..1.0);
    let v: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// The 64-bit FNV prime.
pub const FNV_PRIME: u64 = 0x0100_0000_01b3;

/// The 64-bit golden ratio, 2^64 / φ.
pub const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// `key` with each of `words` mixed in turn: xor, times `multiplier`, rotated left by
/// `rotation` bits; the key of a leg from its start pose, or of an on-line trial.
pub fn mix(key: u64, words: &[u64], multiplier: u64, rotation: u32) -> u64 {
    words.iter().fold(key, |k, &w| {
        (k ^ w).wrapping_mul(multiplier).rotate_left(rotation)
    })
}

/// The 64-bit FNV-1a digest of `bytes` from the offset basis xor `salt`; the seed of an
/// individual's training noise from its bits.
pub fn fnv1a(salt: u64, bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes
        .into_iter()
        .fold(salt ^ 0xcbf2_9ce4_8422_2325, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(FNV_PRIME)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FNV-1a's published digests: of nothing, the offset basis; of "a", 0xaf63dc4c8601ec8c.
    #[test]
    fn fnv1a_gives_the_published_digests() {
        assert_eq!(fnv1a(0, []), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(0, *b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    /// Mixing is xor, multiply and rotate, word by word, in order.
    #[test]
    fn mix_folds_the_words_in_order() {
        let one = (5u64 ^ 7).wrapping_mul(GOLDEN).rotate_left(31);
        assert_eq!(mix(5, &[7], GOLDEN, 31), one);
        let two = (one ^ 9).wrapping_mul(GOLDEN).rotate_left(31);
        assert_eq!(mix(5, &[7, 9], GOLDEN, 31), two);
        assert_ne!(mix(5, &[9, 7], GOLDEN, 31), two);
        assert_eq!(mix(5, &[], GOLDEN, 31), 5);
    }
}
