//! `liesys.wei_norman`, `liesys.reduce` and `liesys.plan`: the content of
//! `lie wei-norman --json`, `lie reduce --json` and `lie plan --json`, as
//! dicts (the plan's controls as `Controls`, its path as an array).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde_json::json;

use lie_core::{LieAlgebra, Poly, Var};
use lie_groups::Coordinates;
use lie_reduction::{ClosedFormWeiNorman, Propagator, Reduction, WeiNorman};
use lie_systems::{PlanError, PlanOptions, Planner, Scene};

use crate::algebra::resolve;
use crate::controls::Controls;
use crate::convert::{json_to_py, name_or_path, out_states};
use crate::errors::{Kind, py_err};

fn strings(v: &[Poly]) -> Vec<String> {
    v.iter().map(|p| p.to_string()).collect()
}

fn names(g: &LieAlgebra, idx: &[usize]) -> Vec<String> {
    idx.iter().map(|&i| g.basis()[i].clone()).collect()
}

fn trimmed(list: &[String]) -> Vec<&str> {
    list.iter().map(|s| s.trim()).collect()
}

/// The Wei–Norman system `g(t) = prod_{a in order} exp(-v_a(t) a_a)`,
/// `v(0) = 0`, of an algebra (a built-in name or a spec file), as `lie
/// wei-norman --json` gives it: `algebra`, `order`, `inputs`, `equations`
/// (`v1'..vn'` in `v1..vn`, `b1..bn`; controls not in `inputs` are zero),
/// `quadratures`, and for a nilpotent algebra `integration_order` and
/// `solution` (the closed form over a segment of constant controls), for
/// the others `quadrature_sequence` and `denominator` (`det M(v)`).
///
/// `order` is a list of basis names (`["auto"]` for an adapted order of a
/// nilpotent algebra), `inputs` the basis elements with non-zero controls
/// (default: all).
#[pyfunction]
#[pyo3(signature = (name_or_spec, order = None, inputs = None))]
pub(crate) fn wei_norman<'py>(
    py: Python<'py>,
    name_or_spec: &Bound<'py, PyAny>,
    order: Option<Vec<String>>,
    inputs: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyAny>> {
    let g = resolve(name_or_spec)?;
    let v = if g.is_nilpotent() {
        let mut b = WeiNorman::builder(&g);
        if let Some(i) = &inputs {
            b = b.inputs(&trimmed(i));
        }
        b = match &order {
            Some(o) if o.len() == 1 && o[0] == "auto" => b.adapted_order(),
            Some(o) => b.order(&trimmed(o)),
            None => b,
        };
        let wn = b.build().map_err(py_err)?;
        let solution = Propagator::new(&wn, 0).ok().map(|p| {
            p.closed_form()
                .iter()
                .map(|q| q.to_string())
                .collect::<Vec<_>>()
        });
        json!({
            "algebra": g.name(),
            "order": names(&g, wn.order()),
            "inputs": names(&g, wn.inputs()),
            "equations": strings(wn.equations()),
            "quadratures": wn.quadratures(),
            "integration_order": wn.quadrature_sequence().ok().map(|o| names(&g, &o)),
            "solution": solution,
        })
    } else {
        let mut b = ClosedFormWeiNorman::builder(&g);
        if let Some(i) = &inputs {
            b = b.inputs(&trimmed(i));
        }
        if let Some(o) = &order {
            b = b.order(&trimmed(o));
        }
        let wn = b.build().map_err(py_err)?;
        json!({
            "algebra": g.name(),
            "order": names(&g, wn.order()),
            "inputs": names(&g, wn.inputs()),
            "equations": wn.equation_strings(),
            "quadratures": wn.quadratures(),
            "quadrature_sequence": wn
                .quadrature_sequence()
                .map(|seq| seq.iter().map(|k| format!("v{}", k + 1)).collect())
                .unwrap_or_else(|_| Vec::<String>::new()),
            "denominator": wn.denominator().to_string(),
        })
    };
    json_to_py(py, &v)
}

