//! A stored record as the readers of a study folder keep it ([`CompactRecord`]): what
//! `pdstudy collect`, `status` and the planner read, in about a third of a [`RunRecord`]'s
//! memory, so that a study of 10⁶ records fits in memory (issue 17, "Scale").
//!
//! What is left out or shared, and why that loses nothing:
//! - the key, the plan position (`index`, `point`, `seed_index`) and the grid values: the
//!   key is the record's place in [`crate::record::StoredRuns`], and the plan knows the rest
//!   (`study::records` takes them from the plan, as it always did);
//! - the texts that repeat over a study (study name, version, stop reason, shard, message)
//!   and the list of metric names are shared ([`Texts`]): one copy per distinct value, not
//!   one per record;
//! - the metric values are packed: 8 bytes a value and 2 bits of kind, instead of a
//!   `(String, Option<MetricValue>)` per metric.
//!
//! Every value a table reads is kept exactly (the same bits): [`CompactRecord::to_record`]
//! gives back the [`RunRecord`] with the plan's position and grid.

use crate::common::Value;
use crate::record::{Cost, MetricValue, Provenance, RunRecord};
use crate::scene::Status;
use std::collections::HashSet;
use std::sync::Arc;

/// One text shared by every record that holds it.
pub type Text = Arc<str>;

/// The shared texts of the records of one folder: each distinct value once.
#[derive(Default)]
pub struct Texts {
    texts: HashSet<Text>,
    names: HashSet<Arc<[Text]>>,
    provenances: HashSet<Arc<Provenance>>,
}

impl Texts {
    /// The shared copy of `s`.
    pub fn text(&mut self, s: &str) -> Text {
        if let Some(t) = self.texts.get(s) {
            return t.clone();
        }
        let t: Text = Arc::from(s);
        self.texts.insert(t.clone());
        t
    }

    /// The shared copy of a record's provenance.
    fn provenance(&mut self, p: Provenance) -> Arc<Provenance> {
        if let Some(q) = self.provenances.get(&p) {
            return q.clone();
        }
        let q = Arc::new(p);
        self.provenances.insert(q.clone());
        q
    }

    /// The shared copy of a record's list of metric names.
    fn names(&mut self, metrics: &[(String, Option<MetricValue>)]) -> Arc<[Text]> {
        let names: Vec<Text> = metrics.iter().map(|(n, _)| self.text(n)).collect();
        if let Some(n) = self.names.get(names.as_slice()) {
            return n.clone();
        }
        let n: Arc<[Text]> = names.into();
        self.names.insert(n.clone());
        n
    }
}

/// Metric values packed: the values' bits, then their kinds, 2 bits each (null, yes/no,
/// count, number). A `MetricValue` with its `Option` takes 16 bytes; this takes 8¼.
#[derive(Debug, Clone, PartialEq)]
struct Packed {
    words: Box<[u64]>,
}

const NULL: u64 = 0;
const BOOL: u64 = 1;
const INT: u64 = 2;
const FLOAT: u64 = 3;

impl Packed {
    fn new(values: impl ExactSizeIterator<Item = Option<MetricValue>>) -> Packed {
        let n = values.len();
        let mut words = vec![0u64; n + n.div_ceil(32)];
        for (i, v) in values.enumerate() {
            let (kind, bits) = match v {
                None => (NULL, 0),
                Some(MetricValue::Bool(b)) => (BOOL, u64::from(b)),
                Some(MetricValue::Int(x)) => (INT, x as u64),
                Some(MetricValue::Float(x)) => (FLOAT, x.to_bits()),
            };
            words[i] = bits;
            words[n + i / 32] |= kind << (2 * (i % 32));
        }
        Packed {
            words: words.into(),
        }
    }

