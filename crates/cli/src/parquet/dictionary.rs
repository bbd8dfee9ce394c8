//! Dictionary encoding of a column chunk: its distinct values once (the dictionary page, PLAIN),
//! then each row as an index into them (the data page, `RLE_DICTIONARY`), the indices in the
//! RLE/bit-packing hybrid. A sweep's swept parameters repeat — the outer one over thousands of
//! rows running, an inner one cycling — and its `error` is empty in almost every row, so these
//! chunks shrink from 8 (or 4) bytes a row to a few bits, or to a few bytes for a whole run.
//!
//! [`encode`] answers `None` where the dictionary would not be smaller than PLAIN, so a column of
//! distinct values (a sweep's `index`, a metric, a simulation's time) is written as before. It
//! finds the dictionary in the shapes a grid makes without a lookup per row: the chunk is cut
//! into runs of equal values, and only the runs' smallest period is looked up, the rest
//! repeating it (an inner swept parameter cycles, a middle one cycles in runs, an outer one is
//! a few runs). A column of distinct values costs two comparisons a row before it is PLAIN.
//!
//! Reference: the Apache Parquet format specification, "Encodings": Dictionary Encoding
//! (`RLE_DICTIONARY` = 8), and the RLE/Bit-Packing Hybrid (`RLE` = 3), whose data page form
//! is one byte of bit width, then the runs: a ULEB128 header `count << 1` and the value in
//! `ceil(width / 8)` little-endian bytes, or `groups << 1 | 1` and `groups` × 8 values packed
//! `width` bits each, least significant bit first.

use std::collections::HashMap;
use std::hash::Hash;
use std::ops::Range;

use super::bits::{self, read_uleb128, uleb128};
use crate::binary::Values;

/// A column chunk dictionary-encoded: the two pages' bodies.
pub(super) struct Encoded {
    /// The distinct values in the order first met, PLAIN.
    pub(super) dictionary: Vec<u8>,
    /// How many values the dictionary holds.
    pub(super) entries: usize,
    /// Each row's index into the dictionary: the bit width, then the hybrid's runs.
    pub(super) indices: Vec<u8>,
}

/// Rows `rows` of `values` dictionary-encoded, where that is smaller than their PLAIN encoding
/// of `plain` bytes (the page header it adds counted).
pub(super) fn encode(values: &Values, rows: Range<usize>, plain: usize) -> Option<Encoded> {
    if rows.len() < 2 {
        return None;
    }
    let (dictionary, entries, runs) = match values {
        Values::Numbers(v) => {
            let (entries, runs) = index(&v[rows], |x| x.to_bits())?;
            let mut dictionary = Vec::with_capacity(8 * entries.len());
            for bits in &entries {
                dictionary.extend_from_slice(&bits.to_le_bytes());
            }
            (dictionary, entries.len(), runs)
        }
        // A sweep's `error` where no case failed: one run, told without comparing strings.
        Values::Text(v) if v[rows.clone()].iter().all(String::is_empty) => {
            (0u32.to_le_bytes().to_vec(), 1, vec![(0, rows.len())])
        }
        Values::Text(v) => {
            let (entries, runs) = index(&v[rows], |s| Text(s))?;
            let mut dictionary = Vec::new();
            for Text(s) in &entries {
                dictionary.extend_from_slice(&(s.len() as u32).to_le_bytes());
                dictionary.extend_from_slice(s.as_bytes());
            }
            (dictionary, entries.len(), runs)
        }
    };
    let indices = hybrid(&runs, width(entries));
    // The dictionary page's header: about 20 bytes.
    (dictionary.len() + indices.len() + 24 < plain).then_some(Encoded {
        dictionary,
        entries,
        indices,
    })
}

/// A string as a key, equal to another as `str`s are, but telling two empty ones equal without
/// calling `memcmp`: a sweep's `error` is empty in almost every row, an empty `String`'s
/// pointer is dangling, and `memcmp` of 0 bytes from it took about 170 ns here (the wide masked
/// load it begins with touches an unmapped page, which the processor resolves slowly).
#[derive(Clone, Copy, Hash)]
struct Text<'a>(&'a str);

impl PartialEq for Text<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.0.len() == other.0.len() && (self.0.is_empty() || self.0 == other.0)
    }
}

impl Eq for Text<'_> {}

