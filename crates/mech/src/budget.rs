//! The memory budget every dense computation is held to, and how a byte count is said.

/// The most memory one computation's matrices may take (1 GiB): a solve's iteration matrices,
/// a dense frequency response, dense M, C and K. A computation that would need more refuses at
/// its start, before allocating, with the figure and what fits instead.
pub const MEMORY_BUDGET: u64 = 1 << 30;

/// A byte count in words, in binary units: `1.0 GiB`, `763 MiB`, `12 KiB`.
pub fn bytes_text(bytes: u64) -> String {
    let b = bytes as f64;
    let (gib, mib) = (f64::from(1u32 << 30), f64::from(1u32 << 20));
    if b >= gib {
        format!("{:.1} GiB", b / gib)
    } else if b >= mib {
        format!("{:.0} MiB", b / mib)
    } else {
        format!("{:.0} KiB", (b / 1024.0).max(1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_counts_read_in_the_nearest_binary_unit() {
        assert_eq!(bytes_text(MEMORY_BUDGET), "1.0 GiB");
        assert_eq!(bytes_text(800 << 20), "800 MiB");
        assert_eq!(bytes_text(100), "1 KiB");
        assert_eq!(bytes_text(12 << 10), "12 KiB");
    }
}
