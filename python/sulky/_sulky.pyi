"""Types of the extension module sulky._sulky (re-exported by the package sulky)."""

from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, os.PathLike[str]]
_Floats = Union[float, Sequence[float], npt.NDArray[np.floating[Any]]]

class SulkyError(Exception):
    """Base class of the errors sulky raises about a model or a computation (a bad argument
    is a ValueError)."""

class ModelError(SulkyError):
    """A model that cannot be read, validated or derived. str(e) is the full report."""

    file: str
    """The file (or the name given to from_yaml)."""
    line: Optional[int]
    """1-based line of the first error."""
    column: Optional[int]
    """1-based column (in characters) of the first error."""
    message: Optional[str]
    """The first error in one sentence."""
    help: Optional[str]
    """How to fix the first error, when there is advice."""
    diagnostics: list[dict[str, Any]]
    """Every error and warning: severity, message, line, column, label, help."""

class SolverError(SulkyError):
    """A simulation that failed or cannot run: the solver's reason and what to change."""

class AnalysisError(SulkyError):
    """Modal analysis, linearisation, equilibrium, comparison or optimisation that failed,
    or a request above the memory budget."""

class SignalError(SulkyError):
    """A recording that cannot be read (the file, row and column at fault) or analysed."""

class Model:
    """A model: the validated file and its equations of motion, derived once. Every number
    is SI. Methods release the interpreter while they compute."""

    @staticmethod
    def load(path: _Path) -> Model:
        """Reads, validates and derives the model file at `path` (raises ModelError)."""
    @staticmethod
    def from_yaml(text: str, name: str = "<string>") -> Model:
        """Reads, validates and derives a model from YAML text; diagnostics call it `name`."""
    @property
    def name(self) -> str: ...
    @property
    def coordinates(self) -> list[str]:
        """The generalised coordinates, in the order of every matrix and state."""
    @property
    def inputs(self) -> list[str]:
        """The inputs (prescribed motions and forces)."""
    @property
    def parameters(self) -> dict[str, float]:
        """Every parameter and its SI value, in the file's dependency order."""
    @property
    def warnings(self) -> list[str]:
        """The warnings found when the file was validated, each with its location."""
    def parameter(self, name: str) -> float:
        """The SI value of parameter `name` (KeyError when there is none)."""
    def equations(self) -> list[str]:
        """The equations of motion as text, one per coordinate, as `sulky eom` prints them."""
    def with_parameter(self, name: str, value: float) -> Model:
        """A new model with parameter `name` set to `value` (SI); parameters defined from it
        follow. Nothing is derived again. ValueError for an unknown name or a bad value."""
    def with_parameters(self, values: Mapping[str, float]) -> Model:
        """A new model with several parameters set at once."""
    def with_initial(self, values: Mapping[str, Union[float, tuple[float, float]]]) -> Model:
        """A new model starting from {coordinate: value} or {coordinate: (value, rate)}."""
    def matrices(self) -> Matrices:
        """Numeric M, C, K (of the linearisation, for a nonlinear model)."""
    def modes(self) -> Modes:
        """Modes and stability, with the diagnosis of anything unstable or undamped."""
    def equilibrium(self) -> dict[str, Any]:
        """The static equilibrium from the initial positions: positions ({coordinate: SI
        value}), iterations, residual, free, stiff. AnalysisError when there is none."""
    def simulate(
        self,
        t_end: Optional[float] = None,
        *,
        method: Optional[str] = None,
        output_step: Optional[float] = None,
        dt: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        max_steps: Optional[int] = None,
    ) -> Simulation:
        """Simulates from the initial state. Settings not given come from the model's
        `simulate:` block, then the defaults. method: auto, exact, dopri5, ode45, rk4,
        newmark, linear-acceleration, hht, generalized-alpha, rodas4 (fixed-step methods need
        dt). Raises SolverError when the solver fails."""
    def frf(self, input: str, output: str, omega: _Floats) -> npt.NDArray[np.complex128]:
        """The frequency response from `input` to `output` at angular frequencies `omega`
        (rad/s), per unit input amplitude. `output` is a coordinate, `x'`, `x''`, or a
        quantity such as force(NAME)."""
    def sweep(
        self,
        vary: Mapping[str, Union[str, _Floats]],
        metric: Union[str, Sequence[str]],
        *,
        t_end: Optional[float] = None,
        settle: float = 0.0,
        jobs: int = 0,
        method: Optional[str] = None,
        output_step: Optional[float] = None,
        dt: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
    ) -> Sweep:
        """Evaluates metrics over every combination of parameter values (the last parameter
        fastest). A value of `vary` is SI numbers, or a range written as on the command line
        ('linspace(10, 2000, 399)', bare numbers in the parameter's written unit). Metrics:
        'amplitude(theta)', 'peak(abs(theta))', 'rms(x)', ... Time-domain metrics need
        t_end (here or in the model). jobs: threads (0: every core). Ctrl-C stops it
        (KeyboardInterrupt)."""
    def minimize(
        self,
        vary: Mapping[str, Union[str, tuple[float, float]]],
        objective: str,
        *,
        t_end: Optional[float] = None,
        settle: float = 0.0,
        method: Optional[str] = None,
        output_step: Optional[float] = None,
        dt: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
    ) -> Optimum:
        """Minimises one metric over the box `vary`: {'k': (low, high)} in SI, or
        {'k': '20..80'} as on the command line (bare numbers in the parameter's written
        unit). A grid, then Nelder-Mead from its best points."""
    def compare(self, other: Model) -> Comparison:
        """Compares the equations with `other`'s at random states, naming every term that
        differs."""

