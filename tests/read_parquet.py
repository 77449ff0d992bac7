#!/usr/bin/env python3
"""Check that a Parquet file written by pdstudy is readable outside Rust.

Usage: read_parquet.py FILE [METADATA_KEY]   (METADATA_KEY defaults to "pdstudy")

Checks: pyarrow reads it; every string column is Arrow `string` or `large_string` (never
`string_view`); float columns hold no NaN (nulls instead); the metadata key is present in the
Parquet footer and in the Arrow schema's metadata (its value is printed, parsed as JSON when
it is JSON); pandas reads it; polars reads it and its metadata when installed. Exits non-zero
on the first failure.
"""

import json
import sys


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__)
        sys.exit(2)
    path = sys.argv[1]
    key = (sys.argv[2] if len(sys.argv) == 3 else "pdstudy").encode()

    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        table = pq.read_table(path)
    except Exception as e:  # noqa: BLE001 - report any reader failure
        fail(f"pyarrow {pa.__version__} cannot read {path}: {e}")
    print(f"pyarrow {pa.__version__}: {table.num_rows} rows, {table.num_columns} columns")
    for field in table.schema:
        print(f"  {field.name}: {field.type}")
        if str(field.type) == "string_view":
            fail(f"column {field.name} is string_view")
    strings = [f.name for f in table.schema if f.type in (pa.string(), pa.large_string())]
    print(f"string columns (plain UTF-8): {strings}")
    import pyarrow.compute as pc

    for field in table.schema:
        if pa.types.is_floating(field.type):
            col = table.column(field.name)
            nans = pc.sum(pc.is_nan(col)).as_py() or 0
            if nans:
                fail(f"column {field.name} holds {nans} NaN (non-finite must be null)")
            print(f"  {field.name}: {col.null_count} nulls, no NaN")

    meta = pq.read_metadata(path).metadata or {}
    if key not in meta:
        fail(f"metadata key {key.decode()!r} missing; keys: {[k.decode() for k in meta]}")
    value = meta[key].decode()
    try:
        value = json.loads(value)
    except ValueError:
        pass
    print(f"metadata {key.decode()!r}: {value}")
    schema_meta = table.schema.metadata or {}
    if schema_meta.get(key) != meta[key]:
        fail(f"metadata key {key.decode()!r} is not in the Arrow schema's metadata")

    import pandas as pd

    try:
        df = pd.read_parquet(path)
    except Exception as e:  # noqa: BLE001
        fail(f"pandas {pd.__version__} cannot read {path}: {e}")
    print(f"pandas {pd.__version__}: shape {df.shape}, dtypes {dict(df.dtypes.astype(str))}")

    try:
        import polars as pl
    except ImportError:
        print("polars not installed: skipped")
    else:
        try:
            pdf = pl.read_parquet(path)
        except Exception as e:  # noqa: BLE001
            fail(f"polars {pl.__version__} cannot read {path}: {e}")
        print(f"polars {pl.__version__}: shape {pdf.shape}, schema {dict(pdf.schema)}")
        if pl.read_parquet_metadata(path).get(key.decode()) != meta[key].decode():
            fail(f"polars does not read the metadata key {key.decode()!r}")
    print("OK")


if __name__ == "__main__":
    main()
