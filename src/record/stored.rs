//! The records of a study folder as read ([`StoredRuns`]): compact records by run key, the
//! texts they share, and nothing else, so that `pdstudy collect` and `status` of 10⁶ runs
//! hold a few hundred MB rather than gigabytes.
//!
//! Run keys are SHA-256 digests in lowercase hex (study::keys); those are kept as their 32
//! bytes (64 characters and a `String` would take three times as much). Any other key (hand
//! made, or from a future scheme) is kept as text, so no record is ever dropped for its key.

use crate::record::RunRecord;
use crate::record::compact::{CompactRecord, Texts};
use std::collections::HashMap;

/// A SHA-256 run key in lowercase hex as its bytes, or None.
fn digest(key: &str) -> Option<[u8; 32]> {
    let b = key.as_bytes();
    if b.len() != 64 {
        return None;
    }
    let nibble = |c: u8| match c {
        b'0'..=b'9' => Some(c - b'0'),
        b'a'..=b'f' => Some(c - b'a' + 10),
        _ => None,
    };
    let mut out = [0u8; 32];
    for (i, o) in out.iter_mut().enumerate() {
        *o = (nibble(b[2 * i])? << 4) | nibble(b[2 * i + 1])?;
    }
    Some(out)
}

fn hex(d: &[u8; 32]) -> String {
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// Stored records by run key.
#[derive(Default)]
pub struct StoredRuns {
    digests: HashMap<[u8; 32], CompactRecord>,
    others: HashMap<Box<str>, CompactRecord>,
    texts: Texts,
}

impl StoredRuns {
    /// Adds (or replaces) the record of `r.key`.
    pub fn insert(&mut self, mut r: RunRecord) {
        let key = std::mem::take(&mut r.key);
        let c = CompactRecord::new(r, &mut self.texts);
        match digest(&key) {
            Some(d) => {
                self.digests.insert(d, c);
            }
            None => {
                self.others.insert(key.into(), c);
            }
        }
    }

    /// The record of a run key.
    pub fn get(&self, key: &str) -> Option<&CompactRecord> {
        match digest(key) {
            Some(d) => self.digests.get(&d),
            None => self.others.get(key),
        }
    }

    /// Whether a run key has a record.
    pub fn contains_key(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    /// Keeps only the records for which `keep` holds.
    pub fn retain(&mut self, mut keep: impl FnMut(&CompactRecord) -> bool) {
        self.digests.retain(|_, r| keep(r));
        self.others.retain(|_, r| keep(r));
    }

    /// Makes room for `n` more records with digest keys.
    pub fn reserve(&mut self, n: usize) {
        self.digests.reserve(n);
    }

    /// Records stored.
    pub fn len(&self) -> usize {
        self.digests.len() + self.others.len()
    }

    /// True when nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every record, in no particular order.
    pub fn values(&self) -> impl Iterator<Item = &CompactRecord> + '_ {
        self.digests.values().chain(self.others.values())
    }

    /// Every (key, record), in no particular order (the keys written out as text).
    pub fn iter(&self) -> impl Iterator<Item = (String, &CompactRecord)> + '_ {
        self.digests
            .iter()
            .map(|(d, r)| (hex(d), r))
            .chain(self.others.iter().map(|(k, r)| (k.to_string(), r)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digests_round_trip_and_other_keys_are_kept() {
        let k = "00ff7a".repeat(10) + "0123";
        assert_eq!(hex(&digest(&k).unwrap()), k);
        assert_eq!(digest(&k.to_uppercase()), None);
        assert_eq!(digest("k1"), None);
    }
}
