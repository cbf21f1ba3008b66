//! The one random generator type of gatebot: a ChaCha8 stream, portable and seekable by key.
//! Randomness is always passed in; `learn::ga::stream` keys it for the GA, the world generator
//! seeds it from a world's seed.

/// The random generator of every draw in gatebot.
pub type Prng = rand_chacha::ChaCha8Rng;
