//! The search engine on standard test problems it was not written for, and
//! the problems themselves.
//!
//! Engine: the hypervolume of each found front against the analytic
//! front's (same reference point): within 1 % for two objectives, at least
//! 90 % for three (85 % for DTLZ2 with four, above NSGA-II's 72–76 %).
//! Problems: every dense front non-dominated, its Pareto-set points feasible
//! in the problem's own evaluate and mapped onto the front, SRN's and
//! CONSTR's analytic fronts against brute-force grids, the closed-form
//! hypervolumes against dense fronts, Kursawe's computed front against a
//! denser one.

use pareto_search::benchmarks::{
    Benchmark, Bnh, C2Dtlz2, Constr, Dtlz2, Kursawe, Osy, Srn, Tnk, Zdt1, c2_constraint,
    kursawe_front_with,
};
use pareto_search::{Problem, Silent, front, pareto};

fn ratio<B: Benchmark>(b: &B) -> f64 {
    let settings = pareto::Settings {
        samples: 4096,
        points: 100,
        ..pareto::Settings::default()
    };
    let run = pareto::run(b, &settings, &Silent).expect("a benchmark has at least two objectives");
    assert!(run.front.iter().all(|p| p.feasible()), "{}", b.name());
    let objs: Vec<Vec<f64>> = run.front.iter().map(|p| p.objectives.clone()).collect();
    front::hypervolume(&objs, &b.reference()) / b.analytic_hypervolume()
}

#[test]
fn bnh_within_one_percent() {
    let r = ratio(&Bnh);
    assert!((r - 1.0).abs() < 0.01, "BNH hypervolume ratio {r}");
}

#[test]
fn osy_within_one_percent() {
    let r = ratio(&Osy);
    assert!((r - 1.0).abs() < 0.01, "OSY hypervolume ratio {r}");
}

/// Seed 3 followed a dominated local branch near f = (−242, 28.4), up to
/// 4.7 % of the range above the true front, with the spacing met and no
/// warning (0.983) until the pass that solves front points again from the
/// samples (`gaps::sampled_pass`).
#[test]
fn osy_seed_3_leaves_its_dominated_local_branch() {
    let settings = pareto::Settings {
        samples: 4096,
        points: 100,
        seed: 3,
        ..pareto::Settings::default()
    };
    let run = pareto::run(&Osy, &settings, &Silent).expect("two objectives");
    let objs: Vec<Vec<f64>> = run.front.iter().map(|p| p.objectives.clone()).collect();
    let r = front::hypervolume(&objs, &Osy.reference()) / Osy.analytic_hypervolume();
    assert!(r >= 0.99, "OSY seed 3 hypervolume ratio {r}");
}

#[test]
fn tnk_within_one_percent() {
    let r = ratio(&Tnk);
    assert!((r - 1.0).abs() < 0.01, "TNK hypervolume ratio {r}");
}

#[test]
fn srn_within_one_percent() {
    let r = ratio(&Srn);
    assert!(r >= 0.99, "SRN hypervolume ratio {r}");
}

#[test]
fn constr_within_one_percent() {
    let r = ratio(&Constr);
    assert!(r >= 0.99, "CONSTR hypervolume ratio {r}");
}

#[test]
fn zdt1_within_one_percent() {
    let r = ratio(&Zdt1);
    assert!(r >= 0.99, "ZDT1 hypervolume ratio {r}");
}

#[test]
fn kursawe_within_one_percent() {
    let r = ratio(&Kursawe);
    assert!(r >= 0.99, "Kursawe hypervolume ratio {r}");
}

#[test]
fn dtlz2_three_objectives_ninety_percent() {
    let r = ratio(&Dtlz2::<3>);
    assert!(r >= 0.90, "DTLZ2-3 hypervolume ratio {r}");
}

