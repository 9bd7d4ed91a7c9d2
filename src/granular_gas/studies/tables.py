"""Reading and writing the studies' tables (CSV), summaries (JSON) and text.

Every write goes through a temporary name and a rename, so a reader never
sees half a file.
"""

from __future__ import annotations

import json
import os
import tempfile

import pandas as pd


def write_text(path, text):
    """Write ``text`` to ``path`` atomically (temporary file, then rename)."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def write_csv(table, path):
    write_text(path, table.to_csv(index=False, float_format="%.10g"))


def read_csv(path):
    # "none" and "no collapse" are values, not missing data (see analysis.cases)
    return pd.read_csv(path, keep_default_na=False, na_values=["", "nan", "NaN"])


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
