//! `lie demo`: the main job, the paper's two examples end to end.
//!
//! Each stage the workspace implements is run on the planar rigid body with
//! two oscillators (Section 4.1) and on the kinematic car in chained form
//! (Section 4.2): the Lie algebra, the Lie closure of the input fields, the
//! group laws, the action recovered from the flows, the Wei–Norman system
//! with its closed-form solution, and the reduction by the centre. Every
//! result is derived by the library and then compared with the formula the
//! paper prints; a failed check is an error (non-zero exit status).

use lie_core::paper;
use lie_core::{LieAlgebra, Poly, Var, catalogue};
use lie_groups::{Coordinates, ExactGroup};
use lie_homogeneous::{VectorField, action_from_fields, lie_closure};
use lie_reduction::{Propagator, Reduction, WeiNorman, general_solution};
use lie_systems::{
    CarGeometry, ControlSystem, Controls, KinematicCar, Method, RigidBody, SimOptions,
    SteerOptions, Steerer, Trajectory, plot_car_path, plot_states, simulate,
};

use crate::algebra_cmd::Analysis;
use crate::{CliError, say};

/// Arguments of `lie demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Where to write the SVG plots.
    #[arg(long, default_value = "lie-demo")]
    pub out: std::path::PathBuf,
}

fn check(ok: bool, what: &str) -> Result<(), CliError> {
    if ok {
        say!("  check: {what} ... ok");
        Ok(())
    } else {
        Err(CliError::Check(what.to_string()))
    }
}

fn p(s: &str) -> Poly {
    Poly::parse(s).expect("the demo's expected formulas parse")
}

/// Renames variables in expected formulas written with the paper's letters.
fn rename(polys: &[Poly], from: &[&str], to: &[Var]) -> Vec<Poly> {
    let map = from
        .iter()
        .map(|f| Var::new(f))
        .zip(to.iter().copied())
        .collect();
    polys.iter().map(|q| q.rename(&map)).collect()
}

/// What the paper prints for one example (the expected values).
struct Printed {
    title: &'static str,
    algebra: LieAlgebra,
    label: &'static str,
    state: &'static [&'static str],
    fields: paper::Printed,
    /// Brackets `X3 = [X1,X2]`, `X4 = [X1,X3]` as printed.
    brackets: paper::Printed,
    /// The second-kind composition law, (a,b,c,d)(a',b',c',d').
    law: &'static [&'static str],
    /// The action, in (a,b,c,d).
    action: &'static [&'static str],
    /// The Wei-Norman system v' in v, b.
    wei_norman: &'static [&'static str],
    /// The reduced equation for d in y, b.
    d_equation: &'static str,
}

