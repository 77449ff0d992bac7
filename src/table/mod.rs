//! Typed in-memory tables and their Parquet files (`runs.parquet`, `summary.parquet`,
//! `comparisons.parquet`, SPEC §4).
//!
//! A [`Table`] is a list of named, equally long, typed columns with nulls. Non-finite floats
//! (NaN, ±inf) are stored as null: no NaN reaches any table. [`write_parquet`] writes a table
//! atomically with file-level key–value metadata ([`write_parquet_rows`]: a long table one
//! row group at a time); strings are written as plain UTF-8
//! (`LargeUtf8`), never as Arrow `string_view`, so that old readers (pyarrow < 15, Spark) accept
//! the files. No function of this module panics on bad input.

mod parquet;

use std::path::PathBuf;

pub use parquet::{ROW_GROUP, read_parquet, write_parquet, write_parquet_rows};

/// One typed column; `None` is null.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Float64; non-finite values are written as null.
    F64(Vec<Option<f64>>),
    /// Int64.
    I64(Vec<Option<i64>>),
    /// Boolean.
    Bool(Vec<Option<bool>>),
    /// UTF-8 string.
    Str(Vec<Option<String>>),
}

impl Column {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::I64(v) => v.len(),
            Column::Bool(v) => v.len(),
            Column::Str(v) => v.len(),
        }
    }

    /// True when the column has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Name of the column's type: `f64`, `i64`, `bool` or `str`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Column::F64(_) => "f64",
            Column::I64(_) => "i64",
            Column::Bool(_) => "bool",
            Column::Str(_) => "str",
        }
    }
}

/// Named columns of equal length, in order. Use [`Table::push`], which checks names and
/// lengths; [`write_parquet`] checks again (the field is public).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// (name, column), in order.
    pub columns: Vec<(String, Column)>,
}

impl Table {
    /// An empty table (no columns, no rows).
    pub fn new() -> Self {
        Table::default()
    }

    /// Append a column. Errors on an empty or repeated name, or a length other than the
    /// table's (the first column sets it).
    pub fn push(&mut self, name: &str, col: Column) -> Result<(), TableError> {
        if name.is_empty() {
            return Err(TableError::EmptyName);
        }
        if self.column(name).is_some() {
            return Err(TableError::DuplicateName(name.to_string()));
        }
        if let Some((_, first)) = self.columns.first()
            && first.len() != col.len()
        {
            return Err(TableError::Ragged {
                name: name.to_string(),
                len: col.len(),
                rows: first.len(),
            });
        }
        self.columns.push((name.to_string(), col));
        Ok(())
    }

    /// Number of rows (0 for a table without columns).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    /// The column of that name.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    /// Check what [`Table::push`] checks, for a table built through the public field.
    pub fn validate(&self) -> Result<(), TableError> {
        let rows = self.rows();
        for (i, (name, col)) in self.columns.iter().enumerate() {
            if name.is_empty() {
                return Err(TableError::EmptyName);
            }
            if self.columns[..i].iter().any(|(n, _)| n == name) {
                return Err(TableError::DuplicateName(name.clone()));
            }
            if col.len() != rows {
                return Err(TableError::Ragged {
                    name: name.clone(),
                    len: col.len(),
                    rows,
                });
            }
        }
        Ok(())
    }
}

/// Errors of the table module. Every error about a file names its path.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A column name is empty.
    #[error("empty column name")]
    EmptyName,
    /// Two columns share a name.
    #[error("duplicate column name {0:?}")]
    DuplicateName(String),
    /// A column's length differs from the table's.
    #[error("column {name:?} has {len} rows but the table has {rows}")]
    Ragged {
        /// The column.
        name: String,
        /// Its length.
        len: usize,
        /// The table's rows.
        rows: usize,
    },
    /// A row group of [`write_parquet_rows`] has other columns than the first (or there is
    /// no first).
    #[error("a row group of {rows} rows has other columns than the first")]
    OtherColumns {
        /// Its rows.
        rows: usize,
    },
    /// The table given to [`write_parquet`] is invalid (nothing was written).
    #[error("cannot write {path:?}: {source}")]
    InvalidTable {
        /// The file it was meant for.
        path: PathBuf,
        /// What is wrong with the table.
        source: Box<TableError>,
    },
    /// A metadata key is empty, repeated, or reserved (`ARROW:schema`).
    #[error("cannot write {path:?}: metadata key {key:?} is empty, repeated or reserved")]
    BadMetadataKey {
        /// The file it was meant for.
        path: PathBuf,
        /// The key.
        key: String,
    },
    /// A file-system operation failed.
    #[error("cannot {action} {path:?}: {source}")]
    Io {
        /// What was being done.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// Encoding or decoding Parquet failed.
    #[error("Parquet error in {path:?}: {source}")]
    Parquet {
        /// The file.
        path: PathBuf,
        /// Polars' error.
        source: polars::error::PolarsError,
    },
    /// The file holds a column of a type other than f64, i64, bool or str.
    #[error("cannot read {path:?}: column {column:?} has unsupported type {dtype}")]
    UnsupportedType {
        /// The file.
        path: PathBuf,
        /// The column.
        column: String,
        /// Its type.
        dtype: String,
    },
}

impl From<crate::common::IoError> for TableError {
    fn from(e: crate::common::IoError) -> Self {
        TableError::Io {
            action: e.action,
            path: e.path,
            source: e.source,
        }
    }
}
