"""Type stubs of the extension module ``liesys._liesys`` (re-exported by ``liesys``)."""

import os
from fractions import Fraction
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Number = Union[int, float, Fraction, str]
Element = Union[str, Mapping[str, Number], Sequence[Number]]
NameOrPath = Union[str, "os.PathLike[str]"]

class LieError(Exception):
    """The base class of every error of liesys; the message is the library's."""

class SpecError(LieError):
    """A spec file, expression, name, order, controls document or scene that does not parse or is not valid."""

class DomainError(LieError):
    """A state or group element outside the domain, or a value that is not finite."""

class DimensionError(LieError):
    """A vector, matrix or list of the wrong length or shape."""

class NotClosingError(LieError):
    """Input fields that do not close on a finite-dimensional Lie algebra."""

class NoSolutionError(LieError):
    """No exact solution, law or steering exists (or was found) for this input."""

class ParameterError(LieError):
    """A parameter out of its range."""

class IntegrationError(LieError):
    """A numeric integration that failed."""

class NotAvailableError(LieError):
    """A capability this build of the library does not have."""

class Algebra:
    """A finite-dimensional real Lie algebra given by exact structure constants over Q.

    Elements are an expression in the basis names (``"2*a1 - a3/2"``), a dict
    basis-name -> number, or a sequence of ``dim`` numbers. Results are dicts
    basis-name -> ``Fraction`` (zero coefficients left out).
    """

    @property
    def name(self) -> str:
        """The algebra's name."""
    @property
    def dim(self) -> int:
        """The dimension ``n``."""
    @property
    def basis(self) -> List[str]:
        """The basis names ``a_1..a_n``, in order."""
    def element(self, x: Element) -> Dict[str, Fraction]:
        """An element (expression, dict or sequence) as a dict basis-name -> Fraction."""
    def bracket(self, a: Element, b: Element) -> Dict[str, Fraction]:
        """The bracket ``[a, b]`` as a dict basis-name -> Fraction."""
    @property
    def brackets(self) -> List[Dict[str, str]]:
        """The non-zero brackets ``[a_i, a_j]``, ``i < j``: dicts ``left``, ``right``, ``value``."""
    @property
    def is_nilpotent(self) -> bool:
        """Whether the algebra is nilpotent."""
    @property
    def is_solvable(self) -> bool:
        """Whether the algebra is solvable."""
    @property
    def step(self) -> Optional[int]:
        """The nilpotency step, ``None`` if not nilpotent."""
    def center(self) -> List[Dict[str, Fraction]]:
        """A basis of the centre."""
    @property
    def lower_central_series(self) -> List[int]:
        """Dimensions of the lower central series ``g_1 = g``, ``g_(k+1) = [g, g_k]``."""
    @property
    def derived_series(self) -> List[int]:
        """Dimensions of the derived series ``g^(0) = g``, ``g^(k+1) = [g^(k), g^(k)]``."""
    @property
    def upper_central_series(self) -> List[int]:
        """Dimensions of the upper central series."""
    def killing_form(self) -> List[List[Fraction]]:
        """The Killing form ``B(a_i, a_j) = tr(ad a_i ad a_j)``."""
    def ad(self, x: Element) -> List[List[Fraction]]:
        """The matrix of ``ad(x)``: column ``j`` holds ``[x, a_j]``."""

