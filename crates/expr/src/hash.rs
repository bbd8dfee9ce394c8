//! A fast hasher for the pool's interning tables and the memo tables of its algorithms.
//!
//! The keys are small integers and short node structs from a trusted process; the standard
//! library's SipHash defends against hash flooding that cannot happen here and costs several
//! times more per lookup, which dominates symbolic derivation. This is the multiply–rotate
//! hash used by the Rust compiler (FxHash): one rotate, xor and multiply per word.

use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// A `HashMap` with [`FastHasher`].
pub type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FastHasher>>;
/// A `HashSet` with [`FastHasher`].
pub type FastSet<K> = HashSet<K, BuildHasherDefault<FastHasher>>;

/// The multiply–rotate hasher. Not resistant to chosen collisions; do not use it for keys
/// an adversary controls in bulk.
#[derive(Clone, Copy, Debug, Default)]
pub struct FastHasher {
    hash: u64,
}

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl FastHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(SEED);
    }
}

impl Hasher for FastHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.add(u64::from_le_bytes(w));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(w));
        }
    }

    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }

    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }

    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }

    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }

    /// The hash, rotated: a product's low bits depend only on the low bits of its factors, so
    /// keys that differ only in their high bytes (the names `x[10001]`, `x[10002]`, ... in one
    /// word) would share the low bits hashbrown picks buckets with, and every lookup would
    /// probe through all of them. The rotation brings the well-mixed high bits down (as
    /// rustc-hash 2 does).
    #[inline]
    fn finish(&self) -> u64 {
        self.hash.rotate_left(26)
    }
}

/// How many entries a [`SmallMap`] (and so a [`Visited`]) scans before they move into its
/// hash table.
const SMALL_ENTRIES: usize = 32;

/// A map from nodes to values for one traversal: a short list scanned linearly while it is
/// small, a [`FastMap`] beyond. Most expressions a derivation walks (an energy term, a
/// residual, a matrix entry) have a few dozen nodes, where allocating and growing a hash
/// table costs more than the scan; a large one still costs O(1) per node.
pub(crate) struct SmallMap<K, V> {
    small: smallvec::SmallVec<[(K, V); SMALL_ENTRIES]>,
    large: FastMap<K, V>,
}

impl<K, V> Default for SmallMap<K, V> {
    fn default() -> Self {
        SmallMap {
            small: smallvec::SmallVec::new(),
            large: FastMap::default(),
        }
    }
}

impl<K: Copy + Eq + std::hash::Hash, V: Copy> SmallMap<K, V> {
    /// Sets `key` to `value` unless it has one; whether it was new.
    #[inline]
    pub(crate) fn insert_new(&mut self, key: K, value: V) -> bool {
        if self.large.is_empty() {
            if self.small.iter().any(|(k, _)| *k == key) {
                return false;
            }
            if self.small.len() < SMALL_ENTRIES {
                self.small.push((key, value));
                return true;
            }
            self.large.extend(self.small.drain(..));
        }
        match self.large.entry(key) {
            std::collections::hash_map::Entry::Occupied(_) => false,
            std::collections::hash_map::Entry::Vacant(slot) => {
                slot.insert(value);
                true
            }
        }
    }

    /// The value of `key`, if it has one.
    #[inline]
    pub(crate) fn get(&self, key: K) -> Option<V> {
        if self.large.is_empty() {
            self.small.iter().find(|(k, _)| *k == key).map(|&(_, v)| v)
        } else {
            self.large.get(&key).copied()
        }
    }
}

/// The nodes one traversal has visited ([`SmallMap`] without values).
pub(crate) struct Visited<T>(SmallMap<T, ()>);

impl<T> Default for Visited<T> {
    fn default() -> Self {
        Visited(SmallMap::default())
    }
}

impl<T: Copy + Eq + std::hash::Hash> Visited<T> {
    /// Adds `x`; whether it was new.
    #[inline]
    pub(crate) fn insert(&mut self, x: T) -> bool {
        self.0.insert_new(x, ())
    }

    /// Whether `x` has been added.
    #[inline]
    pub(crate) fn contains(&self, x: T) -> bool {
        self.0.get(x).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_map_agrees_with_a_hash_map_before_and_after_it_grows_one() {
        let mut small = SmallMap::default();
        let mut reference = HashMap::new();
        // 200 insertions of 90 distinct keys; a repeated key keeps its first value.
        for i in 0..200u32 {
            let key = (i * 37) % 90;
            let new = !reference.contains_key(&key);
            if new {
                reference.insert(key, i);
            }
            assert_eq!(small.insert_new(key, i), new, "insert {key} at step {i}");
            for k in 0..95u32 {
                assert_eq!(
                    small.get(k),
                    reference.get(&k).copied(),
                    "get {k} at step {i}"
                );
            }
        }
    }

    #[test]
    fn visited_agrees_with_a_hash_set_before_and_after_it_grows_one() {
        let mut visited = Visited::default();
        let mut reference = HashSet::new();
        // 200 insertions of 90 distinct values, repeats both before and after the switch.
        for i in 0..200u32 {
            let x = (i * 37) % 90;
            assert_eq!(
                visited.insert(x),
                reference.insert(x),
                "insert {x} at step {i}"
            );
            for y in 0..95u32 {
                assert_eq!(
                    visited.contains(y),
                    reference.contains(&y),
                    "contains {y} at step {i}"
                );
            }
        }
    }
}