    /// Value `i` of `n`.
    fn get(&self, i: usize, n: usize) -> Option<MetricValue> {
        let bits = self.words[i];
        match (self.words[n + i / 32] >> (2 * (i % 32))) & 3 {
            BOOL => Some(MetricValue::Bool(bits != 0)),
            INT => Some(MetricValue::Int(bits as i64)),
            FLOAT => Some(MetricValue::Float(f64::from_bits(bits))),
            _ => None,
        }
    }
}

/// A stored record without its key, plan position and grid values (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct CompactRecord {
    /// The study's name.
    pub study: Text,
    /// Base seed of the study.
    pub base_seed: u64,
    /// How the run ended.
    pub status: Status,
    /// The error or warning message.
    pub message: Option<Text>,
    /// Why the run ended.
    pub stop_reason: Text,
    /// The stored metric names, in the record's order.
    names: Arc<[Text]>,
    /// Their values.
    values: Packed,
    /// The run's cost.
    pub cost: Cost,
    /// Quasi-static runs: (displacement m, force N).
    pub curve: Box<[(f64, f64)]>,
    /// pdstudy version that ran it.
    pub version: Text,
    /// The code that ran it (shared).
    pub provenance: Arc<Provenance>,
    /// The shard that ran it (`i/N`), if sharded.
    pub shard: Option<Text>,
    /// As stored (see [`RunRecord::copy_of`]).
    pub copy_of: Option<u64>,
}

impl CompactRecord {
    /// The compact form of `r`, its texts shared through `texts`.
    pub fn new(r: RunRecord, texts: &mut Texts) -> CompactRecord {
        CompactRecord {
            study: texts.text(&r.study),
            base_seed: r.base_seed,
            status: r.status,
            message: r.message.as_deref().map(|m| texts.text(m)),
            stop_reason: texts.text(&r.stop_reason),
            names: texts.names(&r.metrics),
            values: Packed::new(r.metrics.into_iter().map(|(_, v)| v)),
            cost: r.cost,
            curve: r.curve.into(),
            version: texts.text(&r.version),
            provenance: texts.provenance(r.provenance),
            shard: r.shard.as_deref().map(|s| texts.text(s)),
            copy_of: r.copy_of,
        }
    }

    /// The full record, with the key, plan position and grid values given.
    pub fn to_record(
        &self,
        key: &str,
        (index, point, seed_index): (u64, u64, u64),
        grid: &[(String, Value)],
    ) -> RunRecord {
        RunRecord {
            key: key.to_string(),
            study: self.study.to_string(),
            index,
            point,
            grid: grid.to_vec(),
            seed_index,
            base_seed: self.base_seed,
            status: self.status,
            message: self.message.as_deref().map(str::to_string),
            stop_reason: self.stop_reason.to_string(),
            metrics: self.metrics().map(|(n, v)| (n.to_string(), v)).collect(),
            cost: self.cost.clone(),
            curve: self.curve.to_vec(),
            version: self.version.to_string(),
            provenance: (*self.provenance).clone(),
            shard: self.shard.as_deref().map(str::to_string),
            copy_of: self.copy_of,
        }
    }

