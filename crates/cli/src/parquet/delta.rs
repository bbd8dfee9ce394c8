//! `DELTA_BINARY_PACKED`, the encoding of a sweep's `index` (an `INT64` column): the first value,
//! then the differences between neighbours in blocks, each block's differences less its smallest
//! one, packed as narrow as its largest needs. The cases of a shard follow one another, so every
//! difference is 1 and a block of 128 takes 5 bytes where PLAIN takes 1,024.
//!
//! A page is a header — the block size (128), the miniblocks a block (4), the values and the
//! first value (ULEB128, the last zigzag) — then per block the smallest difference (zigzag), a
//! byte of bit width per miniblock, and the miniblocks, each 32 values packed as
//! [`bits::pack`] does. A last block's unneeded miniblocks have a width but no bytes.
//!
//! Reference: the Apache Parquet format specification, "Encodings": Delta Encoding
//! (`DELTA_BINARY_PACKED` = 5).

use super::bits::{self, read_uleb128, read_zigzag, uleb128, zigzag};

/// The values a block holds, and its miniblocks: the sizes the specification suggests.
const BLOCK: usize = 128;
const MINIBLOCKS: usize = 4;

/// The largest block read: the header sizes the decoder's work, and a forged one is refused.
const MAX_BLOCK: u64 = 1 << 16;

/// Appends `values` in the encoding.
pub(super) fn encode(values: &[i64], out: &mut Vec<u8>) {
    uleb128(BLOCK as u64, out);
    uleb128(MINIBLOCKS as u64, out);
    uleb128(values.len() as u64, out);
    zigzag(values.first().copied().unwrap_or(0), out);
    let per = BLOCK / MINIBLOCKS;
    let mut deltas = [0i64; BLOCK];
    for from in (1..values.len()).step_by(BLOCK) {
        let to = values.len().min(from + BLOCK);
        let block = &mut deltas[..to - from];
        for (d, w) in block.iter_mut().zip(values[from - 1..to].windows(2)) {
            *d = w[1].wrapping_sub(w[0]);
        }
        let least = block.iter().fold(i64::MAX, |a, &d| a.min(d));
        zigzag(least, out);
        // Each difference less the least, as the unsigned distance (which wraps past i64).
        let offset = |d: i64| d.wrapping_sub(least) as u64;
        let mut widths = [0u32; MINIBLOCKS];
        for (width, mini) in widths.iter_mut().zip(block.chunks(per)) {
            let top = mini.iter().fold(0, |a, &d| a | offset(d));
            *width = u64::BITS - top.leading_zeros();
        }
        out.extend(widths.iter().map(|&w| w as u8));
        for (&width, mini) in widths.iter().zip(block.chunks(per)) {
            // A width of 0 (every difference the least: consecutive cases) takes no bytes.
            if width > 0 {
                let padding = std::iter::repeat_n(0, per - mini.len());
                bits::pack(mini.iter().map(|&d| offset(d)).chain(padding), width, out);
            }
        }
    }
}

/// `values` as an arithmetic progression of whole numbers from 0 to 2^52 (a shard's cases:
/// its first and the shard count between them), its first value and step; `None` where they
/// are not one. The tests are additions and comparisons of doubles, a few instructions a value
/// where converting each to an integer takes fifteen.
#[allow(clippy::float_cmp, reason = "whole numbers below 2^52 compare exactly")]
pub(super) fn progression(values: &[f64]) -> Option<(i64, i64)> {
    // 2^52: from here down to 0, adding and then subtracting it rounds a double to a whole
    // number, so a value that comes back is whole.
    const M: f64 = 4_503_599_627_370_496.0;
    let (&first, rest) = values.split_first()?;
    let step = rest.first().map_or(0.0, |&x| x - first);
    let whole = |x: f64| (0.0..M).contains(&x) && (x + M) - M == x;
    let all = values.iter().fold(true, |a, &x| a & whole(x))
        && values
            .iter()
            .zip(rest)
            .fold(true, |a, (&x, &y)| a & (y - x == step));
    // Whole numbers below 2^52 subtract exactly, so equal differences are an exact progression.
    all.then_some((first as i64, step as i64))
}

/// Appends the `n` values `first`, `first + step`, … in the encoding: the bytes [`encode`]
/// gives them, each block its least difference `step` and widths of 0.
pub(super) fn encode_progression(first: i64, step: i64, n: usize, out: &mut Vec<u8>) {
    uleb128(BLOCK as u64, out);
    uleb128(MINIBLOCKS as u64, out);
    uleb128(n as u64, out);
    zigzag(first, out);
    for _ in 0..(n.saturating_sub(1)).div_ceil(BLOCK) {
        zigzag(step, out);
        out.extend([0u8; MINIBLOCKS]);
    }
}

