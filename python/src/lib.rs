//! # liesys: the lie-systems workspace from Python
//!
//! The extension module `liesys._liesys` of the Python package `liesys`
//! (distribution `lie-systems`), built by maturin with PyO3 (stable ABI,
//! Python >= 3.9): `pip install ./python`. It is a thin layer over the
//! library crates: arguments come in as Python objects and NumPy
//! `float64` arrays, go to the same library calls as the `lie` command
//! line, and come back as arrays, `fractions.Fraction`s and dicts with the
//! fields of the command-line JSON. No mathematics lives here.
//!
//! ## Start here
//!
//! | I want to … (in Python) | start at … (the Rust side) |
//! |---|---|
//! | analyse a Lie algebra: brackets, series, centre, nilpotency | `liesys.algebra` (`src/algebra.rs`) → `Algebra` |
//! | evaluate group laws, vectorised; print the exact laws | `liesys.group` (`src/group.rs`) → `Group` |
//! | simulate, batch-simulate (rayon, GIL released), steer a system | `liesys.system` (`src/system.rs`) → `System` |
//! | read, build, sample or write controls | `liesys.Controls` (`src/controls.rs`) |
//! | the Wei–Norman system, the reduction theorem | `liesys.wei_norman`, `liesys.reduce` (`src/reports.rs`) |
//! | plan a parking manoeuvre among obstacles | `liesys.plan` (`src/reports.rs`) |
//! | catch an error by what went wrong | `liesys.LieError` and its subclasses (`src/errors.rs`) |
//!
//! ## Arrays
//!
//! Group and system calls take one vector, shape `(n,)`, or a batch,
//! shape `(m, n)` (vectorised over the leading axis), and return the same
//! shape; anything `numpy.asarray` reads as numbers is accepted. Values
//! that are not finite are refused (`DomainError`), never propagated.

mod algebra;
mod controls;
mod convert;
mod errors;
mod group;
mod reports;
mod system;

/// Lie systems and geometric control from Python: exact Lie algebras,
/// group laws in coordinates of the first and second kind, Wei–Norman,
/// the reduction theorem, simulation, exact steering and motion planning,
/// with NumPy arrays.
#[pyo3::pymodule]
mod _liesys {
    #[pymodule_export]
    use crate::algebra::{Algebra, algebra};
    #[pymodule_export]
    use crate::controls::Controls;
    #[pymodule_export]
    use crate::errors::{
        DimensionError, DomainError, IntegrationError, LieError, NoSolutionError,
        NotAvailableError, NotClosingError, ParameterError, SpecError,
    };
    #[pymodule_export]
    use crate::group::{Group, group};
    #[pymodule_export]
    use crate::reports::{plan, reduce, wei_norman};
    #[pymodule_export]
    use crate::system::{System, system};
}
