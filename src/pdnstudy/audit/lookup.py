"""What a claim reads and how it is printed: the rows of a table a claim's ``quantity`` selects, its
numbers as the audit shows them (``paper_value``, the quantity's text)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from pdnstudy.audit.claims import NotCheckable, claim_columns, is_number, paper_number, paper_p


# ----------------------------------------------------------------- formatting
def fmt_number(x: Any) -> str:
    """A number to 4 significant digits (no exponent between 1e-3 and 1e9)."""
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if not is_number(x) or x == 0:
        return "0" if x == 0 and is_number(x) else str(x)
    mag = math.floor(math.log10(abs(x)))
    return (f"{x:.4g}" if -3 <= mag < 4 else f"{round(x, 3 - mag):.0f}" if 4 <= mag < 9
            else f"{x:.3e}")


def where_text(where: Mapping) -> str:
    return ", ".join(f"{k}={'|'.join(map(str, v)) if isinstance(v, list) else v}"
                     for k, v in where.items()) or "any"


def quantity_text(c: Mapping) -> str:
    q = c.get("quantity")
    if not isinstance(q, Mapping):
        src = "paper's own numbers" if c["check"] == "formula" else "no reproduced counterpart"
        return f"{q} [{src}]" if q else src
    col = "min(" + ", ".join(claim_columns(q)) + ")" if isinstance(q["column"], list) else q["column"]
    col = f"{col}/{q['per']}" if "per" in q else col
    col = f"|{col}|" if q.get("key") == "abs" else col
    parts = [f"{q['table']}.{col}" + (f" by {q['by']}" if "by" in q else "")]
    parts += [where_text(q["where"])] if q.get("where") else []
    parts += [f"{q['reduce']} over rows"] if q.get("reduce") else []
    return f"{q.get('label', q['column'])} [{'; '.join(parts)}]"


def ranking_separator(c: Mapping) -> str:
    return " < " if (c.get("rule") or {}).get("lower_is_better", True) else " > "


def paper_value_text(c: Mapping) -> str:
    v, check = c["value"], c["check"]
    if "paper_text" in c:
        return str(c["paper_text"])
    if check == "value":
        return fmt_number(paper_number(c))
    if check == "ranking":
        return ranking_separator(c).join(v) if isinstance(v, list) else ", ".join(f"{k} {x}" for k, x in v.items())
    return paper_p(v, c["rule"]["alpha"])[1] if check == "significance" else fmt_number(v)


# ----------------------------------------------------------------- table look-up
class Tables(dict):
    """The result tables by name (a plain ``dict``), with an index of the claims' look-ups: each column's values
    as stripped text, made once per table and column (``row_mask`` compares every claim's ``where`` with
    them; an audit asks the same columns ~400 times)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._text: dict = {}

    def text(self, name: str, col: str) -> np.ndarray:
        """``tables[name][col]`` as stripped strings (cached)."""
        key = (name, col, id(self[name]))
        if key not in self._text:
            self._text[key] = self[name][col].astype(str).str.strip().to_numpy()
        return self._text[key]


def indexed(tables: Mapping[str, pd.DataFrame]) -> Tables:
    """``tables`` as :class:`Tables` (the same object when it is one already)."""
    return tables if isinstance(tables, Tables) else Tables(tables)


def _matches(tables: Mapping, name: str, col: str, val: Any) -> np.ndarray:
    """Rows of ``tables[name]`` whose ``col`` equals ``val`` (one value or any of a list): numerically for a
    number in a numeric column, as stripped text otherwise."""
    s = tables[name][col]
    numeric = pd.api.types.is_numeric_dtype(s)
    out = np.zeros(len(s), dtype=bool)
    for v in (val if isinstance(val, list) else [val]):
        if is_number(v) and numeric:
            out |= (s == v).to_numpy()
        else:
            text = tables.text(name, col) if isinstance(tables, Tables) else s.astype(str).str.strip().to_numpy()
            out |= text == str(v)
    return out


def row_mask(tables: Mapping[str, pd.DataFrame], q: Mapping, extra=()) -> tuple[pd.DataFrame, pd.Series]:
    name, where = q["table"], q.get("where") or {}
    if (df := tables.get(name)) is None:
        raise NotCheckable(f"table {name!r} not available")
    need = [*claim_columns(q), *where, *([q["by"]] if "by" in q else []), *q.get("ci", []),
            *([q["per"]] if "per" in q else []), *extra]
    if miss := [col for col in need if col not in df.columns]:
        raise NotCheckable(f"column(s) {', '.join(miss)} missing from table {name!r}")
    mask = np.ones(len(df), dtype=bool)
    for col, val in where.items():
        mask &= _matches(tables, name, col, val)
    if not mask.any():
        raise NotCheckable(f"no row of table {name!r} where {where_text(where)}")
    return df, pd.Series(mask, index=df.index)


def _numeric(s: pd.Series, what: str) -> pd.Series:
    vals = pd.to_numeric(s.astype(float) if s.dtype == bool else s, errors="coerce").astype(float)
    if vals.isna().any():
        raise NotCheckable(f"{int(vals.isna().sum())} missing/non-numeric value(s) in {what}")
    return vals


def matching_rows(tables: Mapping[str, pd.DataFrame], q: Mapping, one: bool = False):
    """Rows matching ``q['where']`` and the numeric values of ``q['column']`` (the row-wise minimum
    of a list of columns; divided by ``per``; abs if key=abs); with ``one``, exactly one row must
    match. Anything missing raises NotCheckable."""
    df, mask = row_mask(tables, q)
    sub = df[mask]
    if one and len(sub) != 1:
        raise NotCheckable(f"{len(sub)} rows of table {q['table']!r} match {where_text(q.get('where') or {})}; "
                            "expected exactly one")
    what = f"{q['table']}.{q['column']} where {where_text(q.get('where') or {})}"
    vals = pd.concat([_numeric(sub[col], what) for col in claim_columns(q)], axis=1).min(axis=1)
    if "per" in q:
        vals = vals / _numeric(sub[q["per"]], what)
    return sub, (vals.abs() if q.get("key") == "abs" else vals)


def sample_period_of(tables) -> float:
    reg = tables.get("regulation")
    if reg is None or "sample_period_s" not in reg.columns or reg["sample_period_s"].isna().all():
        raise NotCheckable("the sample period (regulation.sample_period_s) is not available")
    return float(reg["sample_period_s"].iloc[0])
