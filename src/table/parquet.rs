//! Parquet write and read of a [`Table`].
//!
//! Strings are written as plain UTF-8 (`LargeUtf8`, pyarrow's `large_string`), never
//! `Utf8View` (`string_view`, SPEC §4), and the key–value metadata goes into the Parquet
//! footer and into the Arrow schema's own metadata (`schema_key`), where pyarrow and polars
//! look for it. Polars' public writing API (0.55.2) can do neither, so this module converts
//! the frame with [`CompatLevel::oldest`] and drives the lower-level `polars_parquet` file
//! writer itself, one row group at a time:
//!
//! - `ParquetWriter::batched` converts the schema at a fixed `CompatLevel::newest()`
//!   (polars-io 0.55.2 `src/parquet/write/writer.rs:119`), and `BatchedWriter::write_batch`
//!   and `encode_and_compress` encode the arrays at `CompatLevel::newest()`
//!   (`src/parquet/write/batched_writer.rs:54`, `:165`); neither takes a compatibility level.
//! - `ParquetWriteOptions::compat_level` (`src/parquet/write/options.rs:27`) is read only by
//!   the streaming engine's sink (polars-stream 0.55.2
//!   `src/nodes/io_sinks/writers/mod.rs:39`), i.e. `LazyFrame::sink_parquet` behind the
//!   `lazy` and `new_streaming` features: a whole query engine to build, fed by a lazy
//!   frame, not by row groups built on demand as [`write_parquet_rows`] needs.
//! - Polars' writers make the `ARROW:schema` entry with `schema_to_metadata_key`, which
//!   serialises the schema with no metadata (polars-parquet 0.55.2
//!   `src/arrow/write/schema.rs:73`, `:75`; polars' `ArrowSchema` has no schema-level
//!   metadata to pass); `KeyValueMetadata` only adds footer entries beside it
//!   (`BatchedWriter::finish`, `batched_writer.rs:128`). So the metadata would reach the
//!   footer but not the Arrow schema, where `tests/designs_parquet.rs` reads it.
//!
//! The direct dependencies `polars-arrow`, `polars-parquet` and `base64` stay for this.

use std::borrow::Cow;
use std::fs::File;
use std::io::Write;
use std::ops::Range;
use std::path::Path;

use polars::error::PolarsError;
use polars::prelude::{
    ArrowSchema, CompatLevel, DataFrame, DataType, IntoColumn, NamedFrom, ParquetReader, SchemaExt,
    SerReader, Series,
};
use polars_parquet::parquet::error::ParquetError;
use polars_parquet::write::{
    CompressionOptions, DynIter, DynStreamingIterator, FallibleStreamingIterator, FileWriter,
    KeyValue, RowGroupIterColumns, StatisticsOptions, Version, WriteOptions, array_to_columns,
    get_dtype_encoding, schema_to_metadata_key,
};

use base64::Engine as _;
use polars::prelude::PlSmallStr;
use polars_arrow::datatypes::Metadata;
use polars_arrow::io::ipc::write::{default_ipc_fields, schema_to_bytes};

use super::{Column, Table, TableError};

/// Footer key under which Arrow writers keep the Arrow schema; not a user key.
const ARROW_SCHEMA_KEY: &str = "ARROW:schema";

/// Rows per row group of a long table ([`write_parquet_rows`]): a table is encoded one row
/// group at a time, so a table of 10⁶ rows is never whole in memory, in any of its forms.
pub const ROW_GROUP: usize = 1 << 16;

/// Write `table` to `path` as Parquet, with `metadata` as file-level key–value metadata.
///
/// The file is written through the one atomic writer (`crate::common::write_atomic_with`),
/// so a reader sees the old file or the whole new one. Non-finite floats become null.
pub fn write_parquet(
    table: &Table,
    metadata: &[(String, String)],
    path: &Path,
) -> Result<(), TableError> {
    write_groups(
        &mut std::iter::once(Ok(Cow::Borrowed(table))),
        metadata,
        path,
    )
}

