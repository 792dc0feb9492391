//! Adaptive binary models on top of constriction's range coder, and the integer binarisation that
//! clip streams are made of.
//!
//! Encoder and decoder share one description of the stream: every `code_*` function takes a
//! [`BitIo`], which either writes the bit it is given (encoding) or ignores it and returns the bit
//! it reads (decoding). A stream can therefore never be written one way and read another.

#[cfg(feature = "write")]
use core::borrow::Borrow;
use core::num::NonZeroU16;

#[cfg(feature = "write")]
use constriction::stream::model::EncoderModel;
use constriction::stream::model::{DecoderModel, EntropyModel};

/// Probabilities are 12-bit fixed point: the small range coder (16-bit words) allows at most 16,
/// and 12 leaves room for the adaptation shift without ever reaching 0 or 1.
pub const PRECISION: usize = 12;
const ONE: u16 = 1 << PRECISION;
/// Adaptation rate: each coded bit moves the probability 1/2^SHIFT of the way to its outcome.
/// 4 adapts fast, which suits clips of a few hundred symbols per context.
const SHIFT: u32 = 4;
const P_MIN: u16 = 31;

/// An adaptive model of one binary event: the probability that the bit is 0.
#[derive(Clone, Copy, Debug)]
pub struct Bit {
    p0: u16,
}

impl Default for Bit {
    fn default() -> Self {
        Bit { p0: ONE / 2 }
    }
}

impl Bit {
    #[inline]
    pub fn update(&mut self, bit: bool) {
        if bit {
            self.p0 -= self.p0 >> SHIFT;
        } else {
            self.p0 += (ONE - self.p0) >> SHIFT;
        }
        self.p0 = self.p0.clamp(P_MIN, ONE - P_MIN);
    }
}

/// The frozen probability of a [`Bit`] at the moment one symbol is coded.
#[derive(Clone, Copy)]
pub struct BitModel {
    p0: u16,
}

impl EntropyModel<PRECISION> for BitModel {
    type Symbol = bool;
    type Probability = u16;
}

#[cfg(feature = "write")]
impl EncoderModel<PRECISION> for BitModel {
    #[inline]
    fn left_cumulative_and_probability(
        &self,
        symbol: impl Borrow<bool>,
    ) -> Option<(u16, NonZeroU16)> {
        if *symbol.borrow() {
            Some((self.p0, NonZeroU16::new(ONE - self.p0)?))
        } else {
            Some((0, NonZeroU16::new(self.p0)?))
        }
    }
}

impl DecoderModel<PRECISION> for BitModel {
    #[inline]
    fn quantile_function(&self, quantile: u16) -> (bool, u16, NonZeroU16) {
        // p0 is clamped to [P_MIN, ONE - P_MIN], so neither width is zero.
        let width = |w: u16| NonZeroU16::new(w).unwrap_or(NonZeroU16::MIN);
        if quantile < self.p0 {
            (false, 0, width(self.p0))
        } else {
            (true, self.p0, width(ONE - self.p0))
        }
    }
}

/// One direction of a coded stream.
pub trait BitIo {
    /// Codes `bit` with `model` and adapts the model. The encoder returns `bit`; the decoder
    /// ignores it and returns what it read.
    fn bit(&mut self, model: &mut Bit, bit: bool) -> bool;
}

/// Longest Exp-Golomb prefix: 2^30 covers every quantised value a clip can hold.
const MAX_PREFIX: usize = 30;

/// Contexts for unsigned integers coded as adaptive Exp-Golomb: a unary bit-length prefix, then the
/// bits below the leading one. Prefix bits and the first two mantissa bits adapt; lower mantissa
/// bits are nearly uniform and share one model per length.
#[derive(Clone, Debug)]
pub struct UintContext {
    prefix: [Bit; MAX_PREFIX + 1],
    mantissa_high: [[Bit; 3]; MAX_PREFIX + 1],
    mantissa_low: [Bit; MAX_PREFIX + 1],
}

impl Default for UintContext {
    fn default() -> Self {
        UintContext {
            prefix: [Bit::default(); MAX_PREFIX + 1],
            mantissa_high: [[Bit::default(); 3]; MAX_PREFIX + 1],
            mantissa_low: [Bit::default(); MAX_PREFIX + 1],
        }
    }
}

