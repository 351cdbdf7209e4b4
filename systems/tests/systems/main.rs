//! The tests of `lie-systems`, one binary (one link of the dependency
//! tree): the systems' properties (and spec systems), steering, optimal
//! steering, planning, the Riccati equation, reliability and the fuzzer.

mod fuzz;
mod interrupt;
mod optimal;
mod planning;
mod reliability;
mod riccati;
mod steering;
mod systems_properties;
mod vehicles;
