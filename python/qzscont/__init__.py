"""qzs-cont for Python: harmonic-balance continuation, Floquet stability, isolas and time-domain
sweeps of forced nonlinear oscillators.

The numbers come from the same Rust library as the ``qzs-cont`` command: ``trace``, ``isolas`` and
``sweep`` build the request the command of the same name builds, and ``to_json()`` returns the
document its ``--out`` writes, byte for byte.

A *model* is a model-file path (TOML, docs/models.md), a dict with the same content, or one of the
built-in models ``"hexapod"`` (the paper's platform) and ``"strut"`` (its 1-DOF strut model).

>>> import qzscont
>>> branch = qzscont.trace("data/models/duffing.toml", omega=(0.2, 3.0), harmonics=7)
>>> [round(f["omega"], 4) for f in branch.folds]     # doctest: +SKIP
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native

__all__ = [
    "Backbone",
    "Branch",
    "Response",
    "Sweep",
    "SweepResult",
    "trace",
    "isolas",
    "sweep",
    "nma",
    "study",
    "BUILTIN_MODELS",
]

__version__ = _native.TOOL_VERSION

#: Names of the built-in models.
BUILTIN_MODELS = ("hexapod", "strut")

Model = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _model(model: Model) -> Tuple[str, str]:
    """The (kind, text) pair the native module reads: a built-in name, a path, or a dict as JSON."""
    if isinstance(model, Mapping):
        return "json", json.dumps(model)
    if isinstance(model, str) and model in BUILTIN_MODELS:
        return "builtin", model
    if isinstance(model, (str, os.PathLike)):
        return "path", os.fspath(model)
    raise ValueError(
        f"model: a {type(model).__name__} is not a model; give a model-file path, a dict, "
        f"or one of {', '.join(BUILTIN_MODELS)}"
    )


def _settings(set: Optional[Mapping[str, float]]) -> List[Tuple[str, float]]:
    """The (key, value) pairs of ``set``, in its order (applied in that order)."""
    if set is None:
        return []
    if not isinstance(set, Mapping):
        raise ValueError(f"set: {set!r} is not a mapping; give {{KEY: value}}, e.g. {{\"forcing.cos.0\": 0.1}}")
    pairs = []
    for key, value in set.items():
        if not isinstance(key, str):
            raise ValueError(f"set: the key {key!r} is not a string")
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise ValueError(f"set[{key!r}]: {value!r} is not a number")
        pairs.append((key, float(value)))
    return pairs


def _omega(omega: Sequence[float]) -> Tuple[float, float]:
    """The (from, to) pair of ``omega``."""
    try:
        start, end = omega
        return float(start), float(end)
    except (TypeError, ValueError):
        raise ValueError(f"omega: {omega!r} is not a range; give (from, to)") from None


def _span(
    omega: Union[float, Sequence[float]], vary: Optional[str], over: Optional[Sequence[float]]
) -> Tuple[Tuple[float, float], Optional[Tuple[str, float]]]:
    """The range of a trace and, with ``vary``, its key and fixed Ω: ``omega`` is the (from, to)
    range of Ω without ``vary``, the fixed Ω (a number) with it, when ``range`` is the key's."""
    if vary is None:
        if over is not None:
            raise ValueError("range: acts only with vary (a trace in Ω runs over omega = (from, to))")
        return _omega(omega), None
    if over is None:
        raise ValueError(f"range: vary={vary!r} needs range = (from, to) of {vary}")
    try:
        fixed = float(omega)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"omega: {omega!r} is not a number; with vary it is the fixed Ω") from None
    try:
        start, end = over
        return (float(start), float(end)), (str(vary), fixed)
    except (TypeError, ValueError):
        raise ValueError(f"range: {over!r} is not a range; give (from, to)") from None


