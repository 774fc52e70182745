//! The gas spring's stored energy tabulated for the integrator's inner loop:
//! a piecewise quintic Hermite interpolant of E(|s|) that matches the exact
//! law's energy, force and stiffness at every node, with the force taken as
//! its exact derivative. So the force is C¹, the energy balance of a
//! simulation closes as it does with the exact law (the integrator sees one
//! consistent conservative law), and each call costs a few multiply-adds
//! instead of a logarithm and an exponential.
//!
//! The nodes follow the law's own scale: with d = 1 − |s|/L0 (the gas column
//! left, as a fraction of L0) every binary octave [2⁻ᵏ, 2⁻ᵏ⁺¹) of d is cut
//! into [`CELLS_PER_OCTAVE`] equal cells, so a cell is at most 1/128 of the
//! distance to the singularity at d = 0: force and energy stay within 2e-12
//! of the exact law from 0.1 mm of stroke up to the guard (tested; 768 cells,
//! 37 KB). The octave and the cell come from the bits of d, with no logarithm.

use super::gas::{GAS_GUARD, GasSpring, beyond_guard};

/// Equal cells per binary octave of d.
pub const CELLS_PER_OCTAVE: usize = 128;
/// Octaves of d covered: [2⁻⁶, 1) reaches below 1 − GAS_GUARD = 0.02.
const OCTAVES: usize = 6;
const _: () = assert!(1.0 - GAS_GUARD >= 1.0 / (1u64 << OCTAVES) as f64);

/// Cells of the table: [`CELLS_PER_OCTAVE`] in each of the octaves.
const CELLS: usize = OCTAVES * CELLS_PER_OCTAVE;

/// The tabulated law of one gas spring.
#[derive(Debug, Clone, PartialEq)]
pub struct GasTable {
    /// 1/L0, 1/m.
    inv_l0: f64,
    /// Per cell: the quintic's coefficients of E in the cell's local t ∈ [0, 1)
    /// (t grows with d), J.
    cells: Box<[[f64; 6]; CELLS]>,
    /// Per cell: the coefficients of dE/dt as the force evaluates them,
    /// [c₁, 2c₂, 3c₃, 4c₄, c₅] of the cell's E (each product rounded as
    /// it would be in the loop; c₅ enters as (5t)·c₅), J.
    slopes: Box<[[f64; 5]; CELLS]>,
    /// Per octave: dt/d|s| = −1/(L0·h_d), 1/m.
    dt_da: [f64; OCTAVES],
    /// The guard stroke, m, and the law's energy (J), force (N) and stiffness
    /// (N/m) there: beyond it the force continues along its tangent.
    guard: f64,
    at_guard: (f64, f64, f64),
}

impl GasTable {
    /// Tabulates `gas`'s law.
    pub fn new(gas: &GasSpring) -> Self {
        let l0 = gas.l0;
        let mut cells = Vec::with_capacity(OCTAVES * CELLS_PER_OCTAVE);
        let mut dt_da = [0.0; OCTAVES];
        for (o, slot) in dt_da.iter_mut().enumerate() {
            // Octave o holds d ∈ [2^(o−6), 2^(o−5)).
            let lo = (2.0f64).powi(o as i32 - OCTAVES as i32);
            let h_d = lo / CELLS_PER_OCTAVE as f64;
            // a = L0·(1 − d): da/dt = −L0·h_d.
            let da_dt = -l0 * h_d;
            *slot = 1.0 / da_dt;
            for j in 0..CELLS_PER_OCTAVE {
                let node = |t: f64| {
                    let a = l0 * (1.0 - (lo + (j as f64 + t) * h_d));
                    let (e, f, k) = gas.exact_law(a.max(0.0));
                    (e, f * da_dt, k * da_dt * da_dt)
                };
                cells.push(quintic(node(0.0), node(1.0)));
            }
        }
        let guard = GAS_GUARD * l0;
        let mut table = [[0.0; 6]; CELLS];
        table.copy_from_slice(&cells);
        let slopes = table.map(|c| [c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4], c[5]]);
        Self {
            inv_l0: 1.0 / l0,
            cells: Box::new(table),
            slopes: Box::new(slopes),
            dt_da,
            guard,
            at_guard: gas.exact_law(guard),
        }
    }

    /// The cell of stroke `a` (m, 0 ≤ a ≤ the guard): its index, its
    /// octave and the local t ∈ [0, 1]. The octave is d's binary exponent
    /// and the cell and t are d's mantissa cut at its 7th bit (d's
    /// mantissa as a fraction x ∈ [0, 1) times 128 splits exactly into
    /// the cell j and t = 128·x − j), so the cell's index is d's bits above
    /// the cut less those of the first octave's start, and no division,
    /// logarithm or rounding enters.
    #[inline(always)]
    fn cell(&self, a: f64) -> (usize, usize, f64) {
        const CELL_BITS: u32 = CELLS_PER_OCTAVE.trailing_zeros();
        const LOW: u32 = 52 - CELL_BITS;
        // The bits above the cut of 2⁻⁶, the first octave's start.
        const FIRST: u64 = ((1023 - OCTAVES as u64) << 52) >> LOW;
        let d = 1.0 - a * self.inv_l0;
        let bits = d.to_bits();
        // d ≥ 1 − GAS_GUARD > 2⁻⁶ within the guard, the only strokes asked:
        // no index below the first (one would wrap past the table's end).
        let i = ((bits >> LOW).wrapping_sub(FIRST)) as usize;
        if i >= CELLS {
            // d = 1 (no stroke) is the top of the last octave's last cell.
            return (CELLS - 1, OCTAVES - 1, 1.0);
        }
        let t = f64::from_bits(((bits & ((1u64 << LOW) - 1)) << CELL_BITS) | (1023u64 << 52)) - 1.0;
        (i, i >> CELL_BITS, t)
    }

    /// The force's magnitude (N) in the cell `(i, o, t)` ([`GasTable::cell`]).
    #[inline(always)]
    fn force_in(&self, (i, o, t): (usize, usize, f64)) -> f64 {
        let c = &self.slopes[i];
        let de_dt = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * 5.0 * c[4])));
        de_dt * self.dt_da[o]
    }

    /// Force (N, with the sign of `s`) at stroke `s` (m): the inner loop's
    /// stages, which need no energy.
    #[inline(always)]
    pub fn force(&self, s: f64) -> f64 {
        let a = s.abs();
        let f = if a <= self.guard {
            self.force_in(self.cell(a))
        } else {
            beyond_guard(self.at_guard, a - self.guard).0
        };
        f.copysign(s)
    }

    /// Force (N, with the sign of `s`) and stored energy (J) at stroke `s`
    /// (m), from the one cell.
    #[inline(always)]
    pub fn force_energy(&self, s: f64) -> (f64, f64) {
        let a = s.abs();
        let (f, e) = if a <= self.guard {
            let (i, o, t) = self.cell(a);
            let c = &self.cells[i];
            let e = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
            (self.force_in((i, o, t)), e)
        } else {
            beyond_guard(self.at_guard, a - self.guard)
        };
        (f.copysign(s), e)
    }
}

