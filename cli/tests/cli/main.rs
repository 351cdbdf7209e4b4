//! The tests of the `lie` command line, one binary (one link of the
//! dependency tree): every command's output and contract, and hostile input.

mod charts;
mod commands;
mod hostile;
mod vehicles;