/// Codes `value` (encoder) or reads one (decoder). Values of 2^30 − 2 and more are clamped to it
/// here (callers keep below: see `MAX_QUANT`); the decoder never loops more than [`MAX_PREFIX`]
/// times, whatever the input.
pub fn code_uint(io: &mut impl BitIo, ctx: &mut UintContext, value: u32) -> u32 {
    let v = value.saturating_add(1).min((1 << MAX_PREFIX) - 1);
    let len = 31 - v.leading_zeros() as usize; // bits below the leading one
    let mut n = 0;
    while n < MAX_PREFIX {
        let more = io.bit(&mut ctx.prefix[n], n < len);
        if !more {
            break;
        }
        n += 1;
    }
    let mut out = 1u32;
    let mut high = 1usize; // tree position for the first two mantissa bits
    for i in (0..n).rev() {
        let b = (v >> i) & 1 == 1;
        let read = if n - 1 - i < 2 {
            let bit = io.bit(&mut ctx.mantissa_high[n][high], b);
            high = high * 2 + bit as usize - 1; // 1 → {1, 2}
            bit
        } else {
            io.bit(&mut ctx.mantissa_low[n], b)
        };
        out = (out << 1) | read as u32;
    }
    out - 1
}

/// Contexts for signed integers: a zero flag and sign chosen by the size of the previous value in
/// the same track (bucket 0, 1, 2+), then the magnitude.
#[derive(Clone, Debug, Default)]
pub struct IntContext {
    zero: [Bit; 3],
    sign: [Bit; 3],
    magnitude: [UintContext; 2],
}

/// Codes a signed value; `previous` is the last value coded in the same track (context only).
pub fn code_int(io: &mut impl BitIo, ctx: &mut IntContext, value: i32, previous: i32) -> i32 {
    let bucket = previous.unsigned_abs().min(2) as usize;
    if !io.bit(&mut ctx.zero[bucket], value != 0) {
        return 0;
    }
    let negative = io.bit(&mut ctx.sign[bucket], value < 0);
    let m = code_uint(
        io,
        &mut ctx.magnitude[(bucket > 1) as usize],
        value.unsigned_abs().saturating_sub(1),
    );
    let m = m.min(i32::MAX as u32 - 1) as i32 + 1;
    if negative {
        -m
    } else {
        m
    }
}

/// Range-coded bits out.
#[cfg(feature = "write")]
pub struct Encoder {
    coder: constriction::stream::queue::SmallRangeEncoder,
}

#[cfg(feature = "write")]
impl Default for Encoder {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(feature = "write")]
impl Encoder {
    pub fn new() -> Self {
        Encoder {
            coder: constriction::stream::queue::SmallRangeEncoder::new(),
        }
    }

    /// The coded bytes, little-endian 16-bit words.
    pub fn finish(self) -> Vec<u8> {
        let words = self
            .coder
            .into_compressed()
            .unwrap_or_else(|never| match never {});
        words.iter().flat_map(|w| w.to_le_bytes()).collect()
    }
}

#[cfg(feature = "write")]
impl BitIo for Encoder {
    #[inline]
    fn bit(&mut self, model: &mut Bit, bit: bool) -> bool {
        use constriction::stream::Encode;
        // BitModel's probabilities are never zero, so encoding cannot fail.
        let _ = self.coder.encode_symbol(bit, BitModel { p0: model.p0 });
        model.update(bit);
        bit
    }
}

type WordCursor = constriction::backends::Cursor<u16, Vec<u16>>;

/// Range-coded bits in. Corrupt input yields wrong bits, never a panic; the caller validates what
/// it reads.
pub struct Decoder {
    coder: constriction::stream::queue::SmallRangeDecoder<WordCursor>,
    failed: bool,
}

impl Decoder {
    /// `bytes` must hold whole 16-bit words.
    pub fn new(bytes: &[u8]) -> Option<Decoder> {
        if !bytes.len().is_multiple_of(2) {
            return None;
        }
        let words: Vec<u16> = bytes
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes([c[0], c[1]]))
            .collect();
        let coder = constriction::stream::queue::SmallRangeDecoder::from_compressed(words).ok()?;
        Some(Decoder {
            coder,
            failed: false,
        })
    }

    /// Whether the coder reported an inconsistency (the stream is corrupt).
    pub fn failed(&self) -> bool {
        self.failed
    }
}

