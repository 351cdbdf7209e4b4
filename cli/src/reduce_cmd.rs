//! `lie reduce ALGEBRA --subgroup a4[,..] [--coords first|second] [--inputs ...] [--json]`.

use serde::Serialize;

use lie_groups::Coordinates;
use lie_reduction::Reduction;

use crate::group_cmd::Kind;
use crate::wei_norman_cmd::name_list;
use crate::{CliError, emit, print_json};

/// Arguments of `lie reduce`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A built-in algebra name or a TOML spec file (nilpotent): its basis,
    /// or the algebra of its `[system]` (the closure of the fields, or of
    /// the `lie_form` fields).
    pub algebra: String,
    /// The basis elements spanning the subalgebra h of the subgroup H.
    #[arg(long, value_delimiter = ',', required = true)]
    pub subgroup: Vec<String>,
    /// Coordinates on G (and on G/H and H).
    #[arg(long, value_enum, default_value = "first")]
    pub coords: Kind,
    /// The basis elements with non-zero controls b_a (default: all).
    #[arg(long, value_delimiter = ',')]
    pub inputs: Option<Vec<String>>,
    /// A value for a parameter of a spec system, e.g. `--param l=1/2`
    /// (repeatable; overrides the spec's value).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// Print JSON: quotient_coordinates, action, fundamental_fields,
    /// quotient_system, subgroup_coordinates, subgroup_system.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Output {
    algebra: String,
    coords: &'static str,
    subgroup: Vec<String>,
    complement: Vec<String>,
    quotient_coordinates: Vec<String>,
    action: Vec<String>,
    fundamental_fields: Vec<Vec<String>>,
    quotient_system: Vec<String>,
    subgroup_coordinates: Vec<String>,
    subgroup_system: Vec<String>,
    /// `y(x)` and `z(x)` of the factorisation `g = g1(y) h(z)`.
    factorisation_y: Vec<String>,
    factorisation_z: Vec<String>,
}

fn strings(v: &[lie_core::Poly]) -> Vec<String> {
    v.iter().map(|p| p.to_string()).collect()
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let g = crate::closure_cmd::algebra_of(&args.algebra, &args.params, !args.json)?;
    let coords = match args.coords {
        Kind::First => Coordinates::First,
        Kind::Second => Coordinates::second(g.dim()),
    };
    let mut builder = Reduction::builder(&g)
        .subgroup(&name_list(&args.subgroup))
        .coordinates(coords.clone());
    if let Some(inputs) = &args.inputs {
        builder = builder.inputs(&name_list(inputs));
    }
    let (progress, bar) = crate::interrupt::progress("reducing", !args.json);
    let r = builder.progress(&progress).build()?;
    drop(bar);
    progress.check().map_err(|_| CliError::Interrupted)?;
    let q = r.quotient();
    let vars = |v: &[lie_core::Var]| v.iter().map(|x| x.name().to_string()).collect::<Vec<_>>();
    let (fy, fz) = q.factorisation();
    let out = Output {
        algebra: g.name().to_string(),
        coords: coords.kind_name(),
        subgroup: q.subgroup().iter().map(|&i| g.basis()[i].clone()).collect(),
        complement: q
            .complement()
            .iter()
            .map(|&i| g.basis()[i].clone())
            .collect(),
        quotient_coordinates: vars(q.quotient_vars()),
        action: strings(q.action().formulas()),
        // Component strings, n x k of them, only for the JSON.
        fundamental_fields: if args.json {
            q.action()
                .fundamental_fields()
                .iter()
                .map(|f| f.component_strings())
                .collect()
        } else {
            Vec::new()
        },
        quotient_system: strings(r.quotient_system()),
        subgroup_coordinates: vars(q.subgroup_vars()),
        subgroup_system: strings(r.subgroup_system()),
        factorisation_y: strings(fy),
        factorisation_z: strings(fz),
    };
    if args.json {
        return print_json(&out);
    }
    let mut s = format!(
        "reduction of {} by H = exp<{}>, coordinates of the {} kind, g = g1(y) h(z)\n",
        out.algebra,
        out.subgroup.join(", "),
        out.coords
    );
    s += &format!(
        "section g1(y) on <{}>, y = ({})\n",
        out.complement.join(", "),
        out.quotient_coordinates.join(", ")
    );
    s += "action of G on G/H (g = x):\n";
    for (k, a) in out.action.iter().enumerate() {
        s += &format!("  y{} -> {a}\n", k + 1);
    }
    s += "fundamental fields on G/H:\n";
    for (a, f) in q.action().fundamental_field_strings().iter().enumerate() {
        s += &format!("  X^H_{} = {f}\n", a + 1);
    }
    s += "Lie system on G/H (y(0) = 0):\n";
    for (k, e) in out.quotient_system.iter().enumerate() {
        s += &format!("  y{}' = {e}\n", k + 1);
    }
    s += "Lie system on H (z(0) = 0):\n";
    for (k, e) in out.subgroup_system.iter().enumerate() {
        s += &format!("  z{}' = {e}\n", k + 1);
    }
    emit(&s)
}