def _harmonics(harmonics: Union[int, str]) -> Optional[int]:
    """A fixed H, or None for ``"auto"``."""
    if isinstance(harmonics, str):
        if harmonics.strip().lower() == "auto":
            return None
        raise ValueError(f"harmonics: {harmonics!r} is not allowed; must be an integer from 1 to 25 or \"auto\"")
    if isinstance(harmonics, bool) or not isinstance(harmonics, (int, np.integer)):
        raise ValueError(f"harmonics: {harmonics!r} is not allowed; must be an integer from 1 to 25 or \"auto\"")
    return int(harmonics)


#: The keywords of ``trace`` that ``isolas`` shares, and those of the isola search.
_TRACE_KEYWORDS = (
    "harmonics", "max_harmonics", "tol", "even", "stability", "floquet", "landings",
    "newton_tol", "ds", "ds_min", "ds_max", "max_steps", "samples",
)
_SEARCH_KEYWORDS = (
    "grid", "seeds", "seed", "homotopy", "homotopy_from", "search_harmonics", "shoot", "check_harmonics",
)


def _trace_options(keywords: Mapping[str, Any]) -> Dict[str, Any]:
    """The shared trace keywords of a call (its ``locals()``), ``harmonics`` as H or None (auto)."""
    options = {key: keywords[key] for key in _TRACE_KEYWORDS}
    options["harmonics"] = _harmonics(options["harmonics"])
    return options


def _peak_amplitudes(state: np.ndarray, coefficients: Sequence[str]) -> np.ndarray:
    """max_t |u_d(t)| over one period for every point and DOF, from the balance coefficients
    (``state[point, coefficient, dof]``, u = c0 + sum_k c_k cos kt + s_k sin kt): the largest of
    64 (H + 1) samples per period, refined by Newton's method on u'(t) = 0 (to rounding)."""
    k = np.array([0 if name == "const" else int(name[3:]) for name in coefficients], dtype=float)
    is_cos = np.array([name.startswith("cos") or name == "const" for name in coefficients])
    t = np.linspace(0.0, 2.0 * np.pi, 64 * (int(k.max(initial=1)) + 1), endpoint=False)

    def derivative(times: np.ndarray, order: int) -> np.ndarray:
        """d^order u / dt^order at ``times`` (shape broadcast with state's points and DOFs)."""
        phase = k[:, None, None] * times[None]  # (coefficient, point, dof) or (coefficient, time)
        shift = order * np.pi / 2.0
        basis = np.where(is_cos[:, None, None], np.cos(phase + shift), np.sin(phase + shift))
        return np.einsum("pjd,jpd->pd", state, basis * k[:, None, None] ** order)

    samples = np.einsum(
        "pjd,jt->ptd",
        state,
        np.where(is_cos[:, None], np.cos(k[:, None] * t), np.sin(k[:, None] * t)),
    )
    best = t[np.abs(samples).argmax(axis=1)]  # (point, dof)
    for _ in range(8):
        slope, curvature = derivative(best, 1), derivative(best, 2)
        step = np.divide(slope, curvature, out=np.zeros_like(slope), where=curvature != 0.0)
        best = best - np.clip(step, -np.pi / t.size, np.pi / t.size)
    return np.maximum(np.abs(derivative(best, 0)), np.abs(samples).max(axis=1))


