//! The estimators against closed forms: Ishigami, Sobol's g-function, and
//! a linear function whose elementary effects are its slopes.

use super::morris::{self, MorrisDesign};
use super::sobol::{self, SaltelliDesign};
use super::{Bootstrap, SensitivityError};
use std::f64::consts::PI;

/// Ishigami (a = 7, b = 0.1) on [−π, π]³, from the unit box.
fn ishigami(u: &[f64]) -> f64 {
    let x: Vec<f64> = u.iter().map(|u| -PI + 2.0 * PI * u).collect();
    x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin()
}

#[test]
fn ishigami_indices_match_the_closed_form_within_0_01() {
    // Closed form (Ishigami & Homma 1990; Sobol' & Levitan 1999).
    let (s1, st) = ([0.3139, 0.4424, 0.0], [0.5576, 0.4424, 0.2437]);
    let design = SaltelliDesign::new(3, 8192, false).unwrap();
    let s = sobol::indices_of(ishigami, &design, 1, &Bootstrap::default()).unwrap();
    for i in 0..3 {
        assert!(
            (s.s1[i] - s1[i]).abs() < 0.01,
            "S1[{i}] {} vs {}",
            s.s1[i],
            s1[i]
        );
        assert!(
            (s.st[i] - st[i]).abs() < 0.01,
            "ST[{i}] {} vs {}",
            s.st[i],
            st[i]
        );
        // The intervals are real and cover the error at 8192 points.
        assert!(s.s1_conf[i] > 0.0 && s.st_conf[i] > 0.0, "{s:?}");
        assert!((s.st[i] - st[i]).abs() < 2.0 * s.st_conf[i] + 1e-3, "{s:?}");
    }
    // Variance of Ishigami: a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2.
    let v = 49.0 / 8.0 + 0.1 * PI.powi(4) / 5.0 + 0.01 * PI.powi(8) / 18.0 + 0.5;
    assert!((s.variance / v - 1.0).abs() < 0.01, "{} vs {v}", s.variance);
}

#[test]
fn ishigami_second_order_finds_the_one_interaction() {
    // S₁₃ = V₁₃/V (the only interaction): ST₁ − S₁ = 0.2437; S₁₂ = S₂₃ = 0.
    let design = SaltelliDesign::new(3, 8192, true).unwrap();
    let s = sobol::indices_of(ishigami, &design, 1, &Bootstrap::default()).unwrap();
    let s2 = s.s2.unwrap();
    let pairs: Vec<_> = sobol::pairs(3).collect();
    assert_eq!(pairs, [(0, 1), (0, 2), (1, 2)]);
    assert!((s2[1] - 0.2437).abs() < 0.02, "{s2:?}");
    assert!(s2[0].abs() < 0.02 && s2[2].abs() < 0.02, "{s2:?}");
}

#[test]
fn g_function_indices_match_the_closed_form() {
    let a = [0.0, 1.0, 4.5, 9.0, 99.0];
    let g = |x: &[f64]| {
        x.iter()
            .zip(a)
            .map(|(x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a))
            .product::<f64>()
    };
    let vi: Vec<f64> = a
        .iter()
        .map(|a| 1.0 / (3.0 * (1.0 + a) * (1.0 + a)))
        .collect();
    let v = vi.iter().map(|v| 1.0 + v).product::<f64>() - 1.0;
    let design = SaltelliDesign::new(5, 8192, false).unwrap();
    let s = sobol::indices_of(g, &design, 3, &Bootstrap::default()).unwrap();
    for i in 0..5 {
        let s1 = vi[i] / v;
        let st = vi[i]
            * vi.iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, v)| 1.0 + v)
                .product::<f64>()
            / v;
        assert!((s.s1[i] - s1).abs() < 0.01, "S1[{i}] {} vs {s1}", s.s1[i]);
        assert!((s.st[i] - st).abs() < 0.01, "ST[{i}] {} vs {st}", s.st[i]);
    }
}

#[test]
fn an_input_the_function_ignores_has_indices_exactly_zero() {
    let design = SaltelliDesign::new(3, 256, true).unwrap();
    let s = sobol::indices_of(|x| x[0] * x[2] + x[0], &design, 5, &Bootstrap::default()).unwrap();
    assert_eq!(
        (s.s1[1], s.st[1], s.s1_conf[1], s.st_conf[1]),
        (0.0, 0.0, 0.0, 0.0)
    );
    // A constant output: every index zero, no NaN.
    let c = sobol::indices_of(|_| 3.0, &design, 5, &Bootstrap::default()).unwrap();
    assert!(c.s1.iter().chain(&c.st).all(|v| *v == 0.0) && c.variance == 0.0);
}

