//! `lie wei-norman ALGEBRA [--order ...] [--inputs ...] [--json]`.

use serde::Serialize;

use lie_reduction::{ClosedFormWeiNorman, Propagator, WeiNorman};

use crate::{CliError, emit, print_json};

/// Arguments of `lie wei-norman`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A built-in algebra name or a TOML spec file (nilpotent): its basis,
    /// or the algebra of its `[system]` (the closure of the fields, or of
    /// the `lie_form` fields).
    pub algebra: String,
    /// The order of the factorisation g = prod exp(-v_a a_a), as basis
    /// names (default: basis order; `auto` for an adapted order).
    #[arg(long, value_delimiter = ',')]
    pub order: Option<Vec<String>>,
    /// The basis elements with non-zero controls b_a (default: all).
    #[arg(long, value_delimiter = ',')]
    pub inputs: Option<Vec<String>>,
    /// A value for a parameter of a spec system, e.g. `--param l=1/2`
    /// (repeatable; overrides the spec's value).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// Print JSON: order, equations, quadratures (and solution: the closed
    /// form for piecewise-constant controls).
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Output {
    algebra: String,
    order: Vec<String>,
    inputs: Vec<String>,
    equations: Vec<String>,
    quadratures: bool,
    integration_order: Option<Vec<String>>,
    /// `v(s)` over a segment of constant controls `c<a>_0` from `v = w`.
    solution: Option<Vec<String>>,
}

/// `exp(-v1*a1) exp(-v2*a2) ...` in the product order.
fn factorisation(g: &lie_core::LieAlgebra, order: &[usize]) -> String {
    order
        .iter()
        .map(|&i| format!("exp(-v{}*{})", i + 1, g.basis()[i]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A comma list of basis names, trimmed.
pub fn name_list(list: &[String]) -> Vec<&str> {
    list.iter().map(|s| s.trim()).collect()
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let g = crate::closure_cmd::algebra_of(&args.algebra, &args.params, !args.json)?;
    if !g.is_nilpotent() {
        return closed_form(args, &g);
    }
    let (progress, bar) = crate::interrupt::progress("deriving Wei-Norman", !args.json);
    let mut builder = WeiNorman::builder(&g).progress(&progress);
    if let Some(inputs) = &args.inputs {
        builder = builder.inputs(&name_list(inputs));
    }
    builder = match &args.order {
        Some(o) if o.len() == 1 && o[0] == "auto" => builder.adapted_order(),
        Some(o) => builder.order(&name_list(o)),
        None => builder,
    };
    let wn = builder.build()?;
    drop(bar);
    let names = |idx: &[usize]| {
        idx.iter()
            .map(|&i| g.basis()[i].clone())
            .collect::<Vec<_>>()
    };
    progress.check().map_err(|_| CliError::Interrupted)?;
    let solution = Propagator::new(&wn, 0)
        .ok()
        .map(|p| p.closed_form().iter().map(|q| q.to_string()).collect());
    let out = Output {
        algebra: g.name().to_string(),
        order: names(wn.order()),
        inputs: names(wn.inputs()),
        equations: wn.equations().iter().map(|p| p.to_string()).collect(),
        quadratures: wn.quadratures(),
        integration_order: wn.quadrature_sequence().ok().map(|o| names(&o)),
        solution,
    };
    if args.json {
        return print_json(&out);
    }
    let mut s = format!(
        "Wei-Norman system of {}: g(t) = {}, v(0) = 0\n",
        out.algebra,
        factorisation(&g, wn.order())
    );
    s += &format!("controls b_a on: {}\n", out.inputs.join(", "));
    for (k, e) in out.equations.iter().enumerate() {
        s += &format!("  v{}' = {e}\n", k + 1);
    }
    s += &format!(
        "integrable by quadratures in this order: {}\n",
        if out.quadratures { "yes" } else { "no" }
    );
    if let Some(sol) = &out.solution {
        s += "closed form over a segment of constant controls c<a>_0, from v = w, local time s:\n";
        for (k, e) in sol.iter().enumerate() {
            s += &format!("  v{}(s) = {e}\n", k + 1);
        }
    }
    emit(&s)
}

#[derive(Serialize)]
struct ClosedOutput {
    algebra: String,
    order: Vec<String>,
    inputs: Vec<String>,
    equations: Vec<String>,
    quadratures: bool,
    /// The variables in the order the quadratures find them (empty if the
    /// system is not integrable by quadratures).
    quadrature_sequence: Vec<String>,
    /// `det M(v)`: the chart is singular where it vanishes (`1` if never).
    denominator: String,
}

/// The closed-form system of a non-nilpotent algebra (exp, sin, cos).
fn closed_form(args: &Args, g: &lie_core::LieAlgebra) -> Result<(), CliError> {
    let mut builder = ClosedFormWeiNorman::builder(g);
    if let Some(inputs) = &args.inputs {
        builder = builder.inputs(&name_list(inputs));
    }
    if let Some(order) = &args.order {
        builder = builder.order(&name_list(order));
    }
    let wn = builder.build()?;
    let names = |idx: &[usize]| {
        idx.iter()
            .map(|&i| g.basis()[i].clone())
            .collect::<Vec<_>>()
    };
    let out = ClosedOutput {
        algebra: g.name().to_string(),
        order: names(wn.order()),
        inputs: names(wn.inputs()),
        equations: wn.equation_strings(),
        quadratures: wn.quadratures(),
        quadrature_sequence: wn
            .quadrature_sequence()
            .map(|seq| seq.iter().map(|k| format!("v{}", k + 1)).collect())
            .unwrap_or_default(),
        denominator: wn.denominator().to_string(),
    };
    if args.json {
        return print_json(&out);
    }
    let mut s = format!(
        "Wei-Norman system of {} (closed form): g(t) = {}, v(0) = 0\n",
        out.algebra,
        factorisation(g, wn.order())
    );
    for (k, e) in out.equations.iter().enumerate() {
        s += &format!("  v{}' = {e}\n", k + 1);
    }
    if out.denominator != "1" {
        s += &format!("  the chart is singular where {} = 0\n", out.denominator);
    }
    s += &match wn.quadrature_sequence() {
        Ok(_) => format!(
            "integrable by quadratures in this order: yes ({}; each v_k' = alpha v_k + beta in the ones before it); for constant controls the solution is an exponential polynomial in t\n",
            out.quadrature_sequence.join(", then ")
        ),
        Err(e) => format!("integrable by quadratures in this order: no ({e})\n"),
    };
    emit(&s)
}