class Branch:
    """One branch of a response document.

    Attributes (arrays follow the branch's points in arclength order):

    - ``kind``: ``"main"``, ``"isola"`` or ``"connected"``.
    - ``dofs``: DOF names, the order of every per-DOF column.
    - ``omega``: Ω, shape (points,).
    - ``parameter``: for ``trace(..., vary=KEY)`` the value of KEY per point, shape (points,);
      else None.
    - ``state``: harmonic-balance coefficients, shape (points, coefficients, DOFs), named by
      ``coefficients`` (``"const"``, ``"cos1"``, ``"sin1"``, ...).
    - ``amplitude``: max over a period of |u_d(t)| per DOF, shape (points, DOFs).
    - ``t_db``: transmissibility per DOF in dB, shape (points, DOFs), or None where the model
      defines none.
    - ``stability``: ``"stable"``, ``"unstable"``, ``"marginal"`` or ``"unknown"`` per point.
    - ``stable``: bool array, True where stable; None when stability was not computed.
    - ``special_points``: located points (folds, branch points, crossings) as dicts with
      ``"type"`` and ``"omega"`` (docs/schema.md); ``folds``: those of type ``"fold"``.
    - ``stop``: why the branch ended (``{"reason": ..., "omega": ...}``).
    - ``document``: the whole response document (a dict); ``to_json()`` its text.
    """

    def __init__(self, document: Dict[str, Any], text: str, index: int) -> None:
        branch = document["branches"][index]
        points = branch["points"]
        self.document = document
        self._text = text
        self.kind: str = branch["kind"]
        self.closed: bool = branch["closed"]
        self.stop: Dict[str, Any] = branch["stop"]
        self.dofs: List[str] = list(document["dofs"])
        self.coefficients: List[str] = list(document["coefficients"])
        self.omega = np.array([p["omega"] for p in points], dtype=float)
        self.parameter = (
            np.array([p["parameter"] for p in points], dtype=float)
            if points and "parameter" in points[0]
            else None
        )
        self.state = np.array([p["state"] for p in points], dtype=float).reshape(
            len(points), len(self.coefficients), len(self.dofs)
        )
        self.amplitude = _peak_amplitudes(self.state, self.coefficients)
        self.t_db = (
            np.array([[np.nan if v is None else v for v in p["t_db"]] for p in points], dtype=float)
            if points and "t_db" in points[0]
            else None
        )
        self.stability: List[str] = [p["stability"] for p in points]
        computed = any(s != "unknown" for s in self.stability)
        self.stable = np.array([s == "stable" for s in self.stability]) if computed else None
        self.special_points: List[Dict[str, Any]] = list(branch["special_points"])
        self.folds: List[Dict[str, Any]] = [p for p in self.special_points if p["type"] == "fold"]

    def amplitude_of(self, point: Mapping[str, Any]) -> np.ndarray:
        """max_t |u_d(t)| per DOF of a special point (e.g. an entry of ``folds``), from its state."""
        state = np.array(point["state"], dtype=float).reshape(1, len(self.coefficients), len(self.dofs))
        return _peak_amplitudes(state, self.coefficients)[0]

    def to_json(self) -> str:
        """The response document as ``qzs-cont ... --out FILE.json`` writes it."""
        return self._text

    def __len__(self) -> int:
        return self.omega.size

    def __repr__(self) -> str:
        span = f"{self.omega.min():.6g}..{self.omega.max():.6g}" if len(self) else "empty"
        return (
            f"Branch(kind={self.kind!r}, points={len(self)}, omega={span}, "
            f"folds={len(self.folds)}, stop={self.stop['reason']!r})"
        )


class Response:
    """A response document with several branches (``isolas``): ``main``, ``isolas`` (the detached
    branches), ``branches`` (all, in document order), ``isola_search`` (what the search covered,
    docs/schema.md), ``predicted_jumps``, ``document`` and ``to_json()``."""

    def __init__(self, text: str) -> None:
        self.document: Dict[str, Any] = json.loads(text)
        self._text = text
        self.branches = [Branch(self.document, text, i) for i in range(len(self.document["branches"]))]
        self.main = next(b for b in self.branches if b.kind == "main")
        self.isolas = [b for b in self.branches if b.kind == "isola"]
        self.isola_search: Optional[Dict[str, Any]] = self.document.get("isola_search")
        self.predicted_jumps: Optional[List[Dict[str, Any]]] = self.document.get("predicted_jumps")

    def to_json(self) -> str:
        """The response document as ``qzs-cont isolas ... --out FILE.json`` writes it."""
        return self._text

    def __repr__(self) -> str:
        return f"Response(branches={len(self.branches)}, isolas={len(self.isolas)})"