    /// (name, value) of every stored metric, in the record's order.
    pub fn metrics(&self) -> impl Iterator<Item = (&str, Option<MetricValue>)> + '_ {
        let n = self.names.len();
        self.names
            .iter()
            .enumerate()
            .map(move |(i, name)| (&**name, self.values.get(i, n)))
    }

    /// The stored value of a metric, if defined.
    pub fn metric(&self, name: &str) -> Option<MetricValue> {
        let i = self.position(name)?;
        self.values.get(i, self.names.len())
    }

    /// The position of a metric among the record's names. The tables read one metric of
    /// every record in turn, and the records of a study share one list of names: the last
    /// answer is kept per thread (by the list's and the name's addresses) and checked
    /// against the name before it is used, so a stale guess costs one comparison, never a
    /// wrong value. This was a sixth of `pdstudy collect`'s time at 10⁶ records.
    fn position(&self, name: &str) -> Option<usize> {
        thread_local! {
            static LAST: std::cell::Cell<(usize, usize, usize)> =
                const { std::cell::Cell::new((0, 0, usize::MAX)) };
        }
        let key = (self.names.as_ptr() as usize, name.as_ptr() as usize);
        let (list, text, i) = LAST.get();
        if (list, text) == key && self.names.get(i).is_some_and(|n| &**n == name) {
            return Some(i);
        }
        let i = self.names.iter().position(|n| &**n == name)?;
        LAST.set((key.0, key.1, i));
        Some(i)
    }

    /// Whether the run ended `ok`.
    pub fn is_ok(&self) -> bool {
        self.status == Status::Ok
    }

    /// As [`RunRecord::value`]: from `ok` runs only, finite; counts as numbers, yes/no as 1/0.
    pub fn value(&self, metric: &str) -> Option<f64> {
        if !self.is_ok() {
            return None;
        }
        self.metric(metric)?.statistic()
    }

    /// As [`RunRecord::flag`]: a yes/no metric of an `ok` run.
    pub fn flag(&self, metric: &str) -> Option<bool> {
        if !self.is_ok() {
            return None;
        }
        match self.metric(metric)? {
            MetricValue::Bool(b) => Some(b),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gives_back_the_record_bit_for_bit() {
        let mut cost = Cost::none(2);
        cost.wall_s = 1.25;
        let r = RunRecord {
            key: "k".into(),
            study: "s".into(),
            index: 3,
            point: 1,
            grid: vec![("heterogeneity".into(), Value::Float(0.05))],
            seed_index: 2,
            base_seed: 7,
            status: Status::Ok,
            message: Some("warn".into()),
            stop_reason: "end".into(),
            metrics: vec![
                ("a".into(), Some(MetricValue::Float(-0.0))),
                ("b".into(), Some(MetricValue::Int(-5))),
                ("c".into(), Some(MetricValue::Bool(true))),
                ("d".into(), None),
                ("e".into(), Some(MetricValue::Float(f64::MIN_POSITIVE))),
                ("f".into(), Some(MetricValue::Int(i64::MIN))),
            ],
            cost,
            curve: vec![(0.0, 1.0), (1e-3, 2.0)],
            version: "0.1.0".into(),
            provenance: Provenance {
                commit: "abc".into(),
                tree: "dirty".into(),
                physics: "0123456789abcdef".into(),
            },
            shard: Some("1/2".into()),
            copy_of: None,
        };
        let mut texts = Texts::default();
        let c = CompactRecord::new(r.clone(), &mut texts);
        let back = c.to_record("k", (3, 1, 2), &r.grid);
        assert_eq!(back, r);
        assert_eq!(
            back.metrics[0].1.as_ref().map(|v| match v {
                MetricValue::Float(x) => x.to_bits(),
                _ => 0,
            }),
            Some((-0.0f64).to_bits())
        );
        assert_eq!(c.value("b"), Some(-5.0));
        assert_eq!(c.flag("c"), Some(true));
        assert_eq!(c.metric("d"), None);
        // A second record shares the texts and the names.
        let c2 = CompactRecord::new(r, &mut texts);
        assert!(Arc::ptr_eq(&c.names, &c2.names));
        assert!(Arc::ptr_eq(&c.study, &c2.study));
        assert!(Arc::ptr_eq(&c.provenance, &c2.provenance));
    }

    #[test]
    fn packs_more_than_32_values() {
        let vals: Vec<Option<MetricValue>> = (0..70)
            .map(|i| match i % 4 {
                0 => None,
                1 => Some(MetricValue::Bool(i % 3 == 0)),
                2 => Some(MetricValue::Int(i)),
                _ => Some(MetricValue::Float(i as f64 / 7.0)),
            })
            .collect();
        let p = Packed::new(vals.clone().into_iter());
        let back: Vec<Option<MetricValue>> = (0..70).map(|i| p.get(i, 70)).collect();
        assert_eq!(back, vals);
    }
}
