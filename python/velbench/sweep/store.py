# SPDX-License-Identifier: Apache-2.0
"""The sweep's output: a Parquet dataset directory of part files, one row per point.

Rows are buffered and written as a new part file every `flush_rows` rows or `flush_s` seconds;
each part is written to a hidden temporary file and renamed into place, so a reader (or a rerun
after a crash or a kill) sees only complete files, and a killed sweep loses at most the rows of
the part it had not yet written. Any Parquet reader reads the directory as one table
(pyarrow.parquet.read_table(DIR), pandas.read_parquet(DIR)).
"""
import os
import time
import uuid

import pyarrow as pa
import pyarrow.parquet as pq


def part_files(directory):
    if not os.path.isdir(directory):
        return []
    return sorted(
        os.path.join(directory, name)
        for name in os.listdir(directory)
        if name.startswith("part-") and name.endswith(".parquet")
    )


def read_results(directory):
    """The whole dataset as one pyarrow.Table (columns missing from a part read as null)."""
    tables = [pq.read_table(path) for path in part_files(directory)]
    if not tables:
        return pa.table({})
    return pa.concat_tables(tables, promote_options="permissive")


def written_hashes(directory):
    """The point hashes already in the output (a rerun skips them)."""
    hashes = set()
    for path in part_files(directory):
        hashes.update(pq.read_table(path, columns=["hash"]).column("hash").to_pylist())
    return hashes


TEXT_COLUMNS = {"error", "status", "hash", "study", "scenario", "config", "controller", "cycle"}


def _typed(table):
    """A column with no value in this part (null type) gets the type it has where it has values:
    text for the error, float64 for a metric such as trip_time_s; so every part has one schema
    and any Parquet reader reads the directory (pyarrow.parquet.read_table(DIR))."""
    for i, field in enumerate(table.schema):
        if pa.types.is_null(field.type):
            kind = pa.string() if field.name in TEXT_COLUMNS else pa.float64()
            table = table.set_column(i, pa.field(field.name, kind), table.column(i).cast(kind))
    return table


class ResultStore:
    """Appends rows to the dataset directory `directory` in atomically written part files."""

    def __init__(self, directory, flush_rows=100, flush_s=5.0):
        if os.path.exists(directory) and not os.path.isdir(directory):
            raise ValueError(f"{directory} exists and is not a Parquet dataset directory")
        os.makedirs(directory, exist_ok=True)
        self.directory = directory
        self.flush_rows = flush_rows
        self.flush_s = flush_s
        self.rows = []
        self.written = 0
        self.last_flush = time.monotonic()

    def add(self, row):
        self.rows.append(row)
        if len(self.rows) >= self.flush_rows or time.monotonic() - self.last_flush >= self.flush_s:
            self.flush()

    def flush(self):
        self.last_flush = time.monotonic()
        if not self.rows:
            return
        name = f"part-{time.time_ns():020d}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = os.path.join(self.directory, "." + name + ".tmp")
        # Every column of every row: from_pylist alone takes the first row's keys, and an error
        # row (no metrics) first would drop the metric columns of the whole part.
        columns = dict.fromkeys(key for row in self.rows for key in row)
        table = pa.Table.from_pylist([{key: row.get(key) for key in columns} for row in self.rows])
        pq.write_table(_typed(table), tmp)
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, os.path.join(self.directory, name))
        self.written += len(self.rows)
        self.rows = []