class Sweep:
    """One time-domain sweep: ``direction`` (``"up"``/``"down"``), ``omega`` (visit order),
    ``status`` per frequency (``{"kind": "periodic"}``,
    ``{"kind": "subharmonic", "period": k}``, ``{"kind": "not_periodic"}``), ``fundamental_db`` and ``t_ns_db`` (points × DOFs, where the model defines
    them), and ``jumps`` (dicts, docs/schema.md)."""

    def __init__(self, sweep: Dict[str, Any]) -> None:
        points = sweep["points"]
        self.direction: str = sweep["direction"]
        self.omega = np.array([p["omega"] for p in points], dtype=float)
        self.status: List[Any] = [p["status"] for p in points]

        def column(key: str) -> Optional[np.ndarray]:
            if not points or key not in points[0]:
                return None
            return np.array([[np.nan if v is None else v for v in p[key]] for p in points], dtype=float)

        self.fundamental_db = column("fundamental_db")
        self.t_ns_db = column("t_ns_db")
        self.final_state = column("final_state")
        self.jumps: List[Dict[str, Any]] = list(sweep["jumps"])

    def __repr__(self) -> str:
        return f"Sweep(direction={self.direction!r}, points={self.omega.size}, jumps={len(self.jumps)})"


class SweepResult:
    """The sweeps of ``sweep``: ``sweeps`` (first the one from ``omega[0]``), ``dofs``,
    ``document`` and ``to_json()``."""

    def __init__(self, text: str) -> None:
        self.document: Dict[str, Any] = json.loads(text)
        self._text = text
        self.dofs: List[str] = list(self.document["dofs"])
        self.sweeps = [Sweep(s) for s in self.document["time_domain"]["sweeps"]]

    def to_json(self) -> str:
        """The document as ``qzs-cont sweep ... --out FILE.json`` writes it."""
        return self._text

    def __repr__(self) -> str:
        return f"SweepResult(sweeps={self.sweeps!r})"


class Backbone:
    """The backbone of one nonlinear mode (``nma``), as numpy arrays over its points:
    ``amplitude`` (the modal amplitude a), ``omega`` (the modal frequency), ``damping_ratio`` (the
    modal damping ratio D), ``first_harmonic`` and ``peak`` (points × channels: the DOFs, then a
    model file's outputs), ``state`` (points × coefficient blocks × DOFs: the orbit a Ψ); and
    ``turning_points`` (where it turns back in a), ``linear`` (the linearised mode: omega,
    damping_ratio, shape), ``mode``, ``phase_dof``, ``dofs``, ``outputs``, ``coefficients``,
    ``stop``, ``document`` and ``to_json()``."""

    def __init__(self, text: str) -> None:
        self.document: Dict[str, Any] = json.loads(text)
        self._text = text
        doc = self.document
        points = doc["points"]
        self.mode: int = doc["mode"]
        self.phase_dof: str = doc["phase_dof"]
        self.dofs: List[str] = list(doc["dofs"])
        self.outputs: List[str] = list(doc["outputs"])
        self.coefficients: List[str] = list(doc["coefficients"])
        self.linear: Dict[str, Any] = doc["linear"]
        self.turning_points: List[Dict[str, Any]] = doc["turning_points"]
        self.stop: Dict[str, Any] = doc["stop"]
        self.amplitude = np.array([p["amplitude"] for p in points])
        self.omega = np.array([p["omega"] for p in points])
        self.damping_ratio = np.array([p["damping_ratio"] for p in points])
        self.first_harmonic = np.array([p["first_harmonic"] for p in points])
        self.peak = np.array([p["peak"] for p in points])
        self.state = np.array([p["state"] for p in points])

    def to_json(self) -> str:
        """The document as ``qzs-cont nma ... --out FILE.json`` writes it."""
        return self._text

    def __len__(self) -> int:
        return len(self.amplitude)

    def __repr__(self) -> str:
        return (
            f"Backbone(mode={self.mode}, points={len(self)}, "
            f"amplitude={self.amplitude[0]:g}..{self.amplitude[-1]:g}, "
            f"omega={self.omega.min():g}..{self.omega.max():g})"
        )


