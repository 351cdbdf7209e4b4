//! The 100-seed planning table (temporary).
use lie_systems::{PlanOptions, Planner, Scene};
use std::time::Instant;
fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut t = v.to_vec();
    t.sort_by(|a, b| a.total_cmp(b));
    t[t.len() / 2]
}
fn main() {
    let seeds: u64 = std::env::args().nth(1).map_or(100, |s| s.parse().unwrap());
    let lat: usize = std::env::var("LAT").map_or(PlanOptions::default().lattice_expansions, |s| {
        s.parse().unwrap()
    });
    let names: Vec<String> = std::env::var("SCENES").map_or(
        vec![
            "parallel-parking".into(),
            "bay-parking".into(),
            "three-point-turn".into(),
            "yard".into(),
        ],
        |s| s.split(',').map(String::from).collect(),
    );
    for name in &names {
        let text = std::fs::read_to_string(format!("examples/scenes/{name}.json")).unwrap();
        let planner = Planner::new(Scene::from_json(&text).unwrap()).unwrap();
        let (
            mut found,
            mut within2,
            mut times,
            mut lens,
            mut cusps,
            mut rates,
            mut rolling,
            mut err,
            mut bad,
        ) = (0, 0, vec![], vec![], vec![], vec![], 0usize, 0.0f64, 0);
        let mut cert = 0.0f64;
        for seed in 0..seeds {
            let opts = PlanOptions {
                seed,
                lattice_expansions: lat,
                ..PlanOptions::default()
            };
            let t = Instant::now();
            let r = planner.plan(&opts, &mut |_| {}).unwrap();
            let el = t.elapsed().as_secs_f64();
            times.push(el);
            if std::env::var("STATS").is_ok() {
                println!("seed {seed} {el:.2}s {:?}", r.stats);
            }
            if std::env::var("DUMP").is_ok() && seed == 0 {
                if let Some(c) = &r.controls {
                    dump(&planner, c);
                    println!("{:?} first {}", r.quality, r.first_cost);
                }
            }
            if let (true, Some(q), Some(c)) = (r.found, r.quality, &r.controls) {
                found += 1;
                if el < 2.0 {
                    within2 += 1;
                }
                lens.push(q.length);
                cusps.push(q.cusps as f64);
                rates.push(q.peak_steering_rate);
                rolling += q.rolling_turns;
                err = err.max(r.final_error);
                cert = cert.max(r.certified_steering_rate);
                if planner.recheck(c, 1e-3).unwrap().is_err() {
                    bad += 1;
                }
            }
        }
        let max = times.iter().copied().fold(0.0, f64::max);
        println!(
            "| {name} | {found}/{seeds} | {within2}/{seeds} | {:.3} | {:.3} | {:.2} | {} | {:.2} (cert <= {:.3}) | {rolling} | {bad} | {err:.1e} |",
            median(&times),
            max,
            median(&lens),
            median(&cusps),
            median(&rates),
            cert
        );
    }
}

#[allow(dead_code)]
fn dump(planner: &Planner, c: &lie_systems::Controls) {
    let segs = c.segments();
    for k in 0..segs.len() {
        let pre = lie_systems::Controls::new(segs[..=k].to_vec(), c.kind()).unwrap();
        let x = planner.endpoint(&pre).unwrap();
        let u = segs[k].inputs();
        println!(
            "seg {k}: dur {:.3} u0 {:?} -> ({:.3}, {:.3}, {:.3}, {:.3})",
            segs[k].duration(),
            u[0],
            x[0],
            x[1],
            x[2],
            x[3]
        );
    }
}