fn example(e: &Printed) -> Result<(), CliError> {
    let g = &e.algebra;
    say!("== {} ==", e.title);
    say!("-- Lie algebra ({}):", e.label);
    crate::emit(&Analysis::of(g).to_string())?;
    let z = g.center();
    check(
        z.dim() == 1 && g.format_element(&z.basis()[0]) == "a4",
        "the centre is <a4>",
    )?;
    let q = g.quotient(&z)?;
    check(
        q == catalogue::heisenberg(),
        "g / z is the Heisenberg algebra h(3)",
    )?;

    say!("-- Lie closure of the input fields:");
    let fields = e
        .fields
        .rows()
        .map(|f| VectorField::parse(e.state, f))
        .collect::<Result<Vec<_>, _>>()?;
    let closure = lie_closure(&fields, 16)?;
    for (k, f) in closure.fields.iter().enumerate() {
        say!("  X{} = {f}", k + 1);
    }
    let printed_brackets: Vec<&[&str]> = e.brackets.rows().collect();
    let (x3, x4) = (printed_brackets[0], printed_brackets[1]);
    check(
        closure.fields[2] == VectorField::parse(e.state, x3)?
            && closure.fields[3] == VectorField::parse(e.state, x4)?,
        "X3 = [X1,X2] and X4 = [X1,X3] as printed",
    )?;
    check(
        closure
            .algebra
            .change_basis(&identity(4), &["a1", "a2", "a3", "a4"])?
            == *g,
        "the fields close on the algebra of the example, X_i <-> a_i",
    )?;

    say!(
        "-- Group law, coordinates of the second kind g = exp(a a1) exp(b a2) exp(c a3) exp(d a4):"
    );
    let group = ExactGroup::new(g, Coordinates::second(4))?;
    let (x, y) = (group.x_vars().to_vec(), group.y_vars().to_vec());
    for (k, c) in group.compose_law().iter().enumerate() {
        say!("  (x*y)_{} = {c}", k + 1);
    }
    let letters = ["a", "b", "c", "d", "ap", "bp", "cp", "dp"];
    let xy: Vec<Var> = x.iter().chain(&y).copied().collect();
    let printed_law = rename(
        &e.law.iter().map(|s| p(s)).collect::<Vec<_>>(),
        &letters,
        &xy,
    );
    check(
        group.compose_law() == printed_law.as_slice(),
        "the composition law as printed",
    )?;

    say!("-- Action from the flows of X1..X4 (second kind):");
    let phi = action_from_fields(&closure.fields, &closure.algebra, Coordinates::second(4))?;
    for (k, f) in phi.formulas().iter().enumerate() {
        say!("  Phi_{} = {f}", k + 1);
    }
    let printed_action = rename(
        &e.action.iter().map(|s| p(s)).collect::<Vec<_>>(),
        &letters[..4],
        phi.group_vars(),
    );
    check(
        phi.formulas() == printed_action.as_slice(),
        "the action as printed (axioms checked exactly)",
    )?;

    say!("-- Wei-Norman system, g(t) = exp(-v1 a1) exp(-v2 a2) exp(-v3 a3) exp(-v4 a4):");
    let wn = WeiNorman::builder(g).inputs(&[0, 1]).build()?;
    for (k, eq) in wn.equations().iter().enumerate() {
        say!("  v{}' = {eq}", k + 1);
    }
    check(
        wn.equations() == e.wei_norman.iter().map(|s| p(s)).collect::<Vec<_>>(),
        "the Wei-Norman system as printed",
    )?;
    check(wn.quadratures(), "integrable by quadratures")?;
    let prop = Propagator::new(&wn, 0)?;
    say!("  closed form over a segment of constant controls (c1_0, c2_0), from v = w:");
    for (k, c) in prop.closed_form().iter().enumerate() {
        say!("    v{}(s) = {c}", k + 1);
    }
    let sol = general_solution(&phi, &wn)?;
    say!("  general solution x(t) = Phi(g(t), x0) = Phi(-v(t), x0):");
    for (k, c) in sol.iter().enumerate() {
        say!("    {}(t) = {c}", e.state[k]);
    }

    say!("-- Reduction by the centre H = exp<a4>, coordinates of the first kind:");
    let r = Reduction::builder(g)
        .subgroup(&[3])
        .coordinates(Coordinates::First)
        .inputs(&[0, 1])
        .build()?;
    for (k, c) in r.quotient_system().iter().enumerate() {
        say!("  y{}' = {c}", k + 1);
    }
    say!("  d' = {}", r.subgroup_system()[0]);
    check(
        r.quotient_system()
            == paper::RB_QUOTIENT_SYSTEM
                .formulas
                .iter()
                .map(|s| p(s))
                .collect::<Vec<_>>(),
        "the system on G/H is (Lie_sys_H3_hom_sp1), of Brockett type",
    )?;
    check(
        r.subgroup_system()[0] == p(e.d_equation),
        "the equation for d as printed",
    )?;
    say!();
    Ok(())
}

fn identity(n: usize) -> Vec<Vec<lie_core::Rational>> {
    (0..n).map(|i| lie_core::linalg::unit(n, i)).collect()
}