def nma(
    model: Model,
    amplitude: Sequence[float],
    mode: int = 1,
    harmonics: int = 1,
    *,
    even: bool = False,
    samples: Optional[int] = None,
    phase_dof: Optional[str] = None,
    newton_tol: Optional[float] = None,
    ds: Optional[float] = None,
    ds_min: Optional[float] = None,
    ds_max: Optional[float] = None,
    max_steps: Optional[int] = None,
    set: Optional[Mapping[str, float]] = None,
) -> Backbone:
    """The backbone of nonlinear mode ``mode`` (from 1) by the extended periodic motion concept,
    from modal amplitude ``amplitude[0]`` to ``amplitude[1]`` (``qzs-cont nma``): the unforced
    orbits with the artificial damping −2ωD M u̇ that keeps them periodic, continued in log₁₀ a
    from the mode linearised at rest; the model's forcing is ignored (a model file needs none).

    ``harmonics``: H (1 to 25); ``even``: include the mean and even harmonics; ``samples``: AFT
    samples per period; ``phase_dof``: the DOF whose velocity is zero at t = 0 (default: the
    linearised mode's largest component); the engine settings as in ``trace`` (steps in log₁₀ a);
    ``set`` as in ``trace``. Raises ``ValueError`` with a one-line message naming the bad keyword.
    """
    if isinstance(harmonics, bool) or not isinstance(harmonics, (int, np.integer)):
        raise ValueError(f"harmonics: {harmonics!r} is not allowed; must be an integer from 1 to 25")
    try:
        start, end = amplitude
        amplitudes = (float(start), float(end))
    except (TypeError, ValueError):
        raise ValueError(f"amplitude: {amplitude!r} is not a range; give (from, to)") from None
    options = {
        "harmonics": int(harmonics),
        "even": even,
        "samples": samples,
        "phase_dof": phase_dof,
        "newton_tol": newton_tol,
        "ds": ds,
        "ds_min": ds_min,
        "ds_max": ds_max,
        "max_steps": max_steps,
    }
    document = _native.nma(*_model(model), _settings(set), int(mode), amplitudes, options)
    return Backbone(document)


def trace(
    model: Model,
    omega: Union[float, Sequence[float]],
    harmonics: Union[int, str] = 1,
    *,
    vary: Optional[str] = None,
    range: Optional[Sequence[float]] = None,
    even: bool = False,
    stability: bool = True,
    floquet: str = "auto",
    landings: Optional[str] = None,
    validate: Optional[int] = None,
    max_harmonics: Optional[int] = None,
    tol: Optional[float] = None,
    newton_tol: Optional[float] = None,
    ds: Optional[float] = None,
    ds_min: Optional[float] = None,
    ds_max: Optional[float] = None,
    max_steps: Optional[int] = None,
    samples: Optional[int] = None,
    set: Optional[Mapping[str, float]] = None,
) -> Branch:
    """The frequency response's main branch over Ω from ``omega[0]`` to ``omega[1]``
    (``qzs-cont trace``; downward when ``omega[0] > omega[1]``).

    ``harmonics``: H (1 to 25) or ``"auto"`` (raised until T changes by less than ``tol`` dB, up
    to ``max_harmonics``); ``even``: include the mean and even harmonics; ``stability``: Floquet
    multipliers at every point, by ``floquet`` (``"auto"``, ``"hill"``, ``"monodromy"``), and the
    predicted jumps of slow sweeps; ``landings``: ``"none"`` (the default, ``None``: where each
    sweep first leaves the branch, no time integration) or ``"integrate"`` (the motion past every
    exit integrated until it settles, to say where the sweep lands; ``qzs-cont trace --landings``);
    ``validate``: time-domain sweeps at this many frequencies. The engine settings default to the
    CLI's (``newton_tol`` 1e-10, ``ds`` 0.01, ``ds_min`` 1e-10, ``ds_max`` 0.1, ``max_steps``
    10000). ``samples``: AFT samples per period (2H + 1 to 65536, with a fixed ``harmonics``;
    ``qzs-cont trace --samples``), by default chosen from H and the model's elements. ``set``:
    numbers of the model replaced before it is checked, ``{KEY: value}`` in order: for a model
    file (or dict) a TOML path (``{"forcing.cos.0": 0.1}``, ``qzs-cont --set KEY=VALUE``), for
    ``"hexapod"`` ``zeta`` and ``eta``, for ``"strut"`` ``zeta``, ``k1``, ``k3`` and ``force`` (the
    CLI's options); the document's ``provenance.overrides`` records them. Raises ``ValueError``
    with a one-line message naming the bad keyword or model key.

    ``vary``: a key of ``qzs-cont trace --vary`` (``"forcing.scale"``: η, for ``"strut"`` the force
    F; ``"zeta"``; ``"gamma"``): the response at the fixed Ω ``omega`` (then a number) continued in
    that parameter over ``range`` = (from, to); ``Branch.parameter`` holds its value per point.
    """
    keywords = dict(locals())
    span = _span(omega, vary, range)
    document = _native.trace(*_model(model), _settings(set), span, _trace_options(keywords), validate)
    return Branch(json.loads(document), document, 0)