#[test]
fn dtlz2_four_objectives_above_nsga2() {
    // The bar of 0.90 is for three objectives; with four, the
    // default 120-point lattice (H = 7) reaches 0.889 here, pymoo's NSGA-II
    // 0.72–0.76 at 20 000 evaluations (docs/optimiser.md): 0.85 keeps a
    // margin above NSGA-II and catches a collapse.
    let r = ratio(&Dtlz2::<4>);
    assert!(r >= 0.85, "DTLZ2-4 hypervolume ratio {r}");
}

#[test]
fn c2_dtlz2_ninety_percent() {
    let r = ratio(&C2Dtlz2);
    assert!(r >= 0.90, "C2-DTLZ2 hypervolume ratio {r}");
}

/// No point of the front dominates another, and no two coincide.
fn assert_non_dominated(name: &str, pts: &[Vec<f64>]) {
    assert!(pts.len() > 10, "{name}: {} front points", pts.len());
    if pts[0].len() == 2 {
        // Two objectives: mutually non-dominated and distinct exactly when,
        // sorted by f1, f1 rises and f2 falls strictly.
        let mut sorted = pts.to_vec();
        sorted.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        for w in sorted.windows(2) {
            assert!(
                w[0][0] < w[1][0] && w[0][1] > w[1][1],
                "{name}: {:?} and {:?}",
                w[0],
                w[1]
            );
        }
        return;
    }
    for (i, p) in pts.iter().enumerate() {
        for (j, q) in pts.iter().enumerate() {
            assert!(
                i == j || (!front::dominates(q, p) && q != p),
                "{name}: front point {j} {q:?} dominates or repeats {i} {p:?}"
            );
        }
    }
}

#[test]
fn dense_fronts_are_non_dominated() {
    assert_non_dominated("BNH", &Bnh.analytic_front(2000));
    assert_non_dominated("TNK", &Tnk.analytic_front(2000));
    assert_non_dominated("OSY", &Osy.analytic_front(2000));
    assert_non_dominated("SRN", &Srn.analytic_front(1000));
    assert_non_dominated("CONSTR", &Constr.analytic_front(2000));
    assert_non_dominated("ZDT1", &Zdt1.analytic_front(2000));
    assert_non_dominated("Kursawe", &Kursawe.analytic_front(Kursawe.density()));
    assert_non_dominated("DTLZ2-3", &Dtlz2::<3>.analytic_front(40));
    assert_non_dominated("DTLZ2-4", &Dtlz2::<4>.analytic_front(15));
    assert_non_dominated("C2-DTLZ2", &C2Dtlz2.analytic_front(60));
}

/// Each Pareto-set point is feasible in the problem's own evaluate and maps
/// onto the matching front point.
fn assert_set_maps_onto_front<B: Benchmark>(b: &B, n: usize) {
    let set = b.pareto_set(n);
    let front = b.analytic_front(n);
    assert_eq!(set.len(), front.len(), "{}", b.name());
    let bounds = b.bounds();
    for (x, f) in set.iter().zip(&front) {
        assert!(
            x.iter()
                .zip(&bounds)
                .all(|(v, (lo, hi))| lo <= v && v <= hi),
            "{}: {x:?} out of bounds",
            b.name()
        );
        let e = b.evaluate(x).expect("infallible");
        assert!(
            e.constraints.iter().all(|&g| g <= 1e-12),
            "{}: {x:?} infeasible ({:?})",
            b.name(),
            e.constraints
        );
        let scale = f.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        assert!(
            e.objectives
                .iter()
                .zip(f)
                .all(|(a, b)| (a - b).abs() <= 1e-12 * scale),
            "{}: f({x:?}) = {:?}, front point {f:?}",
            b.name(),
            e.objectives
        );
    }
}

