//! The bit-level pieces the Parquet encodings share: ULEB128 integers (and zigzag for signed
//! ones), and values packed `width` bits each, least significant bit first, as the
//! RLE/bit-packing hybrid ([`super::dictionary`]) and `DELTA_BINARY_PACKED` ([`super::delta`])
//! both pack them.
//!
//! Reference: the Apache Parquet format specification, "Encodings" (RLE/Bit-Packing Hybrid,
//! Delta Encoding).

/// Appends `v` as ULEB128: seven bits a byte, least significant first, the high bit set on every
/// byte but the last.
pub(super) fn uleb128(mut v: u64, out: &mut Vec<u8>) {
    while v >= 0x80 {
        out.push(v as u8 | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

/// Appends the signed `v` zigzag-encoded (0, -1, 1, -2, … as 0, 1, 2, 3, …) as ULEB128.
pub(super) fn zigzag(v: i64, out: &mut Vec<u8>) {
    uleb128(((v << 1) ^ (v >> 63)) as u64, out);
}

/// Reads a ULEB128 integer from the front of `at`, which it advances; `what` names it in the
/// error.
pub(super) fn read_uleb128(at: &mut &[u8], what: &str) -> Result<u64, String> {
    let mut v = 0u64;
    let mut shift = 0;
    loop {
        let (&b, rest) = at
            .split_first()
            .ok_or_else(|| format!("{what} ends early"))?;
        *at = rest;
        if shift > 63 {
            return Err(format!("{what} is too long for 64 bits"));
        }
        v |= u64::from(b & 0x7F) << shift;
        shift += 7;
        if b < 0x80 {
            return Ok(v);
        }
    }
}

/// Reads a zigzag-encoded signed integer (see [`zigzag`]).
pub(super) fn read_zigzag(at: &mut &[u8], what: &str) -> Result<i64, String> {
    let v = read_uleb128(at, what)?;
    Ok((v >> 1) as i64 ^ -((v & 1) as i64))
}

/// Appends `values`, each below 2^`width` (`width` at most 64), packed `width` bits each,
/// least significant bit first; the last byte is filled with zeros.
pub(super) fn pack(values: impl IntoIterator<Item = u64>, width: u32, out: &mut Vec<u8>) {
    let mut acc = 0u128;
    let mut filled = 0;
    for v in values {
        acc |= u128::from(v) << filled;
        filled += width;
        while filled >= 8 {
            out.push(acc as u8);
            acc >>= 8;
            filled -= 8;
        }
    }
    if filled > 0 {
        out.push(acc as u8);
    }
}

/// The first `count` values packed `width` bits each in `bytes` (which must hold them: a
/// caller takes `count * width / 8` bytes, or fewer where it knows the rest are padding),
/// handed to `each` in order; missing bytes read as zeros.
pub(super) fn unpack(
    bytes: &[u8],
    width: u32,
    count: usize,
    mut each: impl FnMut(u64) -> Result<(), String>,
) -> Result<(), String> {
    let mask = if width == 64 {
        u64::MAX
    } else {
        (1u64 << width) - 1
    };
    let mut acc = 0u128;
    let mut filled = 0;
    let mut from = bytes.iter();
    for _ in 0..count {
        while filled < width {
            acc |= u128::from(*from.next().unwrap_or(&0)) << filled;
            filled += 8;
        }
        each(acc as u64 & mask)?;
        acc >>= width;
        filled -= width;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_and_packed_values_read_back() {
        for v in [0u64, 1, 127, 128, 300, 1 << 35, u64::MAX] {
            let mut out = Vec::new();
            uleb128(v, &mut out);
            assert_eq!(read_uleb128(&mut out.as_slice(), "it").unwrap(), v);
        }
        // The specification's examples: 300 is 0xAC 0x02; zigzag takes -1 to 1 and 1 to 2.
        let mut out = Vec::new();
        uleb128(300, &mut out);
        zigzag(-1, &mut out);
        zigzag(1, &mut out);
        zigzag(i64::MIN, &mut out);
        assert_eq!(&out[..4], [0xAC, 0x02, 1, 2]);
        let mut at = &out[2..];
        assert_eq!(read_zigzag(&mut at, "it").unwrap(), -1);
        assert_eq!(read_zigzag(&mut at, "it").unwrap(), 1);
        assert_eq!(read_zigzag(&mut at, "it").unwrap(), i64::MIN);
        assert!(
            read_uleb128(&mut [0x80u8].as_slice(), "a count")
                .unwrap_err()
                .contains("a count ends early")
        );
        assert!(
            read_uleb128(&mut [0xFFu8; 11].as_slice(), "it")
                .unwrap_err()
                .contains("64 bits")
        );
        for width in [0u32, 1, 3, 8, 13, 32, 63, 64] {
            let mask = if width == 64 {
                u64::MAX
            } else {
                (1u64 << width) - 1
            };
            let values: Vec<u64> = (0..37u64)
                .map(|i| i.wrapping_mul(0x9E37_79B9_7F4A_7C15) & mask)
                .collect();
            let mut out = Vec::new();
            pack(values.iter().copied(), width, &mut out);
            assert_eq!(out.len(), (37 * width as usize).div_ceil(8));
            let mut back = Vec::new();
            unpack(&out, width, 37, |v| {
                back.push(v);
                Ok(())
            })
            .unwrap();
            assert_eq!(back, values, "width {width}");
        }
    }
}
