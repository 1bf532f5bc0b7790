"""Parameter studies: one trace (or isola search) per point of a grid of model settings, in
parallel on this machine or on a ``dask.distributed`` cluster, as a pandas DataFrame.

Every grid point is an independent task: the model with the point's settings applied (``set`` of
``qzscont.trace``), traced over ``omega``. The task is a plain function of plain data, so a
``dask.distributed.Client`` runs exactly the same computation as the local thread pool and the
two DataFrames are equal bit for bit.
"""

from __future__ import annotations

import itertools
import json
import math
import numbers
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from . import _native

#: What a study reports per grid point: the main branch's folds, its located amplitude peaks
#: (model files), or the detached branches found by the isola search (and the main branch's folds).
WHAT = ("folds", "peaks", "isolas")


def _grid_points(grid: Mapping[str, Sequence[float]]) -> List[Dict[str, float]]:
    """The points of ``grid`` in row order: the Cartesian product of its values, the first key
    varying slowest."""
    if not isinstance(grid, Mapping) or not grid:
        raise ValueError("grid: give a non-empty mapping {KEY: [values]}, e.g. {\"zeta\": [0.01, 0.02]}")
    axes = []
    for key, values in grid.items():
        if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
            raise ValueError(f"grid[{key!r}]: {values!r} is not a sequence of numbers")
        values = list(values)
        if not values:
            raise ValueError(f"grid[{key!r}]: no values; give at least one")
        for value in values:
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ValueError(f"grid[{key!r}]: {value!r} is not a number")
            if not math.isfinite(float(value)):
                raise ValueError(f"grid[{key!r}]: {value!r} is not allowed; must be finite")
        axes.append([(key, float(v)) for v in values])
    return [dict(point) for point in itertools.product(*axes)]


def _row(point: Dict[str, float], what: str, document: Optional[Dict[str, Any]], error: Optional[str]) -> Dict[str, Any]:
    """One row: the grid point's values, then what the study reports, then ``error``."""
    row: Dict[str, Any] = dict(point)
    main = None if document is None else next(b for b in document["branches"] if b["kind"] == "main")
    if what in ("folds", "isolas"):
        folds = [] if main is None else [p["omega"] for p in main["special_points"] if p["type"] == "fold"]
        row["folds"] = None if main is None else len(folds)
        row["fold_omega"] = None if main is None else tuple(folds)
        row["stop"] = None if main is None else main["stop"]["reason"]
    if what == "peaks":
        for peak in [] if main is None else main.get("peaks", []):
            row[f"peak_omega.{peak['dof']}"] = peak["omega"]
            row[f"peak_amplitude.{peak['dof']}"] = peak["amplitude"]
    if what == "isolas":
        isolas = [] if document is None else [b for b in document["branches"] if b["kind"] == "isola"]
        row["isolas"] = None if document is None else len(isolas)
        row["isola_omega"] = None if document is None else tuple(
            (min(p["omega"] for p in b["points"]), max(p["omega"] for p in b["points"])) for b in isolas
        )
    row["error"] = error
    return row


def task(
    kind: str,
    text: str,
    point: Dict[str, float],
    what: str,
    omega: Tuple[float, float],
    options: Dict[str, Any],
    search_options: Dict[str, Any],
) -> Dict[str, Any]:
    """The row of one grid point: the model ``(kind, text)`` with ``point`` set, traced over
    ``omega`` (with the isola search for ``what="isolas"``); a run that fails gives a row with
    its one-line reason in ``error``."""
    settings = list(point.items())
    try:
        if what == "isolas":
            text_out = _native.isolas(kind, text, settings, omega, options, search_options)
        else:
            text_out = _native.trace(kind, text, settings, (omega, None), options, None)
    except ValueError as e:
        return _row(point, what, None, str(e))
    return _row(point, what, json.loads(text_out), None)


def study(
    model: Any,
    grid: Mapping[str, Sequence[float]],
    what: str = "folds",
    client: Any = None,
    *,
    omega: Sequence[float],
    workers: Optional[int] = None,
    **options: Any,
) -> "pandas.DataFrame":  # noqa: F821
    """One row per point of ``grid`` (``{KEY: values}``, the Cartesian product, the first key
    varying slowest): the model with the point's settings (``set`` of ``trace``: TOML paths of a
    model file, or ``zeta``/``eta`` of ``"hexapod"``, ``zeta``/``k1``/``k3``/``force`` of
    ``"strut"``) traced over ``omega``.

    ``what``: ``"folds"`` (columns ``folds``, ``fold_omega`` (Ω of each fold in branch order),
    ``stop``), ``"peaks"`` (``peak_omega.DOF`` and ``peak_amplitude.DOF``: the located peaks of
    each DOF's first-harmonic amplitude, model files only) or ``"isolas"`` (the isola search:
    ``isolas``, ``isola_omega`` (each isola's Ω range), and the main branch's folds). Every row
    ends with ``error``: None, or why the run failed. ``options``: the keywords of ``trace``
    (``harmonics``, ``even``, ``stability``, ...) and for ``"isolas"`` those of ``isolas`` but its
    probe count ``grid`` (the CLI's default; ``grid`` here is the parameter grid).

    Runs locally on ``workers`` threads (default: the CPU count), or, given ``client`` (a
    ``dask.distributed.Client``), as one task per grid point on its cluster: the same DataFrame,
    bit for bit. Every grid point's model is checked before anything runs: an unknown key (with
    the valid ones) or a value outside its domain raises ``ValueError`` naming the point.
    Results: ``DataFrame.to_csv`` (or ``to_parquet`` with pyarrow installed).
    """
    try:
        import pandas
    except ImportError:
        raise ImportError("qzscont.study returns a pandas DataFrame: pip install pandas (or qzscont[study])") from None

    from . import _SEARCH_KEYWORDS, _TRACE_KEYWORDS, _model, _omega, _trace_options

    if what not in WHAT:
        raise ValueError(f"what: {what!r} is not allowed; must be one of {', '.join(map(repr, WHAT))}")
    # The search's own probe count `grid` is not an option here: `grid` is the parameter grid.
    search_keywords = tuple(k for k in _SEARCH_KEYWORDS if k != "grid")
    allowed = _TRACE_KEYWORDS + (search_keywords if what == "isolas" else ())
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise ValueError(
            f"{unknown[0]}: not an option of study(what={what!r}); the options are {', '.join(allowed)}"
        )
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers: {workers!r} is not allowed; must be an integer >= 1")
    kind, text = _model(model)
    if kind == "path":
        text = os.path.abspath(text)
    if what == "peaks" and kind == "builtin":
        raise ValueError(f"what: 'peaks' are located for model files; the {text} reports folds or isolas")
    trace_defaults = {"harmonics": 1, "even": False, "stability": True, "homotopy": True}
    keywords = {key: options.get(key, trace_defaults.get(key)) for key in allowed}
    trace_options = _trace_options(keywords)
    search_options = {key: keywords.get(key) for key in _SEARCH_KEYWORDS} if what == "isolas" else {}
    span = _omega(omega)
    points = _grid_points(grid)
    for point in points:
        try:
            _native.check_model(kind, text, list(point.items()))
        except ValueError as e:
            raise ValueError(f"grid point {point}: {e}") from None
    arguments = [(kind, text, point, what, span, trace_options, search_options) for point in points]
    if client is None:
        with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
            rows = list(pool.map(lambda a: task(*a), arguments))
    else:
        futures = [client.submit(task, *a, pure=False) for a in arguments]
        rows = client.gather(futures)
    return pandas.DataFrame(rows)
