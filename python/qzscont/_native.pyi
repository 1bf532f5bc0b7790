"""Type stubs of the native module (src/lib.rs). Each function returns the response document as
JSON text and raises ValueError with a one-line message."""

from typing import Optional, Tuple

TOOL_VERSION: str

def trace(
    model_kind: str,
    model_text: str,
    omega: Tuple[float, float],
    harmonics: Optional[int],
    max_harmonics: Optional[int],
    tol: Optional[float],
    even: bool,
    stability: bool,
    floquet: Optional[str],
    validate: Optional[int],
    newton_tol: Optional[float],
    ds: Optional[float],
    ds_min: Optional[float],
    ds_max: Optional[float],
    max_steps: Optional[int],
) -> str: ...
def isolas(
    model_kind: str,
    model_text: str,
    omega: Tuple[float, float],
    harmonics: Optional[int],
    max_harmonics: Optional[int],
    tol: Optional[float],
    even: bool,
    stability: bool,
    floquet: Optional[str],
    newton_tol: Optional[float],
    ds: Optional[float],
    ds_min: Optional[float],
    ds_max: Optional[float],
    max_steps: Optional[int],
    grid: Optional[int],
    seeds: Optional[int],
    seed: Optional[int],
    homotopy: bool,
    homotopy_from: Optional[float],
    search_harmonics: Optional[int],
    shoot: Optional[int],
    check_harmonics: Optional[int],
) -> str: ...
def sweep(
    model_kind: str,
    model_text: str,
    omega: Tuple[float, float],
    points: Optional[int],
    directions: str,
) -> str: ...
