//! Parquet tables: round trips, metadata, zero rows, bad input, unwritable paths, the Arrow
//! string type stored in the file (plain UTF-8, never `string_view`), long tables written one
//! row group at a time, and the files read by pyarrow, pandas and polars
//! (`tests/read_parquet.py`, where a Python with them is found).

use std::fs;
use std::path::{Path, PathBuf};

use base64::Engine;
use pdstudy::table::{
    Column, ROW_GROUP, Table, TableError, read_parquet, write_parquet, write_parquet_rows,
};

/// A fresh folder for one test under the system temp folder.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pdstudy-table-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("create scratch folder");
    dir
}

fn sample_table() -> Table {
    let mut t = Table::new();
    t.push(
        "x",
        Column::F64(vec![
            Some(1.5),
            None,
            Some(f64::NAN),
            Some(f64::INFINITY),
            Some(f64::NEG_INFINITY),
            Some(-0.25),
        ]),
    )
    .unwrap();
    t.push(
        "n",
        Column::I64(vec![
            Some(i64::MIN),
            Some(0),
            None,
            Some(i64::MAX),
            Some(-7),
            None,
        ]),
    )
    .unwrap();
    t.push(
        "branched",
        Column::Bool(vec![
            Some(true),
            Some(false),
            None,
            Some(true),
            None,
            Some(false),
        ]),
    )
    .unwrap();
    t.push(
        "status",
        Column::Str(vec![
            Some("ok".to_string()),
            None,
            Some(String::new()),
            Some("failed: ΔE < 0 — «unicode»".to_string()),
            Some("a,b\n\"c\"".to_string()),
            None,
        ]),
    )
    .unwrap();
    t
}

fn sample_metadata() -> Vec<(String, String)> {
    vec![
        (
            "pdstudy".to_string(),
            r#"{"version":"0.1.0","study_hash":"abc123","command":"pdstudy run studies/x.toml"}"#
                .to_string(),
        ),
        ("note".to_string(), String::new()),
    ]
}

/// The Arrow type names stored in the file's `ARROW:schema` footer entry, read without
/// polars' conversion to its own types (which would turn every string type into Utf8View).
fn stored_arrow_types(path: &Path) -> Vec<(String, String)> {
    let mut file = fs::File::open(path).unwrap();
    let meta = polars_parquet::read::read_metadata(&mut file).unwrap();
    let encoded = meta
        .key_value_metadata()
        .iter()
        .flatten()
        .find(|kv| kv.key == "ARROW:schema")
        .and_then(|kv| kv.value.clone())
        .expect("ARROW:schema present");
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(encoded)
        .unwrap();
    let slice = if bytes[0..4] == [255u8; 4] {
        &bytes[8..]
    } else {
        &bytes[..]
    };
    let (schema, ..) = polars_arrow::io::ipc::read::deserialize_schema(slice).unwrap();
    schema
        .iter_values()
        .map(|f| (f.name.to_string(), format!("{:?}", f.dtype)))
        .collect()
}

#[test]
fn round_trip_every_type_with_nulls_and_nan_as_null() {
    let dir = scratch("roundtrip");
    let path = dir.join("runs.parquet");
    let table = sample_table();
    write_parquet(&table, &sample_metadata(), &path).unwrap();
    assert!(
        !dir.join("runs.parquet.tmp").exists(),
        "temporary file left"
    );

    let (back, _) = read_parquet(&path).unwrap();
    assert_eq!(back.rows(), 6);
    let names: Vec<&str> = back.columns.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["x", "n", "branched", "status"]);
    assert_eq!(
        back.column("x"),
        Some(&Column::F64(vec![
            Some(1.5),
            None,
            None,
            None,
            None,
            Some(-0.25)
        ]))
    );
    assert_eq!(back.column("n"), table.column("n"));
    assert_eq!(back.column("branched"), table.column("branched"));
    assert_eq!(back.column("status"), table.column("status"));
}

#[test]
fn metadata_round_trip() {
    let dir = scratch("metadata");
    let path = dir.join("summary.parquet");
    write_parquet(&sample_table(), &sample_metadata(), &path).unwrap();
    let (_, meta) = read_parquet(&path).unwrap();
    assert_eq!(meta, sample_metadata(), "ARROW:schema must not be returned");
}

#[test]
fn strings_are_plain_utf8_not_string_view() {
    let dir = scratch("strtype");
    let path = dir.join("t.parquet");
    write_parquet(&sample_table(), &[], &path).unwrap();
    let types = stored_arrow_types(&path);
    let expected = [
        ("x", "Float64"),
        ("n", "Int64"),
        ("branched", "Boolean"),
        ("status", "LargeUtf8"),
    ];
    let expected: Vec<(String, String)> = expected
        .iter()
        .map(|(n, t)| (n.to_string(), t.to_string()))
        .collect();
    assert_eq!(types, expected);
}