class Group:
    """A Lie group in coordinates of the first or second kind.

    Every method takes one element, shape ``(n,)``, or a batch, shape
    ``(m, n)``, and returns the same shape (``adjoint`` and the trivialised
    derivatives: ``(n, n)`` or ``(m, n, n)``).
    """

    @property
    def dim(self) -> int:
        """The dimension ``n``."""
    @property
    def algebra(self) -> Algebra:
        """The Lie algebra."""
    @property
    def coords(self) -> str:
        """``"first"`` or ``"second"``."""
    @property
    def order(self) -> List[str]:
        """The order of the product of exponentials, as basis names."""
    @property
    def is_exact(self) -> bool:
        """Whether the laws are the exact polynomial ones (a nilpotent algebra)."""
    def identity(self) -> FloatArray:
        """The identity, shape ``(n,)``."""
    def compose(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """The product ``x y``; one of ``x``, ``y`` may be one element against a batch."""
    def inverse(self, x: ArrayLike) -> FloatArray:
        """The inverse ``x^-1``."""
    def exp(self, v: ArrayLike) -> FloatArray:
        """The coordinates of ``exp(sum v_i a_i)``."""
    def log(self, x: ArrayLike) -> FloatArray:
        """The algebra element ``v`` with ``exp(v) = x`` (``DomainError`` where undefined)."""
    def adjoint(self, x: ArrayLike) -> FloatArray:
        """``Ad(x)``: column ``j`` is ``Ad(x) a_j``."""
    def right_trivialized(self, x: ArrayLike) -> FloatArray:
        """``R(x)`` with ``g' g^-1 = sum_i (R(x) x')_i a_i``."""
    def left_trivialized(self, x: ArrayLike) -> FloatArray:
        """``L(x)`` with ``g^-1 g' = sum_i (L(x) x')_i a_i``."""
    def law(self) -> Dict[str, Any]:
        """The exact laws as strings, the content of ``lie group --json`` (``NoSolutionError`` if not nilpotent)."""

class Controls:
    """Piecewise controls: segments of constant, polynomial or Fourier inputs.

    ``Controls(doc)`` reads a controls document (dict or JSON text).
    """

    def __init__(self, doc: Union[Mapping[str, Any], str]) -> None: ...
    @classmethod
    def constant(cls, pieces: Sequence[Tuple[float, Sequence[float]]]) -> "Controls":
        """Piecewise-constant controls from ``(duration, [u1, u2, ...])`` pairs."""
    @classmethod
    def polynomial(cls, pieces: Sequence[Tuple[float, Sequence[Sequence[float]]]]) -> "Controls":
        """Piecewise-polynomial controls: ``coefficients[k][d]`` multiplies ``s^d`` in input ``k``."""
    def to_dict(self) -> Dict[str, Any]:
        """The controls document as a dict."""
    def to_json(self) -> str:
        """The controls document as JSON text."""
    def sample(self, t: Union[float, ArrayLike]) -> FloatArray:
        """The inputs at ``t``: ``(k,)`` for a number, ``(len(t), k)`` for an array of times."""
    @property
    def total_time(self) -> float:
        """The total duration."""
    @property
    def arity(self) -> int:
        """The number of inputs."""
    @property
    def n_segments(self) -> int:
        """The number of segments."""
    @property
    def breakpoints(self) -> List[float]:
        """``0 = t_0 < t_1 < ... < t_k = total_time``."""
    @property
    def inputs(self) -> Optional[str]:
        """``"chained"``, ``"physical"`` or ``None``."""
    @property
    def degree(self) -> Optional[int]:
        """The largest polynomial degree, ``None`` with a Fourier input."""
    def __eq__(self, other: object) -> bool: ...

ControlsLike = Union[Controls, Mapping[str, Any], str]

class System:
    """A control system ``x' = f(x, u)`` with named states, inputs and a domain."""

    @property
    def name(self) -> str:
        """The name (as on the command line)."""
    @property
    def state_names(self) -> List[str]:
        """The state coordinate names."""
    @property
    def input_names(self) -> List[str]:
        """The (physical) input names."""
    @property
    def dim(self) -> int:
        """The number of states ``n``."""
    @property
    def domain(self) -> str:
        """The domain, in words."""
    def rhs(self, x: ArrayLike, u: ArrayLike) -> FloatArray:
        """``f(x, u)``, vectorised over the leading axis."""
    def simulate(
        self,
        x0: ArrayLike,
        controls: ControlsLike,
        method: str = "exact",
        samples: int = 100,
        inputs: Optional[str] = None,
        rtol: float = 1e-12,
    ) -> Tuple[FloatArray, FloatArray]:
        """``(t, x)``: shapes ``(samples + 1,)`` and ``(samples + 1, n)``."""
    def simulate_batch(
        self,
        x0s: ArrayLike,
        controls_list: Union[ControlsLike, Sequence[ControlsLike]],
        method: str = "exact",
        inputs: Optional[str] = None,
        rtol: float = 1e-12,
    ) -> FloatArray:
        """The final states, shape ``(m, n)``, in parallel with the GIL released."""
    def steer(
        self,
        x_from: ArrayLike,
        x_to: ArrayLike,
        optimal: bool = False,
        bound: Optional[float] = None,
        horizon: Optional[float] = None,
        inputs: Optional[str] = None,
        exhaustive: bool = False,
        atlas: bool = True,
    ) -> Controls:
        """Exact steering (``bound`` caps every input); ``inputs="physical"``: the controls in the physical inputs of a system with a ``lie_form`` (the car), through its feedback; ``optimal=True``: the minimum-energy controls on ``[0, horizon]`` (default 1); ``exhaustive=True`` (with ``optimal``): every start of the shooting on every lift, the cheapest kept; ``atlas=False`` (with ``optimal``): the shooting of a chained-form system not started from the stored atlas of extremals."""

def algebra(name_or_spec_path: NameOrPath) -> Algebra:
    """The Lie algebra of a built-in name or a TOML spec file."""

def group(name_or_spec: NameOrPath, coords: str = "first", order: Optional[Sequence[str]] = None) -> Group:
    """The group of an algebra in coordinates of the first or second kind."""

def system(name_or_spec_path: NameOrPath, **params: Any) -> System:
    """The control system of a name (``wheelbase=`` for the kinematic car) or of a spec file (its parameters as keywords, or ``params={...}``)."""

def wei_norman(
    name_or_spec: NameOrPath,
    order: Optional[Sequence[str]] = None,
    inputs: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """The Wei-Norman system, the content of ``lie wei-norman --json``."""

def reduce(
    name_or_spec: NameOrPath,
    subgroup: Sequence[str],
    coords: str = "first",
    inputs: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """The reduction theorem, the content of ``lie reduce --json``."""

def plan(
    scene: Union[Mapping[str, Any], str, "os.PathLike[str]"],
    seed: int = 0,
    max_iterations: Optional[int] = None,
) -> Dict[str, Any]:
    """A parking plan, the content of ``lie plan --json``; ``controls`` a Controls, ``path`` an array ``(k, n)`` (the scene's vehicle: the car, or its ``vehicle`` field); ``max_iterations`` defaults to the planner's (as ``lie plan``)."""