#[test]
fn the_design_is_saltelli_s_layout_and_any_piece_is_the_same_rows() {
    let design = SaltelliDesign::new(2, 4, true).unwrap();
    assert_eq!((design.step(), design.len()), (6, 24));
    let all = design.rows(0..24, 9);
    let base = pareto_search::sample::sobol(4, 4, 9);
    for j in 0..4 {
        let (a, b) = (&base[j][..2], &base[j][2..]);
        let rows = &all[6 * j..6 * j + 6];
        assert_eq!(rows[0], a);
        assert_eq!(rows[1], [b[0], a[1]]);
        assert_eq!(rows[2], [a[0], b[1]]);
        assert_eq!(rows[3], [a[0], b[1]]);
        assert_eq!(rows[4], [b[0], a[1]]);
        assert_eq!(rows[5], b);
    }
    assert_eq!(design.rows(5..17, 9), all[5..17]);
}

#[test]
fn designs_and_settings_out_of_range_are_refused() {
    assert_eq!(
        SaltelliDesign::new(3, 1000, false),
        Err(SensitivityError::Base(1000))
    );
    assert_eq!(
        SaltelliDesign::new(0, 8, false),
        Err(SensitivityError::Dimensions(0))
    );
    assert_eq!(
        MorrisDesign::new(3, 10, 5),
        Err(SensitivityError::Levels(5))
    );
    assert_eq!(
        MorrisDesign::new(3, 1, 4),
        Err(SensitivityError::Trajectories(1))
    );
    let d = SaltelliDesign::new(2, 4, false).unwrap();
    let boot = Bootstrap::default();
    assert!(matches!(
        sobol::analyse(&d, &[0.0; 3], &boot),
        Err(SensitivityError::Outputs { .. })
    ));
    let mut y = vec![1.0; 16];
    y[7] = f64::NAN;
    assert_eq!(
        sobol::analyse(&d, &y, &boot),
        Err(SensitivityError::NotFinite { row: 7 })
    );
    let bad = Bootstrap {
        confidence: 1.0,
        ..boot
    };
    assert_eq!(
        sobol::analyse(&d, &[1.0; 16], &bad),
        Err(SensitivityError::Confidence(1.0))
    );
}

#[test]
fn morris_effects_of_a_linear_function_are_its_slopes() {
    let slopes = [3.0, -2.0, 0.0, 0.5];
    let f = |x: &[f64]| x.iter().zip(slopes).map(|(x, s)| x * s).sum::<f64>();
    let design = MorrisDesign::new(4, 20, 4).unwrap();
    let m = morris::indices_of(f, &design, 11, &Bootstrap::default()).unwrap();
    for (i, slope) in slopes.into_iter().enumerate() {
        // An effect per unit of the normalised input: the slope itself.
        assert!((m.mu[i] - slope).abs() < 1e-12, "{m:?}");
        assert!((m.mu_star[i] - slope.abs()).abs() < 1e-12, "{m:?}");
        assert!(m.sigma[i] < 1e-12 && m.mu_star_conf[i] < 1e-12, "{m:?}");
    }
}

#[test]
fn morris_trajectories_stay_on_the_grid_and_move_each_input_once() {
    let design = MorrisDesign::new(5, 50, 4).unwrap();
    let x = design.rows(0..design.len(), 2);
    let levels = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
    for p in &x {
        for v in p {
            assert!(levels.iter().any(|l| (l - v).abs() < 1e-15), "{v}");
        }
    }
    // effects() checks one-at-a-time moves; a swapped row breaks it.
    let y: Vec<f64> = x.iter().map(|p| p.iter().sum()).collect();
    assert!(morris::effects(&design, &x, &y).is_ok());
    let mut bad = x.clone();
    bad.swap(1, 2);
    assert!(matches!(
        morris::effects(&design, &bad, &y),
        Err(SensitivityError::NotOneAtATime { .. })
    ));
    // Pieces of the design are the same rows.
    assert_eq!(design.rows(7..40, 2), x[7..40]);
    // Both directions and every base level occur.
    let ups = (0..50)
        .filter(|t| x[t * 6 + 5].iter().sum::<f64>() > x[t * 6].iter().sum::<f64>())
        .count();
    assert!(ups > 5 && ups < 45, "{ups}");
}

#[test]
fn morris_ranks_ishigami_as_the_literature_does() {
    // μ*: x₁ and x₂ matter, x₃ matters only through x₁ (large σ, μ ≈ 0 for x₃).
    let design = MorrisDesign::new(3, 400, 4).unwrap();
    let m = morris::indices_of(ishigami, &design, 4, &Bootstrap::default()).unwrap();
    assert!(
        m.mu_star[0] > m.mu_star[2] && m.mu_star[1] > m.mu_star[2],
        "{m:?}"
    );
    assert!(m.sigma[2] > 0.5 * m.mu_star[2], "{m:?}");
    // x₂'s effect is even in sin²: μ ≈ 0 though μ* is large.
    assert!(m.mu[1].abs() < 0.25 * m.mu_star[1], "{m:?}");
}
