//! The `pdstudy` key–value metadata every table carries (SPEC §4, issue 5).

use crate::record::Provenance;
use crate::study::{PlacedRecord, StudyFile};
use std::collections::BTreeMap;

/// The `pdstudy` metadata of every table of a study (SPEC §4): the study, its file's hash,
/// and which code made its runs ([`runs_provenance`]).
pub fn metadata(
    study: &StudyFile,
    command: &str,
    shard: Option<&str>,
    runs: &serde_json::Value,
) -> Vec<(String, String)> {
    table_metadata(
        [
            ("study", study.name.as_str().into()),
            ("study_file_sha256", study.file_hash.as_str().into()),
            ("shard", shard.into()),
            ("runs_provenance", runs.clone()),
        ],
        command,
    )
}

/// Which code made the distinct runs of a table (copies of a shared run counted once): one
/// entry per (physics fingerprint, commit, tree state) with its number of runs, and the number
/// made by other physics than the binary writing the table's.
pub fn runs_provenance(recs: &[PlacedRecord]) -> (serde_json::Value, usize) {
    let mut by: BTreeMap<&Provenance, usize> = BTreeMap::new();
    for r in recs.iter().filter(|r| r.copy_of.is_none()) {
        *by.entry(r.provenance()).or_default() += 1;
    }
    let other: usize = by
        .iter()
        .filter(|(p, _)| !p.is_current())
        .map(|(_, n)| n)
        .sum();
    let list: Vec<serde_json::Value> = by
        .iter()
        .map(|(p, n)| {
            if p.is_unrecorded() {
                serde_json::json!({"physics": null, "commit": null, "tree": null, "runs": n})
            } else {
                serde_json::json!({
                    "physics": p.physics, "commit": p.commit, "tree": p.tree, "runs": n
                })
            }
        })
        .collect();
    let json = serde_json::json!({
        "binary_physics": Provenance::current().physics,
        "runs_of_other_physics": other,
        "by_code": list,
    });
    (json, other)
}

/// The `pdstudy` key–value metadata: version, commit, command line and time, plus `what`
/// (which study or suite, its file's hash).
pub fn table_metadata<const N: usize>(
    what: [(&str, serde_json::Value); N],
    command: &str,
) -> Vec<(String, String)> {
    let created = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let mut json = serde_json::json!({
        "schema_version": 1,
        "pdstudy_version": env!("CARGO_PKG_VERSION"),
        "git_commit": env!("PDSTUDY_GIT_COMMIT"),
        "git_tree": env!("PDSTUDY_GIT_STATE"),
        "physics": env!("PDSTUDY_PHYSICS"),
        "command_line": command,
        "created_unix_s": created,
    });
    for (k, v) in what {
        json[k] = v;
    }
    vec![("pdstudy".to_string(), json.to_string())]
}