class Matrices:
    """Numeric M, C and K in coordinate order: M q'' + C q' + K q = F."""

    coordinates: list[str]
    m: npt.NDArray[np.float64]
    c: npt.NDArray[np.float64]
    k: npt.NDArray[np.float64]
    notes: list[str]
    @property
    def linearised_at(self) -> Optional[dict[str, tuple[float, float]]]:
        """{coordinate: (value, rate)} of the linearisation; None for a linear model."""

class Modes:
    """Modes and stability. freq_hz, damping_ratio and the columns of shapes belong to the
    oscillating modes, lowest first; eigenvalues holds every finite eigenvalue."""

    eigenvalues: npt.NDArray[np.complex128]
    freq_hz: npt.NDArray[np.float64]
    damping_ratio: npt.NDArray[np.float64]
    shapes: npt.NDArray[np.complex128]
    stable: bool
    @property
    def modes(self) -> list[dict[str, Any]]:
        """Every mode: class, eigenvalue, natural_frequency, freq_hz, damping_ratio,
        growth_rate, doubling_time, multiplicity, shape."""
    @property
    def diagnosis(self) -> list[dict[str, Any]]:
        """Findings, most serious first: severity, message, components, coordinates."""
    def to_text(self) -> str:
        """The report `sulky modes` prints."""

class Simulation:
    """A simulated trajectory: time and, per coordinate x, the columns x and x'."""

    time: npt.NDArray[np.float64]
    columns: list[str]
    method: str
    notes: list[str]
    @property
    def stats(self) -> dict[str, int]:
        """steps, rejected, rhs_evaluations, jacobian_evaluations, factorisations,
        newton_iterations."""
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...
    def to_pandas(self) -> Any:
        """A pandas DataFrame: t, then every column (needs pandas)."""

class Sweep:
    """Per case: the parameter values (SI) and the metrics; NaN where a case failed."""

    parameters: list[str]
    metrics: list[str]
    errors: list[tuple[int, str]]
    path: str
    notes: list[str]
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...
    def to_pandas(self) -> Any:
        """A pandas DataFrame: a column per parameter, then per metric (needs pandas)."""

class Comparison:
    """How one model's equations compare with another's."""

    @property
    def equivalent(self) -> bool: ...
    @property
    def states(self) -> int: ...
    @property
    def max_difference(self) -> float: ...
    @property
    def row_by_row(self) -> bool: ...
    @property
    def differences(self) -> list[dict[str, Any]]:
        """coordinate, variable, values (this model's, the other's), terms."""
    def __bool__(self) -> bool: ...

class Optimum:
    """The result of Model.minimize."""

    @property
    def best(self) -> dict[str, float]: ...
    @property
    def value(self) -> float: ...
    @property
    def sides(self) -> list[str]: ...
    @property
    def converged(self) -> bool: ...
    @property
    def evaluations(self) -> int: ...

def analyse_json(
    path: _Path,
    columns: list[str],
    time: Optional[str],
    sheet: Optional[str],
    scale: str,
    band: Optional[tuple[float, float]],
    harmonics: int,
    window: str,
) -> str: ...