/// Simulates exactly and directly, prints both ends and the difference,
/// checks it, and returns the exact trajectory.
fn compare(
    system: &dyn ControlSystem,
    x0: &[f64],
    controls: &Controls,
) -> Result<Trajectory, CliError> {
    let run = |method| -> Result<Trajectory, CliError> {
        let opts = SimOptions::new(method).samples(400)?;
        Ok(simulate(system, x0, controls, &opts)?)
    };
    let (exact, direct) = (run(Method::Exact)?, run(Method::Direct)?);
    let diff = exact
        .states
        .iter()
        .zip(&direct.states)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(p, q)| (p - q).abs()))
        .fold(0.0f64, f64::max);
    let fmt = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.10}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    say!("  x(0)          = ({})", fmt(x0));
    say!("  x(T), exact   = ({})", fmt(exact.final_state()));
    say!(
        "  x(T), direct  = ({})  (Dormand-Prince 8(5,3), rtol 1e-12)",
        fmt(direct.final_state())
    );
    say!(
        "  largest difference over {} samples: {diff:.2e}",
        exact.t.len()
    );
    check(diff < 1e-8, "exact and direct solutions agree")?;
    Ok(exact)
}

fn write_plots(dir: &std::path::Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Output(format!("cannot create {}: {e}", dir.display())))?;
    say!("== Simulations (exact: Wei-Norman by quadratures plus the action; direct: numeric) ==");
    let rb = RigidBody::new();
    let controls = Controls::from_json(
        r#"{"segments": [
            {"duration": 1.0, "u": [1.0, -0.5]},
            {"duration": 1.0, "u": [{"poly": [-0.5, 1.0]}, 1.0]},
            {"duration": 2.0, "u": [{"fourier": {"c0": 0.0, "terms": [[3.14159, 1.0, 0.0]]}}, {"fourier": {"c0": 0.0, "terms": [[3.14159, 0.0, 1.0]]}}]}
        ]}"#,
    )?;
    say!("-- planar rigid body with two oscillators:");
    let t = compare(&rb, &[0.2, -0.1, 0.0], &controls)?;
    let p = dir.join("rigid-body.svg");
    plot_states(
        &p,
        "planar rigid body with two oscillators",
        &t,
        rb.state_names(),
    )?;
    say!("  plot: {}", p.display());
    let car = KinematicCar::new(1.0)?;
    let controls = Controls::from_json(
        r#"{"inputs": "chained", "segments": [
            {"duration": 1.5, "u": [1.0, 0.6]},
            {"duration": 1.5, "u": [1.0, -0.6]},
            {"duration": 2.0, "u": [{"poly": [1.0, -0.25]}, {"fourier": {"c0": 0.0, "terms": [[3.14159, 0.4, 0.0]]}}]}
        ]}"#,
    )?;
    say!("-- kinematic car driven through the feedback (chained inputs):");
    let t = compare(&car, &[0.0, 0.0, 0.0, 0.0], &controls)?;
    let p = dir.join("kinematic-car.svg");
    plot_car_path(
        &p,
        "kinematic car (path of the rear axle)",
        &t,
        &CarGeometry::for_wheelbase(1.0),
        12,
        &[],
    )?;
    say!("  plot: {}", p.display());
    let p = dir.join("kinematic-car-states.svg");
    plot_states(&p, "kinematic car", &t, car.state_names())?;
    say!("  plot: {}", p.display());
    say!();
    say!("== Exact steering (Newton on the exact endpoint map; chained method for the car) ==");
    let fmt = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.6}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let cases: [(&dyn ControlSystem, &[f64], &[f64]); 2] = [
        (&rb, &[0.2, -0.1, 0.0], &[-0.5, 0.4, 2.0]),
        (&car, &[0.0, 0.0, 0.0, 0.0], &[2.0, 1.0, 0.3, -0.2]),
    ];
    for (system, from, to) in cases {
        let n = from.len();
        let steerer = Steerer::new(system)?;
        let r = steerer.steer(&from[..n], &to[..n], &SteerOptions::default())?;
        let opts = SimOptions::new(Method::Direct).tolerances(1e-13, 1e-15)?;
        let direct = simulate(system, &from[..n], &r.controls, &opts)?;
        let direct_error = direct
            .final_state()
            .iter()
            .zip(&to[..n])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f64, f64::max);
        say!(
            "-- {}: from ({}) to ({})",
            system.name(),
            fmt(&from[..n]),
            fmt(&to[..n])
        );
        say!(
            "  exact endpoint error {:.2e}; re-simulated directly (rtol 1e-13): {direct_error:.2e}",
            r.error
        );
        check(
            r.error < 1e-10 && direct_error < 1e-8,
            "the steering controls reach the goal",
        )?;
    }
    say!();
    say!(
        "== Parallel parking (the way out of the slot by moves a car follows, then a lattice search, exact steering, collisions by parry) =="
    );
    let scene = lie_systems::Scene::parallel_parking();
    let planner = lie_systems::Planner::new(scene)?;
    let plan = planner.plan(&lie_systems::PlanOptions::default(), &mut |_| {})?;
    check(plan.found, "a collision-free path into the slot was found")?;
    say!(
        "  {} control segments, final pose error {:.2e}, min clearance {:.3} m, max |phi| {:.3}",
        plan.controls.as_ref().map_or(0, |c| c.segments().len()),
        plan.final_error,
        plan.min_clearance,
        plan.max_phi
    );
    check(plan.final_error < 1e-6, "the car ends at the goal pose")?;
    if let Some(q) = &plan.quality {
        say!(
            "  length {:.2} m, {} gear changes, |dphi/ds| <= {:.3} rad/m (certified)",
            q.length,
            q.cusps,
            plan.certified_steering_rate
        );
        check(
            q.rolling_turns == 0 && plan.certified_steering_rate <= 2.0 + 1e-6,
            "the wheels turn at standstill only at stops, |dphi/ds| <= 2 rad/m",
        )?;
    }
    let p = dir.join("parallel-parking.svg");
    planner.plot(&p, "parallel parking", &plan, 40)?;
    say!("  plot: {}", p.display());
    Ok(())
}

