"""Type stubs of the native module (src/lib.rs). Each function returns the response document as
JSON text and raises ValueError with a one-line message. ``options`` holds the keywords of
``qzscont.trace`` shared with ``isolas`` (harmonics as H or None for auto, max_harmonics, tol,
even, stability, floquet, landings, newton_tol, ds, ds_min, ds_max, max_steps); ``search_options`` those of
the isola search (grid, seeds, seed, homotopy, homotopy_from, search_harmonics, shoot,
check_harmonics); ``nma``'s ``options`` those of ``qzscont.nma`` (harmonics, even, samples,
phase_dof and the engine's); None: the CLI's default. ``set`` holds the (key, value) settings of the model,
in order (``qzscont.trace``'s ``set``)."""

from typing import Any, Dict, List, Optional, Tuple

TOOL_VERSION: str

def trace(
    model_kind: str,
    model_text: str,
    set: List[Tuple[str, float]],
    range: Tuple[Tuple[float, float], Optional[Tuple[str, float]]],
    options: Dict[str, Any],
    validate: Optional[int],
) -> str: ...
def isolas(
    model_kind: str,
    model_text: str,
    set: List[Tuple[str, float]],
    omega: Tuple[float, float],
    options: Dict[str, Any],
    search_options: Dict[str, Any],
) -> str: ...
def sweep(
    model_kind: str,
    model_text: str,
    set: List[Tuple[str, float]],
    omega: Tuple[float, float],
    points: Optional[int],
    directions: str,
) -> str: ...
def nma(
    model_kind: str,
    model_text: str,
    set: List[Tuple[str, float]],
    mode: int,
    amplitude: Tuple[float, float],
    options: Dict[str, Any],
) -> str: ...
def check_model(model_kind: str, model_text: str, set: List[Tuple[str, float]]) -> None: ...