#[test]
fn pareto_sets_are_feasible_and_map_onto_the_fronts() {
    assert_set_maps_onto_front(&Srn, 500);
    assert_set_maps_onto_front(&Constr, 500);
    assert_set_maps_onto_front(&Zdt1, 500);
    assert_set_maps_onto_front(&Kursawe, Kursawe.density());
    assert_set_maps_onto_front(&Dtlz2::<3>, 30);
    assert_set_maps_onto_front(&Dtlz2::<4>, 12);
    assert_set_maps_onto_front(&C2Dtlz2, 60);
    // DTLZ2's images at x_M = 0.5 lie on the unit sphere.
    for x in Dtlz2::<4>.pareto_set(12) {
        let f = Dtlz2::<4>.evaluate(&x).expect("infallible").objectives;
        let r = f.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((r - 1.0).abs() < 1e-12, "{f:?}");
    }
}

/// The non-dominated feasible points of a `m` × `m` grid over a
/// two-variable problem's box.
fn grid_front<B: Benchmark>(b: &B, m: usize) -> Vec<Vec<f64>> {
    let bounds = b.bounds();
    let at =
        |k: usize, i: usize| bounds[k].0 + (bounds[k].1 - bounds[k].0) * i as f64 / (m - 1) as f64;
    let mut pts: Vec<Vec<f64>> = (0..m)
        .flat_map(|i| (0..m).map(move |j| (i, j)))
        .filter_map(|(i, j)| {
            let e = b.evaluate(&[at(0, i), at(1, j)]).expect("infallible");
            e.constraints
                .iter()
                .all(|&g| g <= 0.0)
                .then_some(e.objectives)
        })
        .collect();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut out: Vec<Vec<f64>> = Vec::new();
    for p in pts {
        if out.last().is_none_or(|q| p[1] < q[1]) {
            out.push(p);
        }
    }
    out
}

#[test]
fn srn_and_constr_fronts_against_brute_force_grids() {
    for (name, grid, analytic, reference) in [
        (
            "SRN",
            grid_front(&Srn, 2001),
            Srn.analytic_hypervolume(),
            Srn.reference(),
        ),
        (
            "CONSTR",
            grid_front(&Constr, 2001),
            Constr.analytic_hypervolume(),
            Constr.reference(),
        ),
    ] {
        let hv = front::hypervolume(&grid, &reference);
        eprintln!(
            "{name}: grid {hv}, analytic {analytic}, {:e} relative",
            1.0 - hv / analytic
        );
        assert!(
            hv <= analytic,
            "{name}: grid {hv} above analytic {analytic}"
        );
        assert!(
            hv > analytic * (1.0 - 1e-3),
            "{name}: grid {hv}, analytic {analytic}"
        );
    }
}

#[test]
fn closed_forms_match_dense_fronts() {
    // Two objectives: the default staircase density (1e-5 relative).
    for (name, closed, dense) in [
        (
            "CONSTR",
            Constr.analytic_hypervolume(),
            front::hypervolume(&Constr.analytic_front(200_000), &Constr.reference()),
        ),
        (
            "ZDT1",
            Zdt1.analytic_hypervolume(),
            front::hypervolume(&Zdt1.analytic_front(200_000), &Zdt1.reference()),
        ),
    ] {
        assert!(
            dense <= closed && dense > closed * (1.0 - 1e-5),
            "{name}: {dense} vs {closed}"
        );
    }
    // DTLZ2: a lattice's staircase lies under the sphere by about one
    // lattice step; 3-D with 200 divisions within 1 %, 4-D with 24 within 8 %,
    // and converging.
    let closed3 = Dtlz2::<3>.analytic_hypervolume();
    assert!((closed3 - (1.1f64.powi(3) - std::f64::consts::PI / 6.0)).abs() < 1e-15);
    let coarse3 = front::hypervolume(&Dtlz2::<3>.analytic_front(100), &[1.1; 3]);
    let dense3 = front::hypervolume(&Dtlz2::<3>.analytic_front(200), &[1.1; 3]);
    eprintln!("DTLZ2-3: closed {closed3}, 100 divisions {coarse3}, 200 {dense3}");
    assert!(coarse3 < dense3 && dense3 < closed3 && dense3 > 0.99 * closed3);
    // 100 576 points (447 divisions): the 3-D sweep is O(n log n) (the
    // quadratic slicing it replaced took minutes here).
    let big = Dtlz2::<3>.analytic_front(447);
    let started = std::time::Instant::now();
    let dense3b = front::hypervolume(&big, &[1.1; 3]);
    let seconds = started.elapsed().as_secs_f64();
    eprintln!("DTLZ2-3: {} points, {dense3b} in {seconds:.3} s", big.len());
    assert!(dense3 < dense3b && dense3b < closed3 && seconds < 5.0);
    let closed4 = Dtlz2::<4>.analytic_hypervolume();
    let pi = std::f64::consts::PI;
    assert!((closed4 - (1.1f64.powi(4) - pi * pi / 32.0)).abs() < 1e-15);
    let coarse4 = front::hypervolume(&Dtlz2::<4>.analytic_front(12), &[1.1; 4]);
    let dense4 = front::hypervolume(&Dtlz2::<4>.analytic_front(24), &[1.1; 4]);
    eprintln!("DTLZ2-4: closed {closed4}, 12 divisions {coarse4}, 24 {dense4}");
    assert!(coarse4 < dense4 && dense4 < closed4 && dense4 > 0.92 * closed4);
}

