//! Type-level algebras: one zero-sized type per named algebra.
//!
//! Typed APIs in later crates are generic over a [`NamedAlgebra`] so that
//! dimensions are compile-time constants (`SVector<f64, { A::DIM }>`-style
//! code in the group and system crates) while the structure constants are
//! still computed — once — by the exact engine: [`NamedAlgebra::algebra`]
//! builds and validates the algebra on first use and returns the same
//! `&'static` value afterwards.
//!
//! [`named_algebra!`](crate::named_algebra) declares such a type.
//!
//! # Examples
//!
//! ```
//! use lie_core::{NamedAlgebra, RigidBodyAlgebra, ChainedAlgebra};
//!
//! assert_eq!(RigidBodyAlgebra::DIM, 4);
//! assert_eq!(RigidBodyAlgebra::algebra().step(), Some(3));
//! assert!(std::ptr::eq(RigidBodyAlgebra::algebra(), RigidBodyAlgebra::algebra()));
//! assert_eq!(ChainedAlgebra::<6>::algebra().step(), Some(5));
//!
//! lie_core::named_algebra! {
//!     /// `aff(1)` once more, under another type.
//!     pub struct MyAffine = "aff1", dim 2;
//! }
//! assert_eq!(MyAffine::algebra().dim(), 2);
//! ```

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

use crate::LieAlgebra;

/// A zero-sized type standing for one validated Lie algebra.
pub trait NamedAlgebra: Copy + Default + Send + Sync + 'static {
    /// The dimension.
    const DIM: usize;
    /// The algebra, built and validated on first use.
    fn algebra() -> &'static LieAlgebra;
}

/// Declares a zero-sized [`NamedAlgebra`] for a catalogue name:
/// `named_algebra! { /// docs
/// pub struct T = "catalogue-name", dim N; }`.
///
/// The first call of `T::algebra()` builds the algebra with
/// [`catalogue::by_name`](crate::catalogue::by_name) and checks its
/// dimension against `N`.
#[macro_export]
macro_rules! named_algebra {
    ($(#[$meta:meta])* $vis:vis struct $ty:ident = $name:literal, dim $dim:literal;) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
        $vis struct $ty;

        impl $crate::NamedAlgebra for $ty {
            const DIM: usize = $dim;
            fn algebra() -> &'static $crate::LieAlgebra {
                static CELL: ::std::sync::OnceLock<$crate::LieAlgebra> = ::std::sync::OnceLock::new();
                CELL.get_or_init(|| {
                    let g = $crate::catalogue::by_name($name)
                        .expect(concat!("catalogue algebra ", $name, " is valid"));
                    assert_eq!(g.dim(), $dim, concat!("dimension of ", $name));
                    g
                })
            }
        }
    };
}

named_algebra! {
    /// `h(3)`, the Heisenberg algebra (`heisenberg`).
    pub struct HeisenbergAlgebra = "heisenberg", dim 3;
}
named_algebra! {
    /// `g_4` of the planar rigid body with two oscillators (`rigid-body`).
    pub struct RigidBodyAlgebra = "rigid-body", dim 4;
}
named_algebra! {
    /// `\bar g_4` of the kinematic car in chained form (`kinematic-car`).
    pub struct KinematicCarAlgebra = "kinematic-car", dim 4;
}
named_algebra! {
    /// `se(2)` (`se2`).
    pub struct Se2Algebra = "se2", dim 3;
}
named_algebra! {
    /// `so(3)` (`so3`).
    pub struct So3Algebra = "so3", dim 3;
}
named_algebra! {
    /// `sl(2,R)` (`sl2`).
    pub struct Sl2Algebra = "sl2", dim 3;
}
named_algebra! {
    /// `aff(1)` (`aff1`).
    pub struct Aff1Algebra = "aff1", dim 2;
}

/// The chained-form algebra `chained:N` as a type (`N >= 3`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ChainedAlgebra<const N: usize>;

impl<const N: usize> NamedAlgebra for ChainedAlgebra<N> {
    const DIM: usize = N;
    /// # Panics
    ///
    /// If `N < 3` (the chained form needs three coordinates).
    fn algebra() -> &'static LieAlgebra {
        static CELLS: OnceLock<Mutex<HashMap<usize, &'static LieAlgebra>>> = OnceLock::new();
        let mut map = CELLS
            .get_or_init(|| Mutex::new(HashMap::new()))
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        map.entry(N).or_insert_with(|| {
            let g = crate::catalogue::chained(N).expect("ChainedAlgebra<N> needs N >= 3");
            Box::leak(Box::new(g))
        })
    }
}