#[test]
fn zero_rows_keep_the_schema() {
    let dir = scratch("zero");
    let path = dir.join("comparisons.parquet");
    let mut t = Table::new();
    t.push("a", Column::F64(vec![])).unwrap();
    t.push("b", Column::I64(vec![])).unwrap();
    t.push("c", Column::Bool(vec![])).unwrap();
    t.push("d", Column::Str(vec![])).unwrap();
    write_parquet(&t, &sample_metadata(), &path).unwrap();
    let (back, meta) = read_parquet(&path).unwrap();
    assert_eq!(back, t);
    assert_eq!(back.rows(), 0);
    assert_eq!(meta, sample_metadata());
    assert_eq!(stored_arrow_types(&path)[3].1, "LargeUtf8");

    // No columns at all is valid too.
    let empty = dir.join("empty.parquet");
    write_parquet(&Table::new(), &sample_metadata(), &empty).unwrap();
    let (back, meta) = read_parquet(&empty).unwrap();
    assert_eq!(back, Table::new());
    assert_eq!(meta, sample_metadata());
}

#[test]
fn overwrite_replaces_the_whole_file() {
    let dir = scratch("overwrite");
    let path = dir.join("t.parquet");
    write_parquet(&sample_table(), &[], &path).unwrap();
    let mut small = Table::new();
    small.push("k", Column::I64(vec![Some(1)])).unwrap();
    write_parquet(&small, &[("v".into(), "2".into())], &path).unwrap();
    let (back, meta) = read_parquet(&path).unwrap();
    assert_eq!(back, small);
    assert_eq!(meta, vec![("v".to_string(), "2".to_string())]);
}

#[test]
fn bad_tables_are_errors() {
    let mut t = Table::new();
    t.push("a", Column::I64(vec![Some(1), Some(2)])).unwrap();
    assert!(matches!(
        t.push("b", Column::F64(vec![Some(1.0)])),
        Err(TableError::Ragged {
            len: 1,
            rows: 2,
            ..
        })
    ));
    assert!(matches!(
        t.push("a", Column::Bool(vec![None, None])),
        Err(TableError::DuplicateName(n)) if n == "a"
    ));
    assert!(matches!(
        t.push("", Column::Bool(vec![None, None])),
        Err(TableError::EmptyName)
    ));
    assert_eq!(t.columns.len(), 1, "a rejected column is not added");

    // Built through the public field: write_parquet checks too, and writes nothing.
    let dir = scratch("bad");
    let path = dir.join("bad.parquet");
    let ragged = Table {
        columns: vec![
            ("a".into(), Column::I64(vec![Some(1)])),
            ("b".into(), Column::Str(vec![])),
        ],
    };
    let err = write_parquet(&ragged, &[], &path).unwrap_err();
    assert!(matches!(err, TableError::InvalidTable { .. }), "{err}");
    assert!(err.to_string().contains("bad.parquet"), "{err}");
    let dup = Table {
        columns: vec![
            ("a".into(), Column::I64(vec![])),
            ("a".into(), Column::I64(vec![])),
        ],
    };
    assert!(write_parquet(&dup, &[], &path).is_err());
    let bad_key = [("ARROW:schema".to_string(), "x".to_string())];
    assert!(matches!(
        write_parquet(&t, &bad_key, &path),
        Err(TableError::BadMetadataKey { .. })
    ));
    assert!(!path.exists());
    assert!(!dir.join("bad.parquet.tmp").exists());
}

#[test]
fn unwritable_folder_is_an_error_naming_the_path() {
    let dir = scratch("unwritable");
    // A folder that does not exist, and a "folder" that is a regular file (fails even as root).
    let missing = dir.join("no-such-folder").join("runs.parquet");
    let file = dir.join("plain-file");
    fs::write(&file, b"x").unwrap();
    let under_file = file.join("runs.parquet");
    for path in [missing, under_file] {
        let err = write_parquet(&sample_table(), &[], &path).unwrap_err();
        assert!(matches!(err, TableError::Io { .. }), "{err}");
        let msg = err.to_string();
        assert!(msg.contains(&*path.to_string_lossy()), "{msg}");
    }
}

#[test]
fn unreadable_files_are_errors_naming_the_path() {
    let dir = scratch("unreadable");
    let missing = dir.join("missing.parquet");
    let err = read_parquet(&missing).unwrap_err();
    assert!(err.to_string().contains("missing.parquet"), "{err}");

    let garbage = dir.join("garbage.parquet");
    fs::write(&garbage, b"PAR1 this is not a parquet file PAR1").unwrap();
    let err = read_parquet(&garbage).unwrap_err();
    assert!(err.to_string().contains("garbage.parquet"), "{err}");

    let good = dir.join("good.parquet");
    write_parquet(&sample_table(), &[], &good).unwrap();
    let bytes = fs::read(&good).unwrap();
    let truncated = dir.join("truncated.parquet");
    fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let err = read_parquet(&truncated).unwrap_err();
    assert!(err.to_string().contains("truncated.parquet"), "{err}");
}

/// Writes a sample file for readers outside Rust (`tests/read_parquet.py`), at
/// `$PDSTUDY_PARQUET_SAMPLE` when set, else in the temp folder.
#[test]
fn sample_file_for_external_readers() {
    let path = match std::env::var_os("PDSTUDY_PARQUET_SAMPLE") {
        Some(p) => PathBuf::from(p),
        None => scratch("sample").join("sample.parquet"),
    };
    write_parquet(&sample_table(), &sample_metadata(), &path).unwrap();
    assert!(read_parquet(&path).is_ok());
}