/// Write a table of `rows` rows to `path` as [`write_parquet`] does, built and encoded
/// [`ROW_GROUP`] rows at a time: `build(range)` gives the rows `range` (the same columns
/// every time). A table of at most [`ROW_GROUP`] rows is one row group, the file
/// [`write_parquet`] writes of the whole table, byte for byte.
pub fn write_parquet_rows(
    rows: usize,
    build: &dyn Fn(Range<usize>) -> Result<Table, TableError>,
    metadata: &[(String, String)],
    path: &Path,
) -> Result<(), TableError> {
    let starts = (0..rows.max(1)).step_by(ROW_GROUP);
    write_groups(
        &mut starts.map(|s| build(s..(s + ROW_GROUP).min(rows)).map(Cow::Owned)),
        metadata,
        path,
    )
}

/// Writes the tables of `groups` (at least one; the first sets the columns) as the row
/// groups of one file.
fn write_groups<'t>(
    groups: &mut dyn Iterator<Item = Result<Cow<'t, Table>, TableError>>,
    metadata: &[(String, String)],
    path: &Path,
) -> Result<(), TableError> {
    let invalid = |e| TableError::InvalidTable {
        path: path.to_path_buf(),
        source: Box::new(e),
    };
    let parquet_err = |source: PolarsError| TableError::Parquet {
        path: path.to_path_buf(),
        source,
    };
    let Some(first) = groups.next() else {
        return Err(invalid(TableError::OtherColumns { rows: 0 }));
    };
    let first = first?;
    first.validate().map_err(invalid)?;
    for (i, (key, _)) in metadata.iter().enumerate() {
        if key.is_empty() || key == ARROW_SCHEMA_KEY || metadata[..i].iter().any(|(k, _)| k == key)
        {
            return Err(TableError::BadMetadataKey {
                path: path.to_path_buf(),
                key: key.clone(),
            });
        }
    }
    let first_df = to_dataframe(&first).map_err(parquet_err)?;
    let schema: ArrowSchema = first_df.schema().to_arrow(CompatLevel::oldest());
    let names: Vec<String> = first.columns.iter().map(|(n, _)| n.clone()).collect();
    let dtypes = first_df.dtypes();
    let options = WriteOptions {
        statistics: StatisticsOptions::default(),
        version: Version::V1,
        compression: CompressionOptions::Snappy,
        data_page_size: None,
    };
    crate::common::write_atomic_with(path, |out| {
        let mut writer = FileWriter::try_new(out, schema, options).map_err(parquet_err)?;
        let mut next = Some((first_df, first.rows()));
        drop(first);
        while let Some((df, rows)) = next.take() {
            if rows > 0 {
                let row_group = row_group(&df, &writer, options).map_err(parquet_err)?;
                writer.write(rows as u64, row_group).map_err(parquet_err)?;
            }
            drop(df);
            if let Some(t) = groups.next() {
                let t = t?;
                t.validate().map_err(invalid)?;
                let df = to_dataframe(&t).map_err(parquet_err)?;
                if df.dtypes() != dtypes || !t.columns.iter().map(|(n, _)| n).eq(&names) {
                    return Err(invalid(TableError::OtherColumns { rows: t.rows() }));
                }
                next = Some((df, t.rows()));
            }
        }
        let mut kv = vec![schema_key(writer.schema(), metadata)];
        kv.extend(metadata.iter().map(|(key, value)| KeyValue {
            key: key.clone(),
            value: Some(value.clone()),
        }));
        writer.end(Some(kv)).map_err(parquet_err)?;
        Ok(())
    })
}

