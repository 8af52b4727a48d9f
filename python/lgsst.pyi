"""Type stubs of the lgsst Python module (python/lgsst_module.cpp; README "Python")."""

import os
from typing import Any, Mapping, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class Error(ValueError):
    """Bad input to lgsst; the message says what is wrong and where."""

class SpecError(Error):
    """A specification that does not parse or bind: message 'spec:LINE:COLUMN: ...'."""

    line: int
    column: int

class ProblemError(Error):
    """A problem with a bad value: message '/json/path: ...' (a bad spec: '/spec: spec:L:C: ...')."""

    path: str

class Result:
    """What plan() returns: the trajectory (satisfying, or the best found) and how it was found.

    The arrays are read-only: they always match to_json().
    """

    @property
    def times(self) -> npt.NDArray[np.float64]:
        """Sample times t_k = k * step (s), shape (n,)."""
    @property
    def states(self) -> npt.NDArray[np.float64]:
        """State after every integration step, starting with the start: shape (n, len(state_names))."""
    @property
    def controls(self) -> npt.NDArray[np.float64]:
        """Piecewise-constant controls, shape (m, len(control_names))."""
    @property
    def durations(self) -> npt.NDArray[np.float64]:
        """Duration of each control in seconds (steps * step), shape (m,)."""
    @property
    def steps(self) -> npt.NDArray[np.int32]:
        """Duration of each control in integration steps, shape (m,)."""
    @property
    def state_names(self) -> list[str]: ...
    @property
    def control_names(self) -> list[str]: ...
    @property
    def satisfied(self) -> bool:
        """robustness >= 0."""
    @property
    def robustness(self) -> float:
        """Offline robustness of `states` (may be +-inf)."""
    @property
    def monitor_robustness(self) -> float:
        """What the planner's incremental monitor said (equal to robustness when exact)."""
    @property
    def cost(self) -> float: ...
    @property
    def time_to_first_solution(self) -> float | None:
        """Seconds until the first satisfying trajectory, or None."""
    @property
    def planning_time(self) -> float:
        """Seconds spent planning (as the result file's planning_time)."""
    @property
    def iterations(self) -> int: ...
    @property
    def tree_states(self) -> int: ...
    @property
    def orders(self) -> dict[str, Any]:
        """{'candidates': int, 'tried': int, 'chosen': list[int]} as in the result file."""
    @property
    def algorithm(self) -> str:
        """'lg-sst-stl' or 'sst-stl'."""
    @property
    def integration(self) -> str: ...
    @property
    def step(self) -> float: ...
    @property
    def seed(self) -> int: ...
    @property
    def problem(self) -> str:
        """The problem's name ('' for a dict without "name")."""
    @property
    def notes(self) -> str: ...
    @property
    def interrupted(self) -> bool:
        """True when Ctrl-C stopped the planner: the result is the best found so far."""
    def to_json(self) -> str:
        """The result file (FORMATS.md section 4), byte for byte what `lgsst-plan --out` writes."""
    def to_dict(self) -> dict[str, Any]:
        """json.loads(to_json())."""

def plan(problem: Union[Mapping[str, Any], str, os.PathLike[str]], **overrides: Any) -> Result:
    """Plans a problem (a dict in the problem-file schema, or a file path) exactly as lgsst-plan does.

    Keyword arguments set keys of the problem's "planner" object (seed=2, max_iterations=20000,
    stop_at_first=True, ...), validated like the file's. Relative paths inside a problem resolve
    against the current directory for a dict, against the file's folder for a path (with or
    without overrides). The GIL is released while planning. Ctrl-C (in the main thread)
    stops the planner and plan() RETURNS the best trajectory so far with `interrupted == True`.

    Raises ProblemError (with the JSON path; a bad spec at /spec with spec:L:C) or TypeError.
    """

def robustness(
    spec: str,
    times: npt.ArrayLike,
    signals: Union[Mapping[str, npt.ArrayLike], npt.ArrayLike],
    *,
    names: Sequence[str] | None = None,
) -> float:
    """Robustness at t = 0 of a sampled signal (dict name -> 1-D array, or 2-D array with names=).

    Raises SpecError for a bad spec, Error for a bad signal.
    """

def robustness_trace(
    spec: str,
    times: npt.ArrayLike,
    signals: Union[Mapping[str, npt.ArrayLike], npt.ArrayLike],
    *,
    names: Sequence[str] | None = None,
) -> npt.NDArray[np.float64]:
    """rho(spec, k) at every sample k (as lgsst-stl-eval --trace); arguments as robustness()."""

def parse(spec: str, names: Sequence[str]) -> str:
    """The library's normalised text of `spec` bound to `names` (raises SpecError)."""

class Monitor:
    """The planner's incremental STL monitor over one growing trajectory."""

    def __init__(self, spec: str, names: Sequence[str]) -> None: ...
    def push(self, t: float, state: npt.ArrayLike) -> None:
        """Append the sample (t, state): t = 0 first, then strictly increasing; one number per name."""
    def reset(self) -> None:
        """Forget every sample."""
    @property
    def lower(self) -> float:
        """Lower bound on the robustness of every extension (-inf before any sample)."""
    @property
    def upper(self) -> float:
        """Upper bound on the robustness of every extension (+inf before any sample)."""
    @property
    def bounds(self) -> tuple[float, float]:
        """(lower, upper)."""
    @property
    def decided(self) -> bool:
        """lower == upper: no later sample can change the robustness (then value == robustness())."""
    @property
    def value(self) -> float:
        """Offline robustness of the samples so far (NaN outside the exact fragment unless decided)."""
    @property
    def star(self) -> float:
        """The paper's rho-bar (NaN: no window reached yet)."""
    @property
    def exact(self) -> bool: ...
    @property
    def samples(self) -> int: ...
    @property
    def last_time(self) -> float: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def spec(self) -> str:
        """The normalised specification text."""