/// Reads the `n` values of a page's `body`; an error names what is wrong, and the work is
/// bounded by `n` and the body's bytes.
pub(super) fn decode(body: &[u8], n: usize) -> Result<Vec<i64>, String> {
    let mut at = body;
    let block = read_uleb128(&mut at, "its block size")?;
    let minis = read_uleb128(&mut at, "its miniblock count")?;
    let total = read_uleb128(&mut at, "its value count")?;
    let first = read_zigzag(&mut at, "its first value")?;
    if block == 0 || block % 128 != 0 || block > MAX_BLOCK {
        return Err(format!(
            "its blocks are {block} values; the encoding's are a multiple of 128 (sulky reads up to {MAX_BLOCK})"
        ));
    }
    if minis == 0 || block % minis != 0 || (block / minis) % 32 != 0 {
        return Err(format!(
            "its {block}-value blocks are in {minis} miniblocks, not a multiple of 32 values each"
        ));
    }
    if usize::try_from(total).ok() != Some(n) {
        return Err(format!("it holds {total} values in a page of {n}"));
    }
    let per = (block / minis) as usize;
    let mut out = Vec::with_capacity(n);
    if n == 0 {
        return Ok(out);
    }
    out.push(first);
    let mut last = first;
    while out.len() < n {
        let least = read_zigzag(&mut at, "a block's least difference")?;
        let (widths, rest) = at
            .split_at_checked(minis as usize)
            .ok_or("a block's bit widths end early")?;
        at = rest;
        for &width in widths {
            if out.len() == n {
                // A last block's unneeded miniblocks: any width, no bytes.
                break;
            }
            let width = u32::from(width);
            if width > 64 {
                return Err(format!("a miniblock is {width} bits wide, beyond 64"));
            }
            let size = per * width as usize / 8;
            let (packed, rest) = at.split_at_checked(size).ok_or("a miniblock ends early")?;
            at = rest;
            let take = per.min(n - out.len());
            bits::unpack(packed, width, take, |v| {
                last = last.wrapping_add(least).wrapping_add(v as i64);
                out.push(last);
                Ok(())
            })?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip(values: &[i64]) -> Vec<u8> {
        let mut out = Vec::new();
        encode(values, &mut out);
        assert_eq!(decode(&out, values.len()).unwrap(), values);
        out
    }

    #[test]
    fn values_read_back_whatever_their_differences() {
        // A shard's cases: 5 bytes a block of 128 after the header.
        let cases: Vec<i64> = (1_000..1_000 + 16_384).collect();
        assert!(round_trip(&cases).len() < 16_384 / 128 * 5 + 16);
        // Every length about the block and miniblock edges, and ones and none.
        for n in [0usize, 1, 2, 31, 32, 33, 127, 128, 129, 130, 257, 1000] {
            round_trip(&(0..n as i64).map(|i| i * i - 7 * i).collect::<Vec<_>>());
        }
        // Differences that wrap past i64, and the extremes.
        round_trip(&[i64::MIN, i64::MAX, 0, i64::MIN, -1, i64::MAX, 5]);
        let mut state = 7u64;
        let noise: Vec<i64> = (0..999)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                state as i64 >> (state % 60)
            })
            .collect();
        round_trip(&noise);
    }

    #[test]
    fn a_progression_is_told_and_written_as_the_general_encoder_writes_it() {
        for (first, step, n) in [
            (0i64, 1i64, 16_384usize),
            (7, 16, 1000),
            (5, 0, 3),
            (9, 3, 1),
            (0, 1, 129),
        ] {
            let values: Vec<i64> = (0..n as i64).map(|i| first + i * step).collect();
            let doubles: Vec<f64> = values.iter().map(|&v| v as f64).collect();
            assert_eq!(
                progression(&doubles),
                Some((first, if n > 1 { step } else { 0 }))
            );
            let (mut general, mut fast) = (Vec::new(), Vec::new());
            encode(&values, &mut general);
            encode_progression(first, step, n, &mut fast);
            assert_eq!(fast, general, "{first} + {step} i, {n} values");
        }
        // Not whole, not equally spaced, negative, beyond 2^52, NaN, none.
        for values in [
            vec![0.5, 1.5, 2.5],
            vec![0.0, 1.0, 3.0],
            vec![-2.0, -1.0, 0.0],
            vec![4_503_599_627_370_496.0, 4_503_599_627_370_497.0],
            vec![0.0, f64::NAN],
            vec![],
        ] {
            assert_eq!(progression(&values), None, "{values:?}");
        }
    }

    /// The specification's first example: 1, 2, 3, 4, 5 is the header (128, 4, 5, 1), then one
    /// block of least difference 1 and widths 0.
    #[test]
    fn the_encoding_is_the_specifications() {
        let mut out = Vec::new();
        encode(&[1, 2, 3, 4, 5], &mut out);
        assert_eq!(out, [0x80, 0x01, 4, 5, 2, 2, 0, 0, 0, 0]);
    }

    #[test]
    fn a_damaged_page_is_refused() {
        let mut good = Vec::new();
        encode(&(0..300).map(|i| i * i).collect::<Vec<_>>(), &mut good);
        let err = |b: &[u8], n| decode(b, n).unwrap_err();
        assert!(err(&good, 299).contains("300 values in a page of 299"));
        assert!(err(&good[..good.len() - 1], 300).contains("a miniblock ends early"));
        assert!(err(&[0x40, 4, 1, 0], 1).contains("multiple of 128"));
        assert!(err(&[0x80, 0x80, 0x80, 0x01, 4, 1, 0], 1).contains("multiple of 128"));
        assert!(err(&[0x80, 0x01, 3, 1, 0], 1).contains("miniblocks"));
        // A width beyond 64 bits.
        let mut wide = Vec::new();
        encode(&[0, 1, 2], &mut wide);
        let w = wide.len() - 4;
        wide[w] = 65;
        assert!(err(&wide, 3).contains("65 bits"));
        // Every byte flipped: an error or values, never a panic.
        for i in 0..good.len() {
            let mut b = good.clone();
            b[i] ^= 0xA5;
            let _ = decode(&b, 300);
        }
    }
}
