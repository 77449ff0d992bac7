//! Parquet write and read of a [`Table`].
//!
//! Polars' own `ParquetWriter` (0.55) always converts to the newest Arrow compatibility level,
//! which stores strings as `Utf8View` (`string_view`) in the file's `ARROW:schema`. So the
//! writer here converts the frame with [`CompatLevel::oldest`] (strings become `LargeUtf8`)
//! and drives the lower-level `polars_parquet` file writer itself. The key–value metadata goes
//! into the Parquet footer and into the Arrow schema's metadata (`schema_key`), where pyarrow
//! and polars look for it.

use std::fs::File;
use std::io::Write;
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

/// Write `table` to `path` as Parquet, with `metadata` as file-level key–value metadata.
///
/// The file is encoded in memory and written through the one atomic writer
/// (`crate::common::write_atomic`), so a reader sees the old file or the whole new one.
/// Non-finite floats become null.
pub fn write_parquet(
    table: &Table,
    metadata: &[(String, String)],
    path: &Path,
) -> Result<(), TableError> {
    table.validate().map_err(|e| TableError::InvalidTable {
        path: path.to_path_buf(),
        source: Box::new(e),
    })?;
    for (i, (key, _)) in metadata.iter().enumerate() {
        if key.is_empty() || key == ARROW_SCHEMA_KEY || metadata[..i].iter().any(|(k, _)| k == key)
        {
            return Err(TableError::BadMetadataKey {
                path: path.to_path_buf(),
                key: key.clone(),
            });
        }
    }
    let bytes = encode(table, metadata, path)?;
    crate::common::write_atomic(path, &bytes).map_err(|e| TableError::Io {
        action: e.action,
        path: e.path,
        source: e.source,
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

/// Encodes the whole table as a Parquet file in memory (the tables are small: a million runs
/// make a few hundred MB at most); errors name `path`, the file it is meant for.
fn encode(
    table: &Table,
    metadata: &[(String, String)],
    path: &Path,
) -> Result<Vec<u8>, TableError> {
    let parquet_err = |source: PolarsError| TableError::Parquet {
        path: path.to_path_buf(),
        source,
    };
    let df = to_dataframe(table).map_err(parquet_err)?;
    let schema: ArrowSchema = df.schema().to_arrow(CompatLevel::oldest());
    let options = WriteOptions {
        statistics: StatisticsOptions::default(),
        version: Version::V1,
        compression: CompressionOptions::Snappy,
        data_page_size: None,
    };
    let mut writer = FileWriter::try_new(Vec::new(), schema, options).map_err(parquet_err)?;
    if table.rows() > 0 {
        let row_group = row_group(&df, &writer, options).map_err(parquet_err)?;
        writer
            .write(table.rows() as u64, row_group)
            .map_err(parquet_err)?;
    }
    let mut kv = vec![schema_key(writer.schema(), metadata)];
    kv.extend(metadata.iter().map(|(key, value)| KeyValue {
        key: key.clone(),
        value: Some(value.clone()),
    }));
    writer.end(Some(kv)).map_err(parquet_err)?;
    Ok(writer.into_inner())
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
