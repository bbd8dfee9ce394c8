//! Grouping like terms and factors for the pool's constructors.

use smallvec::SmallVec;

use super::Expr;
use crate::hash::FastMap;

/// Values grouped by a key, the groups in order of their key's first appearance: a linear
/// scan while they are few (the usual sum or product has two or three), a hash index beyond.
pub(super) struct Groups<V> {
    keys: SmallVec<[Expr; 8]>,
    values: SmallVec<[SmallVec<[V; 2]>; 8]>,
    index: Option<FastMap<Expr, usize>>,
}

impl<V> Default for Groups<V> {
    fn default() -> Self {
        Groups {
            keys: SmallVec::new(),
            values: SmallVec::new(),
            index: None,
        }
    }
}

/// The most groups found by scanning before [`Groups`] builds its index.
const SCAN_GROUPS: usize = 16;

impl<V> Groups<V> {
    pub(super) fn push(&mut self, key: Expr, value: V) {
        let found = match &self.index {
            Some(index) => index.get(&key).copied(),
            None => self.keys.iter().position(|&k| k == key),
        };
        match found {
            Some(i) => self.values[i].push(value),
            None => {
                let i = self.keys.len();
                self.keys.push(key);
                self.values.push(smallvec::smallvec![value]);
                match &mut self.index {
                    Some(index) => {
                        index.insert(key, i);
                    }
                    None if i >= SCAN_GROUPS => {
                        self.index =
                            Some(self.keys.iter().enumerate().map(|(i, &k)| (k, i)).collect());
                    }
                    None => {}
                }
            }
        }
    }

    pub(super) fn len(&self) -> usize {
        self.keys.len()
    }

    /// The groups in order: (key, its values).
    pub(super) fn into_iter(self) -> impl Iterator<Item = (Expr, SmallVec<[V; 2]>)> {
        self.keys.into_iter().zip(self.values)
    }
}