/// Rows `range` of a long table: every column type, nulls and non-finite floats included.
fn long_rows(range: std::ops::Range<usize>) -> Table {
    let mut t = Table::new();
    let f = |i: usize| match i % 7 {
        0 => None,
        1 => Some(f64::NAN),
        _ => Some(i as f64 * 0.5 - 3.0),
    };
    t.push(
        "i",
        Column::I64(range.clone().map(|i| Some(i as i64)).collect()),
    )
    .unwrap();
    t.push("x", Column::F64(range.clone().map(f).collect()))
        .unwrap();
    t.push(
        "b",
        Column::Bool(
            range
                .clone()
                .map(|i| (i % 5 != 0).then_some(i % 2 == 0))
                .collect(),
        ),
    )
    .unwrap();
    t.push(
        "s",
        Column::Str(
            range
                .map(|i| (i % 3 != 0).then(|| format!("run-{i}")))
                .collect(),
        ),
    )
    .unwrap();
    t
}

#[test]
fn a_long_table_is_written_one_row_group_at_a_time() {
    let dir = scratch("rows");
    let path = dir.join("runs.parquet");
    let rows = 2 * ROW_GROUP + 5;
    let build = |r: std::ops::Range<usize>| Ok(long_rows(r));
    write_parquet_rows(rows, &build, &sample_metadata(), &path).unwrap();
    let mut file = fs::File::open(&path).unwrap();
    let meta = polars_parquet::read::read_metadata(&mut file).unwrap();
    let groups: Vec<usize> = meta.row_groups.iter().map(|g| g.num_rows()).collect();
    assert_eq!(groups, [ROW_GROUP, ROW_GROUP, 5]);
    let (back, kv) = read_parquet(&path).unwrap();
    assert_eq!(kv, sample_metadata());
    // The whole table as one, non-finite floats as null.
    let mut whole = long_rows(0..rows);
    if let Some((_, Column::F64(v))) = whole.columns.iter_mut().find(|(n, _)| n == "x") {
        v.iter_mut().for_each(|x| *x = x.filter(|x| x.is_finite()));
    }
    assert_eq!(back, whole);
    assert_eq!(
        stored_arrow_types(&path)[3],
        ("s".into(), "LargeUtf8".into())
    );

    // A table of at most one row group is the file write_parquet writes, byte for byte.
    let small = dir.join("small.parquet");
    write_parquet_rows(10, &build, &sample_metadata(), &small).unwrap();
    let one = dir.join("one.parquet");
    write_parquet(&long_rows(0..10), &sample_metadata(), &one).unwrap();
    assert_eq!(fs::read(&small).unwrap(), fs::read(&one).unwrap());

    // A row group with other columns than the first is refused, and nothing is left.
    let bad = dir.join("bad.parquet");
    let other = |r: std::ops::Range<usize>| {
        let mut t = long_rows(r.clone());
        if r.start > 0 {
            t.columns.pop();
        }
        Ok(t)
    };
    let err = write_parquet_rows(ROW_GROUP + 1, &other, &[], &bad).unwrap_err();
    assert!(matches!(err, TableError::InvalidTable { .. }), "{err}");
    assert!(!bad.exists());
}

/// `tests/read_parquet.py` on a small and a long table: pyarrow reads every string column as
/// `string` or `large_string`, no float as NaN, the metadata in the footer, the Arrow schema
/// and polars' reader, and pandas and polars read the file. Skipped (with a note) where
/// `$PDSTUDY_PYTHON` (else `python3`) has no pyarrow, pandas and polars.
#[test]
fn pyarrow_pandas_and_polars_read_the_files() {
    let python = std::env::var("PDSTUDY_PYTHON").unwrap_or_else(|_| "python3".into());
    let probe = std::process::Command::new(&python)
        .args(["-c", "import pyarrow, pandas, polars"])
        .output();
    if !probe.is_ok_and(|o| o.status.success()) {
        eprintln!(
            "skipped: {python} has no pyarrow, pandas and polars (set PDSTUDY_PYTHON to a venv's python)"
        );
        return;
    }
    let dir = scratch("external");
    let small = dir.join("small.parquet");
    write_parquet(&sample_table(), &sample_metadata(), &small).unwrap();
    let long = dir.join("long.parquet");
    let build = |r: std::ops::Range<usize>| Ok(long_rows(r));
    write_parquet_rows(ROW_GROUP + 3, &build, &sample_metadata(), &long).unwrap();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/read_parquet.py");
    for (path, rows) in [(&small, 6), (&long, ROW_GROUP + 3)] {
        let out = std::process::Command::new(&python)
            .args([script, path.to_str().unwrap()])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{text}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(text.contains(&format!("{rows} rows, 4 columns")), "{text}");
        assert!(text.contains("string columns (plain UTF-8): ['"), "{text}");
        assert!(text.ends_with("OK\n"), "{text}");
    }
}