/// Read a Parquet file written by [`write_parquet`] (or any file whose columns are Float64,
/// Int64, Boolean or UTF-8 strings). Returns the table and the file's key–value metadata,
/// without the `ARROW:schema` entry and without keys that have no value. Non-finite floats
/// read as null.
pub fn read_parquet(path: &Path) -> Result<(Table, Vec<(String, String)>), TableError> {
    let file = File::open(path).map_err(|source| TableError::Io {
        action: "open",
        path: path.to_path_buf(),
        source,
    })?;
    let parquet_err = |source: PolarsError| TableError::Parquet {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = ParquetReader::new(file).set_rechunk(true);
    let metadata = reader
        .get_metadata()
        .map_err(parquet_err)?
        .key_value_metadata()
        .iter()
        .flatten()
        .filter(|kv| kv.key != ARROW_SCHEMA_KEY)
        .filter_map(|kv| Some((kv.key.clone(), kv.value.clone()?)))
        .collect();
    let df = reader.finish().map_err(parquet_err)?;
    let mut table = Table::new();
    for col in df.columns() {
        let name = col.name().to_string();
        let s = col.as_materialized_series();
        let column = match s.dtype() {
            DataType::Float64 => {
                Column::F64(s.f64().map_err(parquet_err)?.iter().map(finite).collect())
            }
            DataType::Int64 => Column::I64(s.i64().map_err(parquet_err)?.iter().collect()),
            DataType::Boolean => Column::Bool(s.bool().map_err(parquet_err)?.iter().collect()),
            DataType::String => Column::Str(
                s.str()
                    .map_err(parquet_err)?
                    .iter()
                    .map(|v| v.map(str::to_string))
                    .collect(),
            ),
            other => {
                return Err(TableError::UnsupportedType {
                    path: path.to_path_buf(),
                    column: name,
                    dtype: other.to_string(),
                });
            }
        };
        table
            .push(&name, column)
            .map_err(|e| TableError::InvalidTable {
                path: path.to_path_buf(),
                source: Box::new(e),
            })?;
    }
    Ok((table, metadata))
}

fn finite(v: Option<f64>) -> Option<f64> {
    v.filter(|x| x.is_finite())
}

/// The `ARROW:schema` footer entry with the file's key–value metadata also in the Arrow
/// schema's own metadata: pyarrow's `read_table(f).schema.metadata` and polars read it from
/// there, not from the Parquet key–value list. The encoding is `schema_to_metadata_key`'s
/// (polars-parquet 0.55: the IPC schema message, length-prefixed, base64), which passes no
/// metadata; our tables are flat, so its conversion of nested fields is not needed.
fn schema_key(schema: &ArrowSchema, metadata: &[(String, String)]) -> KeyValue {
    if metadata.is_empty() {
        return schema_to_metadata_key(schema);
    }
    let md: Metadata = metadata
        .iter()
        .map(|(k, v)| (PlSmallStr::from(k.as_str()), PlSmallStr::from(v.as_str())))
        .collect();
    let bytes = schema_to_bytes(schema, &default_ipc_fields(schema.iter_values()), Some(&md));
    let mut prefixed = Vec::with_capacity(bytes.len() + 8);
    prefixed.extend_from_slice(&[255u8, 255, 255, 255]);
    prefixed.extend_from_slice(&(bytes.len() as u32).to_le_bytes());
    prefixed.extend_from_slice(&bytes);
    KeyValue {
        key: ARROW_SCHEMA_KEY.to_string(),
        value: Some(base64::engine::general_purpose::STANDARD.encode(&prefixed)),
    }
}

/// One polars column per table column; non-finite floats become null.
fn to_dataframe(table: &Table) -> Result<DataFrame, PolarsError> {
    let columns = table
        .columns
        .iter()
        .map(|(name, col)| {
            let name = name.as_str().into();
            let series = match col {
                Column::F64(v) => {
                    Series::new(name, v.iter().map(|x| finite(*x)).collect::<Vec<_>>())
                }
                Column::I64(v) => Series::new(name, v.as_slice()),
                Column::Bool(v) => Series::new(name, v.as_slice()),
                Column::Str(v) => Series::new(name, v.as_slice()),
            };
            series.into_column()
        })
        .collect();
    DataFrame::new(table.rows(), columns)
}

/// Encode and compress the frame (one chunk per column) as one row group, with the arrays
/// converted at the oldest compatibility level to match the writer's schema.
fn row_group<W: Write>(
    df: &DataFrame,
    writer: &FileWriter<W>,
    options: WriteOptions,
) -> Result<RowGroupIterColumns<'static, PolarsError>, PolarsError> {
    let arrays = df.rechunk_to_arrow(CompatLevel::oldest());
    let fields = writer.parquet_schema().fields();
    let mut columns = Vec::new();
    for ((array, field), arrow_field) in
        arrays.iter().zip(fields).zip(writer.schema().iter_values())
    {
        let encoding = get_dtype_encoding(&arrow_field.dtype);
        for pages in array_to_columns(array, field.clone(), options, &encoding)? {
            let pages = pages.map(|page| {
                page.map_err(|e| ParquetError::FeatureNotSupported(format!("polars: {e}")))
            });
            let compressed =
                polars_parquet::write::Compressor::new(pages, options.compression, vec![])
                    .map_err(PolarsError::from);
            columns.push(Ok(DynStreamingIterator::new(compressed)));
        }
    }
    Ok(DynIter::new(columns.into_iter()))
}