impl BitIo for Decoder {
    #[inline]
    fn bit(&mut self, model: &mut Bit, _bit: bool) -> bool {
        use constriction::stream::Decode;
        let bit = match self.coder.decode_symbol(BitModel { p0: model.p0 }) {
            Ok(b) => b,
            Err(_) => {
                self.failed = true;
                false
            }
        };
        model.update(bit);
        bit
    }
}

#[cfg(all(test, feature = "write"))]
mod tests {
    use super::*;

    fn xorshift(state: &mut u64) -> u64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        *state
    }

    #[test]
    fn integers_round_trip_including_extremes() {
        let mut s = 0x9e3779b97f4a7c15u64;
        let mut values: Vec<i32> = (0..5000)
            .map(|i| {
                let r = xorshift(&mut s);
                match i % 4 {
                    0 => 0,
                    1 => (r % 7) as i32 - 3,
                    2 => (r % 2001) as i32 - 1000,
                    _ => (r as i32) >> (r % 30 + 2),
                }
            })
            .collect();
        values.extend([i32::MAX >> 2, -(i32::MAX >> 2), 1 << 28, -(1 << 28)]);
        let mut enc = Encoder::new();
        let mut ctx = IntContext::default();
        let mut prev = 0;
        for &v in &values {
            prev = code_int(&mut enc, &mut ctx, v, prev);
        }
        let mut uctx = UintContext::default();
        for u in [0u32, 1, 2, 1000, (1 << 29) - 2] {
            code_uint(&mut enc, &mut uctx, u);
        }
        let bytes = enc.finish();
        let mut dec = Decoder::new(&bytes).unwrap();
        let mut ctx = IntContext::default();
        let mut prev = 0;
        for &v in &values {
            prev = code_int(&mut dec, &mut ctx, 0, prev);
            assert_eq!(prev, v);
        }
        let mut uctx = UintContext::default();
        for u in [0u32, 1, 2, 1000, (1 << 29) - 2] {
            assert_eq!(code_uint(&mut dec, &mut uctx, 0), u);
        }
        assert!(!dec.failed());
    }

    #[test]
    fn skewed_bits_cost_little() {
        let mut enc = Encoder::new();
        let mut m = Bit::default();
        for i in 0..8000 {
            enc.bit(&mut m, i % 100 == 0);
        }
        let bytes = enc.finish();
        // 8000 bits at p = 0.01 carry about 8000 × 0.08 bits = 81 bytes of information.
        assert!(bytes.len() < 160, "{} bytes", bytes.len());
    }

    /// The range coder cannot tell garbage from a stream (the archive's CRC-32 does), but what
    /// it reads from any bytes stays in range: an unsigned value has at most MAX_PREFIX bits
    /// below its leading one, so it is below 2^31 − 1, and a signed one within ±(2^31 − 1);
    /// reading on past the end is zeros, not a panic; an odd length is refused.
    #[test]
    fn garbage_decodes_to_bounded_values() {
        let mut s = 7u64;
        for len in [0usize, 2, 4, 10, 100, 1000] {
            for _ in 0..20 {
                let bytes: Vec<u8> = (0..len).map(|_| xorshift(&mut s) as u8).collect();
                let mut dec = Decoder::new(&bytes).expect("even length");
                let (mut ictx, mut uctx) = (IntContext::default(), UintContext::default());
                for _ in 0..500 {
                    let u = code_uint(&mut dec, &mut uctx, 0);
                    assert!(u < (1 << (MAX_PREFIX + 1)) - 1, "{u}");
                    let v = code_int(&mut dec, &mut ictx, 0, 0);
                    assert!(v.unsigned_abs() < 1 << (MAX_PREFIX + 1), "{v}");
                }
            }
        }
        // The longest value a writer can code is clamped to 2^30 − 2, and reads back as it.
        let mut enc = Encoder::new();
        code_uint(&mut enc, &mut UintContext::default(), u32::MAX);
        let bytes = enc.finish();
        let mut dec = Decoder::new(&bytes).unwrap();
        let u = code_uint(&mut dec, &mut UintContext::default(), 0);
        assert_eq!(u, (1 << MAX_PREFIX) - 2);
        assert!(Decoder::new(&[1, 2, 3]).is_none());
    }
}