/// The bits an index takes for a dictionary of `entries` values: at least one, which every
/// reader takes (a width of 0 is legal but not universally read).
fn width(entries: usize) -> u32 {
    (usize::BITS - entries.saturating_sub(1).leading_zeros()).max(1)
}

/// A run of rows: their index into the dictionary, and how many they are.
type Run = (u32, usize);

/// The distinct keys of the values `v` (doubles by their bits, so that NaNs and signed zeros
/// come back exactly), in the order first met, and the values' indices into them as runs;
/// `None` where more than a quarter of them would be looked up.
///
/// The values are cut into runs of equal keys, and only the runs' smallest period is looked
/// up: the rest repeat it. Two passes that compile to wide comparisons come first: a column of
/// distinct values (many runs, its first value never coming back, so no period short enough)
/// is PLAIN after them.
fn index<'a, T, K: Copy + Eq + Hash>(
    v: &'a [T],
    key: impl Fn(&'a T) -> K,
) -> Option<(Vec<K>, Vec<Run>)> {
    let (head, rest) = v.split_first()?;
    let first = key(head);
    let most = v.len() / 4;
    // At least `most` runs (counted in as few values as hold them) and no period short enough.
    let prefix = &v[..v.len().min(most + 1)];
    let changes: usize = prefix
        .iter()
        .zip(&prefix[1..])
        .map(|(a, b)| usize::from(key(a) != key(b)))
        .sum();
    if changes >= most && !rest.iter().fold(false, |seen, x| seen | (key(x) == first)) {
        return None;
    }
    let mut keys: Vec<K> = Vec::new();
    let mut lengths: Vec<usize> = Vec::new();
    let (mut last, mut start) = (first, 0);
    for (i, x) in v.iter().enumerate().skip(1) {
        let k = key(x);
        if k != last {
            keys.push(last);
            lengths.push(i - start);
            (last, start) = (k, i);
        }
    }
    keys.push(last);
    lengths.push(v.len() - start);
    let looked_up = period(&keys);
    if looked_up > most.max(1) {
        return None;
    }
    let mut seen: HashMap<K, u32> = HashMap::with_capacity(looked_up);
    let mut entries = Vec::new();
    let mut runs: Vec<Run> = Vec::with_capacity(keys.len());
    for (j, (&k, &len)) in keys.iter().zip(&lengths).enumerate() {
        let i = if j < looked_up {
            *seen.entry(k).or_insert_with(|| {
                entries.push(k);
                entries.len() as u32 - 1
            })
        } else {
            runs[j - looked_up].0
        };
        runs.push((i, len));
    }
    Some((entries, runs))
}

/// The smallest period of `s`: the least `p` with `s[j] == s[j - p]` for every `j >= p`
/// (`s.len()` where there is none shorter). It is the length less the longest border (a proper
/// prefix that is also a suffix), which the prefix function of Knuth, Morris and Pratt finds
/// in linear time.
fn period<K: Eq>(s: &[K]) -> usize {
    let mut border = vec![0usize; s.len()];
    for j in 1..s.len() {
        let mut b = border[j - 1];
        while b > 0 && s[j] != s[b] {
            b = border[b - 1];
        }
        if s[j] == s[b] {
            b += 1;
        }
        border[j] = b;
    }
    s.len() - border.last().copied().unwrap_or(0)
}

/// A run of at least this many equal indices is written as one (RLE); shorter ones are packed.
const RUN: usize = 8;

/// Indices given as runs (each index below 2^`width`, neighbouring runs' indices different) in
/// the hybrid's data page form: a run of at least [`RUN`] as one, shorter ones packed.
fn hybrid(runs: &[Run], width: u32) -> Vec<u8> {
    let mut out = vec![width as u8];
    let bytes = width.div_ceil(8) as usize;
    // The indices waiting to be packed: a run can be written as one only after a whole number
    // of groups of 8 of them, so its first indices complete a part-filled group.
    let mut waiting: Vec<u32> = Vec::new();
    for &(index, len) in runs {
        let fill = ((RUN - waiting.len() % RUN) % RUN).min(len);
        if len - fill >= RUN {
            waiting.extend(std::iter::repeat_n(index, fill));
            pack(&waiting, width, &mut out);
            waiting.clear();
            uleb128(((len - fill) as u64) << 1, &mut out);
            out.extend_from_slice(&index.to_le_bytes()[..bytes]);
        } else {
            waiting.extend(std::iter::repeat_n(index, len));
        }
    }
    pack(&waiting, width, &mut out);
    out
}

