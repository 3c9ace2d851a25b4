"""Column tables: named NumPy arrays, units in every name, a pandas DataFrame on request."""

from __future__ import annotations

from typing import Any, Dict, Iterator, List, Mapping, Sequence

import numpy as np


def array(values: Sequence[Any]) -> np.ndarray:
    """A NumPy array of JSON values: numbers as float64 (``None`` → NaN), else objects."""
    if all(v is None or isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.array([np.nan if v is None else v for v in values], dtype=np.float64)
    return np.array(values, dtype=object)


class Table(Mapping[str, np.ndarray]):
    """Columns of equal length, in order; ``table["hip_torque_Nm"]`` is a NumPy array.

    ``to_pandas()`` (alias ``as_dataframe()``) gives a :class:`pandas.DataFrame` when pandas is
    installed.
    """

    def __init__(self, columns: Dict[str, np.ndarray]):
        self._columns = dict(columns)

    @classmethod
    def from_rows(cls, rows: List[Dict[str, Any]], columns: Sequence[str] | None = None) -> "Table":
        """A table from JSON rows (dicts with the same keys)."""
        names = list(columns) if columns is not None else (list(rows[0]) if rows else [])
        return cls({c: array([r.get(c) for r in rows]) for c in names})

    def __getitem__(self, key: str) -> np.ndarray:
        return self._columns[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    @property
    def columns(self) -> List[str]:
        """Column names (units in the names)."""
        return list(self._columns)

    @property
    def rows(self) -> int:
        """Number of rows."""
        return len(next(iter(self._columns.values()))) if self._columns else 0

    def to_pandas(self):
        """The table as a :class:`pandas.DataFrame` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame(self._columns)

    as_dataframe = to_pandas

    def __repr__(self) -> str:
        return f"Table({self.rows} rows × {len(self)} columns: {', '.join(self.columns[:6])}{', …' if len(self) > 6 else ''})"