#[test]
fn c2_dtlz2_front_has_four_patches() {
    let started = std::time::Instant::now();
    let hv = C2Dtlz2.analytic_hypervolume();
    let hv_half = front::hypervolume(&C2Dtlz2.analytic_front(500), &C2Dtlz2.reference());
    eprintln!(
        "C2-DTLZ2: {hv} in {:.2} s, at 500 divisions {hv_half}",
        started.elapsed().as_secs_f64()
    );
    // The lattice's staircase error halves with the step, as for DTLZ2.
    assert!(
        hv_half < hv && hv - hv_half < 2e-3 * hv,
        "{hv} vs {hv_half}"
    );
    let front = C2Dtlz2.analytic_front(200);
    assert!(front.iter().all(|f| c2_constraint(f, 0.4) <= 0.0));
    let a = 1.0 / 3f64.sqrt();
    let centres = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [a, a, a]];
    // Every front point within 0.4 of exactly one centre, every centre with
    // its share of points (the corner caps equal, the centre cap larger).
    let mut counts = [0usize; 4];
    for f in &front {
        let near: Vec<usize> = (0..4)
            .filter(|&c| {
                f.iter()
                    .zip(&centres[c])
                    .map(|(u, v)| (u - v).powi(2))
                    .sum::<f64>()
                    <= 0.16
            })
            .collect();
        assert_eq!(near.len(), 1, "{f:?} near {near:?}");
        counts[near[0]] += 1;
    }
    assert!(
        counts[0] == counts[1] && counts[1] == counts[2] && counts[0] > 100,
        "{counts:?}"
    );
    assert!(counts[3] > counts[0], "{counts:?}");
}

#[test]
fn kursawe_front_is_converged() {
    let reference = Kursawe.reference();
    let started = std::time::Instant::now();
    let default = Kursawe.analytic_hypervolume();
    let seconds = started.elapsed().as_secs_f64();
    // Two more refinement rounds: up by a few 1e-6 relative, no more.
    let denser: Vec<Vec<f64>> = kursawe_front_with(101, 12, 5000, 3)
        .into_iter()
        .map(|(f, _)| f.to_vec())
        .collect();
    let denser = front::hypervolume(&denser, &reference);
    eprintln!(
        "Kursawe: dense front in {seconds:.2} s, HV {default}; denser {denser} ({:e} relative)",
        (denser - default) / denser
    );
    assert!(
        default <= denser && denser - default < 1e-5 * denser,
        "{default} vs {denser}"
    );
    assert!((default - 37.34906).abs() < 1e-5, "{default}");
    // The isolated point x = 0 is on the front.
    assert!(
        Kursawe
            .analytic_front(Kursawe.density())
            .iter()
            .any(|f| f == &vec![-20.0, 0.0])
    );
}
