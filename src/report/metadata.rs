//! The `pdstudy` key–value metadata every table carries (SPEC §4, issue 5).

use crate::study::StudyFile;

/// The `pdstudy` metadata of every table (SPEC §4, issue 5).
pub fn metadata(study: &StudyFile, command: &str, shard: Option<&str>) -> Vec<(String, String)> {
    table_metadata(
        [
            ("study", study.name.as_str().into()),
            ("study_file_sha256", study.file_hash.as_str().into()),
            ("shard", shard.into()),
        ],
        command,
    )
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
        "command_line": command,
        "created_unix_s": created,
    });
    for (k, v) in what {
        json[k] = v;
    }
    vec![("pdstudy".to_string(), json.to_string())]
}