/// Runs the demo.
pub fn run(args: &Args) -> Result<(), CliError> {
    example(&Printed {
        title: "Planar rigid body with two oscillators (Section 4.1)",
        algebra: catalogue::rigid_body(),
        label: "comm_lie_alg_rb_two_osc",
        state: &["x1", "x2", "theta"],
        fields: paper::RB_FIELDS,
        brackets: paper::RB_BRACKET_FIELDS,
        law: paper::RB_LAW_SECOND.formulas,
        action: paper::RB_ACTION.formulas,
        wei_norman: paper::RB_WEI_NORMAN.formulas,
        d_equation: paper::RB_SUBGROUP_SYSTEM.formulas[0],
    })?;
    example(&Printed {
        title: "Front-wheel driven kinematic car, chained form (Section 4.2)",
        algebra: catalogue::kinematic_car(),
        label: "comm_lie_alg_kin_car_feed",
        state: &["x1", "x2", "x3", "x4"],
        fields: paper::CHAINED_FIELDS,
        brackets: paper::CHAINED_BRACKET_FIELDS,
        law: paper::CAR_LAW_SECOND.formulas,
        action: paper::CAR_ACTION.formulas,
        wei_norman: paper::CAR_WEI_NORMAN.formulas,
        d_equation: paper::CAR_SUBGROUP_SYSTEM.formulas[0],
    })?;
    // Both are central extensions of h(3) by R. The paper notes that the
    // extensions are not equivalent: with g/z identified with h(3) by the
    // basis, the cocycles [.,.] -> coefficient of a4 differ by
    // (a2, a3) -> 1, which is not a coboundary (coboundaries of h(3) only
    // see [a1, a2] = a3). As Lie algebras they are isomorphic, by
    // b2 = a2 - a1, and the library finds it exactly.
    let (g4, car) = (catalogue::rigid_body(), catalogue::kinematic_car());
    let q = |n: i64| lie_core::Rational::from(n);
    let mut new_basis = identity(4);
    new_basis[1][0] = q(-1);
    say!("== The two extensions of h(3) ==");
    let changed = g4.change_basis(&new_basis, &["a1", "a2", "a3", "a4"])?;
    check(
        changed == car,
        "g4 in the basis a1, a2 - a1, a3, a4 has the car's brackets (isomorphic algebras)",
    )?;
    let a4 = lie_core::linalg::unit(4, 3);
    let (ext_g4, ext_car) = (
        g4.central_extension_cocycle(&a4)?,
        car.central_extension_cocycle(&a4)?,
    );
    check(
        ext_g4.quotient == ext_car.quotient
            && !ext_g4
                .quotient
                .cohomologous(&ext_g4.cocycle, &ext_car.cocycle)?,
        "as central extensions of h(3) by R they are not equivalent (cocycles differ by a non-coboundary)",
    )?;
    say!();
    beyond_nilpotent()?;
    write_plots(&args.out)
}