/// The reduction theorem (Theorem 1 of the paper) for the subgroup `H =
/// exp<subgroup>` of an algebra's group, as `lie reduce --json` gives it:
/// `quotient_coordinates` (`y1..yk`), `action` (of `G` on `G/H`),
/// `fundamental_fields`, `quotient_system` (`y'` in `y`, `b`),
/// `subgroup_coordinates` (`z1..zm`), `subgroup_system` (`z'` in `y`, `z`,
/// `b`), with `algebra`, `coords`, `subgroup`, `complement` and the
/// factorisation `g = g1(y) h(z)` (`factorisation_y`, `factorisation_z`).
#[pyfunction]
#[pyo3(signature = (name_or_spec, subgroup, coords = "first", inputs = None))]
pub(crate) fn reduce<'py>(
    py: Python<'py>,
    name_or_spec: &Bound<'py, PyAny>,
    subgroup: Vec<String>,
    coords: &str,
    inputs: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyAny>> {
    let g = resolve(name_or_spec)?;
    let coordinates = match coords {
        "first" => Coordinates::First,
        "second" => Coordinates::second(g.dim()),
        other => {
            return Err(
                Kind::Spec.err(format!("coords must be 'first' or 'second', got '{other}'"))
            );
        }
    };
    let mut b = Reduction::builder(&g)
        .subgroup(&trimmed(&subgroup))
        .coordinates(coordinates.clone());
    if let Some(i) = &inputs {
        b = b.inputs(&trimmed(i));
    }
    let r = b.build().map_err(py_err)?;
    let q = r.quotient();
    let vars = |v: &[Var]| v.iter().map(|x| x.name().to_string()).collect::<Vec<_>>();
    let (fy, fz) = q.factorisation();
    let v = json!({
        "algebra": g.name(),
        "coords": coordinates.kind_name(),
        "subgroup": names(&g, q.subgroup()),
        "complement": names(&g, q.complement()),
        "quotient_coordinates": vars(q.quotient_vars()),
        "action": strings(q.action().formulas()),
        "fundamental_fields": q
            .action()
            .fundamental_fields()
            .iter()
            .map(|f| f.component_strings())
            .collect::<Vec<_>>(),
        "quotient_system": strings(r.quotient_system()),
        "subgroup_coordinates": vars(q.subgroup_vars()),
        "subgroup_system": strings(r.subgroup_system()),
        "factorisation_y": strings(fy),
        "factorisation_z": strings(fz),
    });
    json_to_py(py, &v)
}

/// A planning scene from a dict, JSON text, or the path of a JSON file.
fn scene_of(obj: &Bound<'_, PyAny>) -> PyResult<(Scene, String)> {
    let (text, source) = if obj.cast::<PyDict>().is_ok() {
        let text = crate::convert::py_to_json_text(obj, "the scene")?;
        (text, "the scene".to_string())
    } else {
        let is_json_text = obj
            .cast::<PyString>()
            .map(|s| s.to_cow().is_ok_and(|t| t.trim_start().starts_with('{')))
            .unwrap_or(false);
        if is_json_text {
            (obj.extract::<String>()?, "the scene".to_string())
        } else {
            let path = name_or_path(obj)?;
            let text = std::fs::read_to_string(&path)
                .map_err(|e| Kind::Spec.err(format!("cannot read the scene {path}: {e}")))?;
            (text, format!("scene {path}"))
        }
    };
    let scene = Scene::from_json(&text).map_err(|e| match e {
        PlanError::System(s) => py_err(s),
        other => crate::errors::Classify::kind(&other).err(format!("{source}: {other}")),
    })?;
    Ok((scene, source))
}

/// Plans a collision-free path for the scene's vehicle (the kinematic car,
/// or its `vehicle` field: the unicycle, the trailer, a spec file in
/// chained form; RRT-Connect over exact steering, parry collisions) in a
/// scene: a dict in the scene format of `lie plan`, JSON text, or the path
/// of a JSON file. Returns the content of `lie plan --json` as a dict, with
/// `controls` a `Controls` (chained inputs; `None` when no path was
/// found), `path` the sampled states as an array `(k, n)` (`n` = 4 for the
/// car and the trailer, 3 for the unicycle), `t` their times, `waypoints`
/// an array `(w, n)`, and `stats` the planner's statistics. The GIL is
/// released while planning.
#[pyfunction]
#[pyo3(signature = (scene, seed = 0, max_iterations = None))]
pub(crate) fn plan<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    seed: u64,
    max_iterations: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let (scene, source) = scene_of(scene)?;
    let planner = Planner::new(scene).map_err(|e| match e {
        PlanError::System(s) => py_err(s),
        other => crate::errors::Classify::kind(&other).err(format!("{source}: {other}")),
    })?;
    let defaults = PlanOptions::default();
    let opts = PlanOptions {
        seed,
        max_iterations: max_iterations.unwrap_or(defaults.max_iterations),
        ..defaults
    };
    let r = py
        .detach(|| planner.plan(&opts, &mut |_| {}))
        .map_err(py_err)?;
    let out = json_to_py(py, &r.to_json())?.cast_into::<PyDict>()?;
    let controls = match (&r.controls, r.found) {
        (Some(c), true) => Some(Controls { c: c.clone() }),
        _ => None,
    };
    out.set_item("controls", controls)?;
    out.set_item("path", out_states(py, &r.path.states)?)?;
    out.set_item("t", numpy::PyArray1::from_vec(py, r.path.t.clone()))?;
    let waypoints: Vec<Vec<f64>> = r.waypoints.iter().map(|w| w.to_vec()).collect();
    out.set_item("waypoints", out_states(py, &waypoints)?)?;
    Ok(out)
}