/// Appends `values` as one bit-packed run, the last group of 8 padded with zeros.
fn pack(values: &[u32], width: u32, out: &mut Vec<u8>) {
    if values.is_empty() {
        return;
    }
    let groups = values.len().div_ceil(RUN);
    uleb128(((groups as u64) << 1) | 1, out);
    let padding = std::iter::repeat_n(0, groups * RUN - values.len());
    bits::pack(
        values.iter().map(|&v| u64::from(v)).chain(padding),
        width,
        out,
    );
}

/// Reads `n` indices, each below `entries`, from a data page's body in the hybrid form;
/// an error names what is wrong, and no run makes more than `n` values.
pub(super) fn indices(body: &[u8], n: usize, entries: usize) -> Result<Vec<u32>, String> {
    let (&width, mut at) = body
        .split_first()
        .ok_or("a dictionary-encoded page is empty")?;
    let width = u32::from(width);
    if width > 32 {
        return Err(format!("its indices are {width} bits wide, beyond 32"));
    }
    let bytes = width.div_ceil(8) as usize;
    let check = |i: u64| {
        u32::try_from(i)
            .ok()
            .filter(|&i| (i as usize) < entries)
            .ok_or_else(|| format!("an index {i} is beyond its {entries}-value dictionary"))
    };
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let header = read_uleb128(&mut at, "a run's header")?;
        let count = usize::try_from(header >> 1).unwrap_or(usize::MAX);
        if header & 1 == 0 {
            if count > n - out.len() {
                return Err(format!(
                    "a run of {count} indices goes past the page's {n} values"
                ));
            }
            let (value, rest) = at.split_at_checked(bytes).ok_or("its indices end early")?;
            at = rest;
            let mut le = [0u8; 8];
            le[..bytes].copy_from_slice(value);
            let value = check(u64::from_le_bytes(le))?;
            out.resize(out.len() + count, value);
        } else {
            let size = count
                .checked_mul(width as usize)
                .ok_or("its indices end early")?;
            let (packed, rest) = at.split_at_checked(size).ok_or("its indices end early")?;
            at = rest;
            let take = count.saturating_mul(RUN).min(n - out.len());
            bits::unpack(packed, width, take, |v| {
                out.push(check(v)?);
                Ok(())
            })?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`hybrid`] of indices given one by one.
    fn runs_of(indices: &[u32], width: u32) -> Vec<u8> {
        let mut runs: Vec<Run> = Vec::new();
        for &i in indices {
            match runs.last_mut() {
                Some((last, len)) if *last == i => *len += 1,
                _ => runs.push((i, 1)),
            }
        }
        hybrid(&runs, width)
    }

    /// Every run shape: runs shorter and longer than [`RUN`], at every offset against the
    /// groups of 8, a run to the end, widths from 1 to 17 bits; read back exactly.
    #[test]
    fn indices_read_back_whatever_their_runs() {
        for width in [1u32, 2, 3, 7, 8, 9, 16, 17] {
            let top = (1u64 << width) as u32;
            let mut v = Vec::new();
            let mut state = 12345u64;
            for run in 0..200usize {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let value = ((state >> 33) as u32) % top;
                let len = [1, 2, 7, 8, 9, 15, 16, 30][run % 8] + (run % 3);
                v.extend(std::iter::repeat_n(value, len));
            }
            for cut in [v.len(), v.len() - 1, v.len() - 5, 13, 8, 1] {
                let part = &v[..cut];
                let bytes = runs_of(part, width);
                let back = indices(&bytes, part.len(), top as usize).unwrap();
                assert_eq!(back, part, "width {width}, {cut} indices");
            }
        }
        // One long run takes a header and a value, not a bit per row.
        let run = vec![3u32; 100_000];
        let bytes = runs_of(&run, 2);
        assert!(bytes.len() < 8, "{} bytes", bytes.len());
        assert_eq!(indices(&bytes, run.len(), 4).unwrap(), run);
    }

    /// The encoded form against the specification's worked example in "RLE/Bit-Packing Hybrid":
    /// the values 0 to 7 at a width of 3 pack into the bytes 0x88, 0xC6, 0xFA.
    #[test]
    fn the_packing_is_the_specifications() {
        let bytes = runs_of(&[0, 1, 2, 3, 4, 5, 6, 7], 3);
        assert_eq!(bytes, [3, 0b11, 0x88, 0xC6, 0xFA]);
        // An RLE run: header 10 << 1, the value in one byte.
        assert_eq!(runs_of(&[5; 10], 3), [3, 20, 5]);
    }

    #[test]
    fn the_period_is_the_smallest_that_repeats() {
        assert_eq!(period(&[1, 2, 3, 1, 2, 3, 1]), 3);
        assert_eq!(period(&[1, 1, 1]), 1);
        assert_eq!(period(&[1, 2, 1, 3, 1, 2, 1, 3, 1, 2]), 4);
        assert_eq!(period(&[1, 2, 3, 4]), 4);
        assert_eq!(period(&[1, 2, 1, 1]), 3);
        assert_eq!(period::<u8>(&[]), 0);
        // Against the definition, over every sequence of 8 values from {0, 1, 2}.
        for code in 0..3usize.pow(8) {
            let s: Vec<usize> = (0..8).map(|d| code / 3usize.pow(d) % 3).collect();
            let least = (1..=8).find(|&p| (p..8).all(|j| s[j] == s[j - p])).unwrap();
            assert_eq!(period(&s), least, "{s:?}");
        }
    }

    #[test]
    fn a_damaged_page_of_indices_is_refused() {
        let good = runs_of(&[0, 1, 2, 3, 4, 5, 6, 7, 1, 1, 1, 1, 1, 1, 1, 1, 1], 3);
        assert!(indices(&good, 17, 8).is_ok());
        let err = |b: &[u8], n, entries| indices(b, n, entries).unwrap_err();
        assert!(err(&good, 17, 7).contains("beyond its 7-value dictionary"));
        assert!(err(&good[..good.len() - 1], 17, 8).contains("end early"));
        assert!(err(&good, 16, 8).contains("past the page"));
        assert!(err(&[33, 2], 1, 8).contains("33 bits"));
        assert!(err(&[], 1, 8).contains("empty"));
        // A run header that never ends, and a run of 2^61 values.
        assert!(
            err(
                &[
                    3, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F
                ],
                1,
                8
            )
            .contains("too long")
        );
        assert!(
            err(
                &[3, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x40, 0],
                1,
                8
            )
            .contains("past the page")
        );
    }

    #[test]
    fn a_column_takes_a_dictionary_only_where_it_is_smaller() {
        let plain = |n: usize| 8 * n;
        // The outer parameter of a grid: long runs.
        let outer = Values::Numbers((0..16_384).map(|i| f64::from(i / 3000)).collect());
        let e = encode(&outer, 0..16_384, plain(16_384)).expect("runs pay");
        assert_eq!(e.entries, 6);
        assert!(e.dictionary.len() + e.indices.len() < 100);
        // An inner one cycling through 1,000 values: 10 bits a row.
        let inner = Values::Numbers((0..16_384).map(|i| f64::from(i % 1000) * 0.1).collect());
        let e = encode(&inner, 0..16_384, plain(16_384)).expect("a cycle pays");
        assert_eq!(e.entries, 1000);
        assert!(e.indices.len() < 16_384 * 10 / 8 + 100);
        // A middle one: runs of 7 rows cycling through 50 values, from mid-run.
        let middle = Values::Numbers((0..16_400).map(|i| f64::from((i / 7) % 50)).collect());
        let e = encode(&middle, 16..16_400, plain(16_384)).expect("cycling runs pay");
        assert_eq!(e.entries, 50);
        // Distinct values (an index, a metric) do not, nor one row.
        let distinct = Values::Numbers((0..16_384).map(f64::from).collect());
        assert!(encode(&distinct, 0..16_384, plain(16_384)).is_none());
        assert!(encode(&outer, 5..6, plain(1)).is_none());
        // NaN, -0.0 and 0.0 are three values.
        let signs = Values::Numbers([0.0, -0.0, f64::NAN].repeat(100));
        assert_eq!(encode(&signs, 0..300, plain(300)).unwrap().entries, 3);
        // Errors: empty but for a few.
        let errors = Values::Text(
            (0..16_384)
                .map(|i| {
                    if i % 1000 == 7 {
                        "diverged".to_string()
                    } else {
                        String::new()
                    }
                })
                .collect(),
        );
        let e = encode(&errors, 0..16_384, 4 * 16_384 + 16 * 8).expect("a few reasons pay");
        assert_eq!((e.entries, e.dictionary.len()), (2, 4 + 4 + 8));
    }
}