def isolas(
    model: Model,
    omega: Sequence[float],
    harmonics: Union[int, str] = 1,
    *,
    even: bool = False,
    stability: bool = True,
    floquet: str = "auto",
    landings: Optional[str] = None,
    max_harmonics: Optional[int] = None,
    tol: Optional[float] = None,
    newton_tol: Optional[float] = None,
    ds: Optional[float] = None,
    ds_min: Optional[float] = None,
    ds_max: Optional[float] = None,
    max_steps: Optional[int] = None,
    samples: Optional[int] = None,
    grid: Optional[int] = None,
    seeds: Optional[int] = None,
    seed: Optional[int] = None,
    homotopy: bool = True,
    homotopy_from: Optional[float] = None,
    search_harmonics: Optional[int] = None,
    shoot: Optional[int] = None,
    check_harmonics: Optional[int] = None,
    set: Optional[Mapping[str, float]] = None,
) -> Response:
    """The main branch as ``trace`` gives it, then the search for detached branches (isolas) over
    the same range (``qzs-cont isolas``).

    Search options (defaults as the CLI's): ``grid`` probe frequencies (450), ``seeds`` random
    seeds per probe (64), ``seed`` of the random streams (1), the homotopy in ζ from
    ``homotopy_from`` (0.1; ``homotopy=False`` skips it), ``search_harmonics`` (the H searched
    first, 1), ``shoot`` points of each isola confirmed by shooting (8), ``check_harmonics`` N
    (trace each isola at H + N too; 0: no check). ``set`` as for ``trace``.
    """
    keywords = dict(locals())
    search = {key: keywords[key] for key in _SEARCH_KEYWORDS}
    document = _native.isolas(
        *_model(model), _settings(set), _omega(omega), _trace_options(keywords), search
    )
    return Response(document)


def sweep(
    model: Model,
    omega: Sequence[float],
    points: Optional[int] = None,
    *,
    directions: str = "both",
    set: Optional[Mapping[str, float]] = None,
) -> SweepResult:
    """Time-domain Runge-Kutta sweeps at ``points`` log-spaced frequencies (default 200) from
    ``omega[0]`` to ``omega[1]`` and, with ``directions="both"``, back (``qzs-cont sweep``);
    ``set`` as for ``trace``."""
    kind, text = _model(model)
    document = _native.sweep(kind, text, _settings(set), _omega(omega), points, directions)
    return SweepResult(document)


from .study import study  # noqa: E402  (it uses the helpers above)
