"""liesys: Lie systems and geometric control from Python.

The lie-systems workspace (Rust) from Python, with NumPy ``float64``
arrays in and out. The same library calls as the ``lie`` command line:

- ``algebra(name_or_spec_path)`` -> :class:`Algebra` (exact brackets as
  ``fractions.Fraction``, series, centre, nilpotency, step);
- ``group(name_or_spec, coords="first"|"second", order=None)`` ->
  :class:`Group` (``compose``, ``inverse``, ``exp``, ``log``, ``adjoint``,
  vectorised over the leading axis; ``law()`` the exact formulas);
- ``system(name, **params)`` -> :class:`System` (``simulate``,
  ``simulate_batch`` in parallel with the GIL released, ``steer``,
  ``rhs``);
- :class:`Controls` (the controls document, ``Controls.constant``,
  ``sample``, ``to_dict``);
- ``wei_norman(...)``, ``reduce(...)``, ``plan(...)``: the content of
  ``lie wei-norman --json``, ``lie reduce --json``, ``lie plan --json``.

Errors are :class:`LieError` subclasses carrying the library's message:
:class:`SpecError`, :class:`DomainError`, :class:`DimensionError`,
:class:`NotClosingError`, :class:`NoSolutionError`,
:class:`ParameterError`, :class:`IntegrationError`,
:class:`NotAvailableError`.
"""

from ._liesys import (
    Algebra,
    Controls,
    DimensionError,
    DomainError,
    Group,
    IntegrationError,
    LieError,
    NoSolutionError,
    NotAvailableError,
    NotClosingError,
    ParameterError,
    SpecError,
    System,
    algebra,
    group,
    plan,
    reduce,
    system,
    wei_norman,
)

__all__ = [
    "Algebra",
    "Controls",
    "DimensionError",
    "DomainError",
    "Group",
    "IntegrationError",
    "LieError",
    "NoSolutionError",
    "NotAvailableError",
    "NotClosingError",
    "ParameterError",
    "SpecError",
    "System",
    "algebra",
    "group",
    "plan",
    "reduce",
    "system",
    "wei_norman",
]
