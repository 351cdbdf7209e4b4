//! Writes a stored atlas of extremals of the chained form, the Rust
//! source `systems/src/optimal/atlas/chainedN.rs`, to standard output
//! (`N` = 4 by default, or 5; the goals and seed of
//! `lie_systems::CHAINED_ATLASES`):
//!
//! ```text
//! cargo run --release -p lie-systems --example chained_atlas -- 4 > systems/src/optimal/atlas/chained4.rs
//! cargo run --release -p lie-systems --example chained_atlas -- 5 > systems/src/optimal/atlas/chained5.rs
//! ```

use lie_systems::{CHAINED_ATLASES, chained_atlas};

/// A list of numbers as a Rust slice literal, nine significant digits.
fn slice(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.8e}")).collect();
    format!("&[{}]", items.join(", "))
}

fn main() {
    let n: usize = match std::env::args().nth(1).map(|a| a.parse()) {
        None => 4,
        Some(Ok(n)) => n,
        Some(Err(e)) => {
            eprintln!("chained_atlas: the coordinates: {e}");
            std::process::exit(2);
        }
    };
    let Some(&(_, count, seed)) = CHAINED_ATLASES.iter().find(|a| a.0 == n) else {
        eprintln!("chained_atlas: no stored table of {n} coordinates");
        std::process::exit(2);
    };
    let table = chained_atlas(n, count, seed, |i| {
        if i % 500 == 0 {
            eprintln!("goal {i}");
        }
    });
    let (entries, missed) = match table {
        Ok(t) => t,
        Err(e) => {
            eprintln!("chained_atlas: {e}");
            std::process::exit(1);
        }
    };
    println!("//! The stored atlas of extremals of `chained:{n}` (@generated: do not edit).");
    println!("//!");
    println!("//! Written by `cargo run --release -p lie-systems --example chained_atlas -- {n}`,");
    println!(
        "//! `lie_systems::chained_atlas({n}, {count}, {seed:#x})`: {} entries,",
        entries.len()
    );
    println!("//! the goals {missed:?} left out (the search found no extremal to them).");
    println!();
    println!("/// `(goal, costates)` per entry: a goal of unit homogeneous norm and the");
    println!("/// initial costates of the extremals to it from the origin over `[0, 1]`,");
    println!("/// cheapest first.");
    println!("#[rustfmt::skip]");
    println!("pub(super) const ENTRIES: &[(&[f64], &[&[f64]])] = &[");
    for e in &entries {
        let costates: Vec<String> = e.costates.iter().map(|p| slice(p)).collect();
        println!("    ({}, &[{}]),", slice(&e.goal), costates.join(", "));
    }
    println!("];");
}
