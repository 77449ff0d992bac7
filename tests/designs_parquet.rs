//! The `pdstudy` metadata in the Arrow schema of every table (issue 17 item 5): pyarrow's
//! `read_table(f).schema.metadata` and polars read it there, not from the Parquet key–value
//! list. Checked by decoding the footer's `ARROW:schema` in Rust, and with pyarrow and
//! polars where a Python with them is found (`$PDSTUDY_PYTHON`, else `python3`; e.g. a venv
//! with `pip install pyarrow polars`).

use base64::Engine as _;
use pdstudy::table::{Column, Table, write_parquet};
use polars::prelude::ParquetReader;
use polars::prelude::SerReader;
use std::path::PathBuf;

fn sample() -> (PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("pdstudy-designs-parquet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("t.parquet");
    let mut t = Table::new();
    t.push("x", Column::F64(vec![Some(1.0), None])).unwrap();
    t.push("s", Column::Str(vec![Some("a".into()), None]))
        .unwrap();
    let json = r#"{"schema_version":1,"study":"t"}"#.to_string();
    write_parquet(&t, &[("pdstudy".into(), json.clone())], &path).unwrap();
    (path, json)
}

#[test]
fn the_arrow_schema_carries_the_metadata() {
    let (path, json) = sample();
    let mut r = ParquetReader::new(std::fs::File::open(&path).unwrap());
    let md = r.get_metadata().unwrap();
    let kv = md.key_value_metadata().as_ref().unwrap();
    // The Parquet key–value list has it, as before.
    assert!(
        kv.iter()
            .any(|k| k.key == "pdstudy" && k.value.as_deref() == Some(json.as_str()))
    );
    // And the Arrow schema: base64 of the IPC schema message after an 8-byte prefix.
    let arrow = kv.iter().find(|k| k.key == "ARROW:schema").unwrap();
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(arrow.value.as_ref().unwrap())
        .unwrap();
    let (schema, _, custom) = polars_arrow::io::ipc::read::deserialize_schema(&bytes[8..]).unwrap();
    assert_eq!(schema.len(), 2);
    let custom = custom.expect("schema metadata");
    assert_eq!(
        custom.get("pdstudy").map(|v| v.as_str()),
        Some(json.as_str())
    );
    // Strings stay plain UTF-8 (large_string), never string_view.
    let s = schema.get("s").unwrap();
    assert_eq!(format!("{:?}", s.dtype), "LargeUtf8");
}

#[test]
fn pyarrow_and_polars_read_the_schema_metadata() {
    let (path, json) = sample();
    let python = std::env::var("PDSTUDY_PYTHON").unwrap_or_else(|_| "python3".into());
    let probe = std::process::Command::new(&python)
        .args(["-c", "import pyarrow, polars"])
        .output();
    if !probe.is_ok_and(|o| o.status.success()) {
        eprintln!(
            "skipped: {python} has no pyarrow and polars (set PDSTUDY_PYTHON to a venv's python)"
        );
        return;
    }
    let script = r#"
import sys, pyarrow.parquet as pq, polars as pl
f = sys.argv[1]
print(pq.read_table(f).schema.metadata[b"pdstudy"].decode())
print(pq.read_schema(f).metadata[b"pdstudy"].decode())
print(pl.read_parquet_metadata(f)["pdstudy"])
"#;
    let out = std::process::Command::new(&python)
        .args(["-c", script, path.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines, vec![json.as_str(); 3]);
}