/// The unicycle on SE(2): a solvable group, Wei–Norman in closed form
/// (exp, sin, cos), integrated by quadratures, and steered in closed form.
fn beyond_nilpotent() -> Result<(), CliError> {
    use lie_reduction::ClosedFormWeiNorman;
    use lie_systems::Unicycle;
    say!("== Beyond nilpotent: the unicycle on SE(2) ==");
    let wn = ClosedFormWeiNorman::builder(&catalogue::se2())
        .inputs(&[0, 1])
        .build()?;
    for (k, e) in wn.equation_strings().iter().enumerate() {
        say!("  v{}' = {e}", k + 1);
    }
    check(
        wn.numerators()[1] == p("b2*cos(v1)") && wn.numerators()[2] == p("b2*sin(v1)"),
        "se(2) Wei-Norman system derived in closed form: v2' = b2 cos(v1), v3' = b2 sin(v1)",
    )?;
    check(
        wn.quadrature_sequence().is_ok(),
        "integrable by quadratures (v1, then v2, v3)",
    )?;
    // Half a turn of radius 1 at unit speed: exactly (0, 2), heading pi.
    let pi = std::f64::consts::PI;
    let u = Controls::constant(&[(pi, vec![1.0, 1.0])])?;
    let t = simulate(&Unicycle, &[0.0; 3], &u, &SimOptions::new(Method::Exact))?;
    let x = t.final_state();
    say!(
        "  half turn, exact by quadratures: ({:.3e}, {:.15}, {:.15})",
        x[0],
        x[1],
        x[2]
    );
    check(
        x[0].abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15 && (x[2] - pi).abs() < 1e-15,
        "the exact solution ends at (0, 2, pi) to rounding",
    )?;
    let steerer = Steerer::new(&Unicycle)?;
    let goal = [1.0, 2.0, -0.5];
    let r = steerer.steer(&[0.0; 3], &goal, &SteerOptions::default())?;
    say!(
        "  steering (turn, drive, turn) to (1, 2, -0.5): error {:.1e}, controls {}",
        r.error,
        r.controls.to_json()
    );
    check(
        r.error < 1e-13,
        "the unicycle is steered in closed form to rounding",
    )?;
    say!();
    say!("== Beyond nilpotent: the Riccati equation, SL(2) on the projective line ==");
    say!("  x' = 1 + x^2 from x(0) = 0 on [0, 3]: x = tan t has a pole at pi/2");
    for k in 1..=3 {
        let r = lie_systems::riccati::pole_example(k)?;
        say!("  {r}");
        check(
            r.passed(1e-10),
            &format!(
                "reduction from {k} particular solution(s) agrees with direct integration through the pole"
            ),
        )?;
    }
    say!();
    Ok(())
}