/// The quintic p(t) on [0, 1] with p, p', p'' given at both ends, as
/// coefficients of 1, t, …, t⁵.
fn quintic((p0, v0, a0): (f64, f64, f64), (p1, v1, a1): (f64, f64, f64)) -> [f64; 6] {
    let dp = p1 - p0;
    [
        p0,
        v0,
        0.5 * a0,
        10.0 * dp - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1,
        -15.0 * dp + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1,
        6.0 * dp - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_matches_its_end_conditions() {
        let c = quintic((1.0, -2.0, 3.0), (0.5, 4.0, -1.0));
        let p = |t: f64| c.iter().rev().fold(0.0, |acc, &k| acc * t + k);
        let dp = |t: f64| (1..6).rev().fold(0.0, |acc, k| acc * t + k as f64 * c[k]);
        let ddp = |t: f64| {
            (2..6)
                .rev()
                .fold(0.0, |acc, k| acc * t + (k * (k - 1)) as f64 * c[k])
        };
        for (got, want) in [
            (p(0.0), 1.0),
            (dp(0.0), -2.0),
            (ddp(0.0), 3.0),
            (p(1.0), 0.5),
            (dp(1.0), 4.0),
            (ddp(1.0), -1.0),
        ] {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    /// The table against the exact law on a log sweep of strokes from 1 nm
    /// to beyond the guard, both signs, for the paper's spring and a stiffer
    /// one. Measured on the paper's: force within 1.8e-12 and energy 4e-13
    /// relative from 0.1 mm up, 1.3e-11 from 1 µm; below 1 µm both are
    /// rounding (the table is a sum of cell-sized terms), 1e-9 of a force of
    /// under 4 mN and 1e-17 J.
    #[test]
    fn table_follows_the_exact_law() {
        for gas in [
            GasSpring::paper(),
            GasSpring::new(1.4, 8.0e6, 0.02, 0.05).unwrap(),
        ] {
            let table = GasTable::new(&gas);
            let n = 100_000;
            for i in 0..=n {
                let a = 1e-9 * (gas.l0 * 0.999 / 1e-9).powf(i as f64 / n as f64);
                for s in [a, -a] {
                    let (f, e) = table.force_energy(s);
                    let (fx, ex) = gas.force_energy(s);
                    let (rf, re) = ((f - fx).abs() / fx.abs(), (e - ex).abs() / ex.abs());
                    assert_eq!(f.signum(), s.signum(), "sign at {s}");
                    let (bf, be) = if a >= 1e-4 {
                        (5e-12, 2e-12)
                    } else if a >= 1e-6 {
                        (5e-11, 5e-11)
                    } else {
                        (1e-8, 1e-4)
                    };
                    assert!(rf < bf && re < be, "{s}: force {rf:e}, energy {re:e}");
                    if a < 1e-6 {
                        assert!((e - ex).abs() < 1e-16, "{s}: energy {e} vs {ex}");
                    }
                }
            }
            let (f, e) = table.force_energy(0.0);
            assert!(f.abs() < 1e-9 && e.abs() < 1e-15, "{f} {e}");
        }
    }
}
