"""Reading and writing the studies' tables (CSV), summaries (JSON) and text.

Every write goes through :mod:`granular_gas.atomic` (a temporary name and a
rename, signals deferred), so a reader never sees half a file.
"""

from __future__ import annotations

import json

import pandas as pd

from ..atomic import write_text  # noqa: F401  (the one atomic writer; re-exported for the steps)


def write_csv(table, path):
    write_text(path, table.to_csv(index=False, float_format="%.10g"))


def read_csv(path):
    # "none" and "no collapse" are values, not missing data (see granular_gas.cases)
    try:
        return pd.read_csv(path, keep_default_na=False, na_values=["", "nan", "NaN"])
    except pd.errors.EmptyDataError:  # a table with no rows and no columns (e.g. no growth with one n)
        return pd.DataFrame()


def md_table(columns, rows):
    """A Markdown table: ``columns`` the header cells (a leading ":" right-aligns the column), ``rows`` lists of cells."""
    head = [c.lstrip(":") for c in columns]
    rule = ["---:" if c.startswith(":") else "---" for c in columns]
    return "\n".join("| " + " | ".join(map(str, r)) + " |" for r in [head, rule, *rows])


def write_json(data, path):
    write_text(path, json.dumps(data, indent=1, sort_keys=False, default=_plain) + "\n")


def read_json(path):
    with open(path) as fh:
        return json.load(fh)


def _plain(value):
    """numpy scalars as Python numbers."""
    if hasattr(value, "item"):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
