//! `lie group ALGEBRA --coords first|second [--order ...] [--json]`.

use serde::Serialize;

use lie_groups::{Coordinates, ExactGroup};

use crate::{CliError, emit, print_json};

/// Arguments of `lie group`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A built-in algebra name or a TOML spec file (must be nilpotent for
    /// exact laws): its basis, or the algebra of its `[system]` (the
    /// closure of the fields, or of the `lie_form` fields).
    pub algebra: String,
    /// Coordinates of the first kind (exp of a sum) or of the second kind
    /// (product of exponentials, in the written order).
    #[arg(long, value_enum, default_value = "first")]
    pub coords: Kind,
    /// The order of the second-kind product, as basis names, e.g.
    /// `a3,a1,a2,a4` (default: basis order).
    #[arg(long, value_delimiter = ',')]
    pub order: Option<Vec<String>>,
    /// A value for a parameter of a spec system, e.g. `--param l=1/2`
    /// (repeatable; overrides the spec's value).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// Print JSON: product, inverse, adjoint, right_trivialized (and
    /// left_trivialized, to_first_kind, from_first_kind).
    #[arg(long)]
    pub json: bool,
}

/// The kind of coordinates.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `g = exp(sum x_i a_i)`.
    First,
    /// `g = exp(x_1 a_1) ... exp(x_n a_n)`.
    Second,
}

#[derive(Serialize)]
struct Output {
    algebra: String,
    coords: &'static str,
    order: Vec<String>,
    product: Vec<String>,
    inverse: Vec<String>,
    adjoint: Vec<Vec<String>>,
    right_trivialized: Vec<Vec<String>>,
    left_trivialized: Vec<Vec<String>>,
    to_first_kind: Vec<String>,
    from_first_kind: Vec<String>,
}

fn strings(v: &[lie_core::Poly]) -> Vec<String> {
    v.iter().map(|p| p.to_string()).collect()
}

fn matrix(m: &[Vec<lie_core::Poly>]) -> Vec<Vec<String>> {
    m.iter().map(|r| strings(r)).collect()
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let g = crate::closure_cmd::algebra_of(&args.algebra, &args.params, !args.json)?;
    let coords = match (args.coords, &args.order) {
        (Kind::First, Some(_)) => {
            return Err(CliError::Usage(
                "--order only applies to --coords second".into(),
            ));
        }
        (Kind::First, None) => Coordinates::First,
        (Kind::Second, None) => Coordinates::second(g.dim()),
        (Kind::Second, Some(names)) => {
            let names: Vec<&str> = names.iter().map(|s| s.trim()).collect();
            Coordinates::second_from_names(&g, &names)?
        }
    };
    let (progress, bar) = crate::interrupt::progress("deriving group laws", !args.json);
    let group = ExactGroup::with_progress(&g, coords, &progress)?;
    drop(bar);
    group.check_dense_matrices()?;
    let (progress, bar) = crate::interrupt::progress("deriving Ad, R and L", !args.json);
    group.derive_matrices(&progress)?;
    drop(bar);
    let order: Vec<String> = group
        .coordinates()
        .order(g.dim())
        .iter()
        .map(|&i| g.basis()[i].clone())
        .collect();
    let out = Output {
        algebra: g.name().to_string(),
        coords: group.coordinates().kind_name(),
        order,
        product: strings(group.compose_law()),
        inverse: strings(group.inverse_law()),
        adjoint: matrix(group.adjoint_law()),
        right_trivialized: matrix(group.right_trivialized_law()),
        left_trivialized: matrix(group.left_trivialized_law()),
        to_first_kind: strings(group.to_first_kind()),
        from_first_kind: strings(group.from_first_kind()),
    };
    if args.json {
        return print_json(&out);
    }
    let n = g.dim();
    let mut s = String::new();
    let element = match group.coordinates() {
        Coordinates::First => format!(
            "exp({})",
            (1..=n)
                .map(|i| format!("x{i}*{}", g.basis()[i - 1]))
                .collect::<Vec<_>>()
                .join(" + ")
        ),
        Coordinates::Second { order } => order
            .iter()
            .map(|&i| format!("exp(x{}*{})", i + 1, g.basis()[i]))
            .collect::<Vec<_>>()
            .join(" "),
    };
    s += &format!(
        "group of {} in coordinates of the {} kind: g(x) = {element}\n",
        out.algebra, out.coords
    );
    s += "product:\n";
    for (i, p) in out.product.iter().enumerate() {
        s += &format!("  (x*y)_{} = {p}\n", i + 1);
    }
    s += "inverse:\n";
    for (i, p) in out.inverse.iter().enumerate() {
        s += &format!("  (x^-1)_{} = {p}\n", i + 1);
    }
    let show = |title: &str, m: &[Vec<String>], s: &mut String| {
        *s += &format!("{title}:\n");
        for row in m {
            *s += &format!("  [{}]\n", row.join(", "));
        }
    };
    show("Ad(x) (column j = Ad(x) a_j)", &out.adjoint, &mut s);
    show(
        "right-trivialised derivative R(x), g' g^-1 = R(x) x'",
        &out.right_trivialized,
        &mut s,
    );
    show(
        "left-trivialised derivative L(x), g^-1 g' = L(x) x'",
        &out.left_trivialized,
        &mut s,
    );
    emit(&s)
}
