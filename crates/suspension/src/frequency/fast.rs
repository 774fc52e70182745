//! The generic moments kernel: band sums of a traditional/HVRS pair by
//! moments, from any networks' [`TransferSet`]s. [`FrequencyModel`]'s
//! evaluation runs the compiled closed forms of [`super::compiled`] instead;
//! this kernel is their oracle (`FrequencyModel::evaluate_with_sets`).
//!
//! [`FrequencyModel`]: super::FrequencyModel
//!
//! Every unblended |H|² of a network is P(x)/(x^q·D(x)) with x = ω², D the
//! squared magnitude of the determinant and P a polynomial per output
//! (q = 1 when the denominator keeps a factor s). Its band integral is
//! therefore a fixed combination of the network's moments
//!
//! ```text
//! Mₘ = Σᵢ wᵢ xᵢᵐ / D(xᵢ),   m = −1, 0, 1, …
//! ```
//!
//! so the loop over frequencies computes only D, one division and the
//! moments per network, whatever the number of outputs; each output's sum is
//! Σₘ cₘ Mₘ₋q afterwards. What needs |H| itself is computed only where it is
//! asked for: the square roots of the average amplitudes ([`Needs::means`]),
//! and the paper's P(H) blend in the blocks of [`LANES`] frequencies where
//! some lane has P < 1 (the test Sh² > Mh² is division-free). Elsewhere the
//! blended integrand equals the HVRS one exactly, so the blended sums are the
//! HVRS sums plus the corrections of those lanes.
//!
//! No fused multiply-add: the AVX2 and AVX-512 builds compute exactly what
//! the portable build computes, lane by lane (results are bitwise identical
//! across instruction sets and thread counts).

// Explicit lane indices over fixed-size blocks are the idiom the
// auto-vectoriser turns into packed arithmetic.
#![allow(clippy::needless_range_loop)]

use super::blend::Blend;
use super::grid::{FrequencyGrid, LANES};
use super::transfer::TransferSet;
use crate::network::{Network, OutputKind, PerOutput};
use crate::poly::CAPACITY;

pub use super::baseline::{BandSums, PairSums};

const KINDS: usize = OutputKind::COUNT;
/// Outputs whose average amplitude is a metric (acceleration, load, deflection).
const AVERAGED: usize = 3;
const DEFORMATION: usize = OutputKind::HvrsDeformation.index();
const ACCEL: usize = OutputKind::SprungAcceleration.index();
const HVRS_ONLY: [usize; 2] = [OutputKind::HvrsVelocity.index(), DEFORMATION];
/// Moments M₋₁ … M_{CAPACITY−1}.
const MOMENTS: usize = CAPACITY + 1;

type Block = [f64; LANES];

/// What a call computes besides the unblended mean squares (always there).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Needs {
    /// The average amplitudes (a square root per output per frequency).
    pub means: bool,
    /// The blend (with the model's reading); `false` leaves `blended` equal
    /// to the unblended HVRS.
    pub blend: bool,
    /// The traditional car's own sums; `false` leaves them NaN (a search
    /// of the HVRS needs the traditional car only where the blend mixes it
    /// in, and then only at those frequencies).
    pub traditional: bool,
    /// The comfort sum, ISO 2631-1's Wk-weighted acceleration
    /// ([`BandSums::comfort`]: its own moments, one more dot product per
    /// moment and frequency); `false` leaves it NaN.
    pub comfort: bool,
}

impl Needs {
    /// Everything.
    pub const ALL: Needs = Needs {
        means: true,
        blend: true,
        traditional: true,
        comfort: true,
    };
}

/// The traditional car of a pair, as the kernel receives it: its transfer
/// set, or its network to build the set from only when the kernel needs it
/// ([`Needs::traditional`], or a frequency where the blend mixes it in).
#[derive(Clone, Copy)]
pub enum Traditional<'a> {
    /// Built already.
    Set(&'a TransferSet),
    /// Built on demand.
    Network(&'a Network),
}

impl Traditional<'_> {
    fn net(self) -> Net {
        match self {
            Traditional::Set(s) => Net::new(s),
            Traditional::Network(n) => Net::new(&TransferSet::new(n)),
        }
    }
}

/// One output: P(x) and whether the denominator keeps x.
#[derive(Debug, Clone, Copy)]
struct Out {
    p: [f64; CAPACITY],
    len: usize,
    over_x: bool,
}

/// One network's polynomials.
struct Net {
    den: [f64; CAPACITY],
    den_len: usize,
    outputs: [Option<Out>; KINDS],
    /// Highest power of x any moment needs, plus one.
    moments: usize,
}

impl Net {
    fn new(set: &TransferSet) -> Self {
        let d = set.determinant_abs2.coeffs();
        let mut den = [0.0; CAPACITY];
        den[..d.len()].copy_from_slice(d);
        let mut outputs = [None; KINDS];
        let mut moments = 1;
        for kind in OutputKind::ALL {
            if let Some(f) = set.factored(kind) {
                let base = &set.bases()[f.base];
                let prod = &base.numerator_abs2 * &f.multiplier_abs2;
                let c = prod.coeffs();
                let mut p = [0.0; CAPACITY];
                p[..c.len()].copy_from_slice(c);
                moments = moments.max(c.len());
                outputs[kind.index()] = Some(Out {
                    p,
                    len: c.len(),
                    over_x: base.over_s,
                });
            }
        }
        Self {
            den,
            den_len: d.len(),
            outputs,
            moments,
        }
    }
}

/// The blocks of a slice (its length a multiple of [`LANES`]).
#[inline(always)]
fn lanes(s: &[f64]) -> impl Iterator<Item = &Block> {
    s.chunks_exact(LANES).filter_map(|c| c.try_into().ok())
}

/// The blocks of a slice, mutably.
#[inline(always)]
fn lanes_mut(s: &mut [f64]) -> impl Iterator<Item = &mut Block> {
    s.chunks_exact_mut(LANES).filter_map(|c| c.try_into().ok())
}

/// Σ cₖ xᵏ at one point (Horner).
#[inline(always)]
fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}

/// Band sums of the traditional suspension, the HVRS and the blend.
///
/// `mh` = u_h·M is the blend's amplitude limit (ignored without a blend).
/// Dispatched at run time to AVX-512 or AVX2 where present; the results are
/// bitwise those of [`pair_sums_portable`].
pub fn pair_sums(
    traditional: &TransferSet,
    hvrs: &TransferSet,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
    needs: Needs,
) -> PairSums {
    pair_sums_with(Traditional::Set(traditional), hvrs, grid, blend, mh, needs)
}

dispatched! {
    /// [`pair_sums`] with the traditional car built only if needed.
    pub fn pair_sums_with(
        traditional: Traditional,
        hvrs: &TransferSet,
        grid: &FrequencyGrid,
        blend: Blend,
        mh: f64,
        needs: Needs,
    ) -> PairSums = kernel;
}

/// [`pair_sums`] compiled for the baseline instruction set only.
pub fn pair_sums_portable(
    traditional: &TransferSet,
    hvrs: &TransferSet,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
    needs: Needs,
) -> PairSums {
    kernel(Traditional::Set(traditional), hvrs, grid, blend, mh, needs)
}

/// One network's pass over the grid: its moments, its average amplitudes
/// (when asked) and, for the HVRS with a blend, the grid points where P < 1.
struct Pass {
    /// M₋₁, then M₀ … M_{P−1}.
    moments: [f64; MOMENTS],
    /// The same with the weights times |Wk|², when asked.
    comfort: Option<[f64; MOMENTS]>,
    means: [f64; AVERAGED],
    blended: Vec<usize>,
}

impl Pass {
    fn reduce(&self, net: &Net) -> BandSums {
        // P(x)/(xᵠD): Σ cₖ M_{k−q}; M₋₁ is at index 0.
        let combine = |o: &Option<Out>, m: &[f64; MOMENTS]| match o {
            Some(o) => (0..o.len)
                .map(|k| o.p[k] * m[k + 1 - usize::from(o.over_x)])
                .sum(),
            None => 0.0,
        };
        BandSums {
            squares: PerOutput::from_fn(|kind| combine(&net.outputs[kind.index()], &self.moments)),
            means: self.means,
            comfort: self
                .comfort
                .as_ref()
                .map_or(f64::NAN, |m| combine(&net.outputs[ACCEL], m)),
        }
    }
}

/// What the HVRS pass tests for the blend: P_def and Mh² (and the reading).
#[derive(Clone, Copy)]
struct BlendTest<'a> {
    def: &'a Out,
    mh2: f64,
    displacement: bool,
}

/// One network's pass over the grid, in simple streaming loops that keep a
/// single block of accumulators each (so they stay in vector registers):
/// D and w/D per frequency, then each moment as a dot product with the
/// powers of x built in place.
#[inline(always)]
fn pass_for(
    net: &Net,
    grid: &FrequencyGrid,
    (means, comfort): (bool, bool),
    blend: Option<BlendTest>,
) -> Pass {
    let n = grid.x.len();
    let blocks = n / LANES;
    let x = &grid.x[..blocks * LANES];
    let ix = &grid.inv_x[..blocks * LANES];
    let (wi, dv) = weights_over_d(&net.den[..net.den_len], x, &grid.trapezoid, ix);
    let moments = moments(net.moments, &wi, x, ix);
    let comfort = comfort.then(|| {
        let wc: Vec<f64> = wi.iter().zip(&grid.wk2).map(|(w, c)| w * c).collect();
        self::moments(net.moments, &wc, x, ix)
    });
    let mut avg = [0.0; AVERAGED];
    if means {
        for (avg, o) in avg.iter_mut().zip(&net.outputs) {
            *avg = match o {
                Some(o) if o.over_x => mean_amplitude::<true>(o, x, ix, &dv, &grid.mean),
                Some(o) => mean_amplitude::<false>(o, x, ix, &dv, &grid.mean),
                None => 0.0,
            };
        }
    }
    let blended = match blend {
        Some(t) if t.displacement => blend_points::<true>(t, x, &dv, &grid.mean),
        Some(t) => blend_points::<false>(t, x, &dv, &grid.mean),
        None => Vec::new(),
    };
    Pass {
        moments,
        comfort,
        means: avg,
        blended,
    }
}

/// w/D and D per frequency of `x` (D from its coefficients `den`; `w` the
/// trapezoid weights, `ix` 1/x, which only sets the length).
#[inline(always)]
fn weights_over_d(den: &[f64], x: &[f64], w: &[f64], ix: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut wi = vec![0.0; x.len()];
    let mut dv = vec![0.0; x.len()];
    for ((wi, dv), ((x, w), _)) in lanes_mut(&mut wi)
        .zip(lanes_mut(&mut dv))
        .zip(lanes(x).zip(lanes(w)).zip(lanes(ix)))
    {
        let mut d = [0.0; LANES];
        for &c in den.iter().rev() {
            for l in 0..LANES {
                d[l] = d[l] * x[l] + c;
            }
        }
        for l in 0..LANES {
            dv[l] = d[l];
            wi[l] = w[l] / d[l];
        }
    }
    (wi, dv)
}

/// M₋₁ and M₀ … M_{count−1} from w/D (`wi`) per frequency of `x` (`ix` 1/x).
#[inline(always)]
fn moments(count: usize, wi: &[f64], x: &[f64], ix: &[f64]) -> [f64; MOMENTS] {
    let mut moments = [0.0; MOMENTS];
    // M₋₁ = Σ wᵢ/(xᵢ Dᵢ).
    let mut acc = [0.0; LANES];
    for (wi, ix) in lanes(wi).zip(lanes(ix)) {
        for l in 0..LANES {
            acc[l] += wi[l] * ix[l];
        }
    }
    moments[0] = acc.iter().sum();
    // Mₘ = Σ wᵢ xᵢᵐ/Dᵢ, the powers built in place in `t`.
    let mut t = wi.to_vec();
    for m in 0..count {
        let mut acc = [0.0; LANES];
        for (t, x) in lanes_mut(&mut t).zip(lanes(x)) {
            for l in 0..LANES {
                acc[l] += t[l];
                t[l] *= x[l];
            }
        }
        moments[m + 1] = acc.iter().sum();
    }
    moments
}

/// Σ cₖ xᵏ per lane (Horner).
#[inline(always)]
fn horner_block(c: &[f64], x: &Block) -> Block {
    let mut p = [0.0; LANES];
    for &a in c.iter().rev() {
        for l in 0..LANES {
            p[l] = p[l] * x[l] + a;
        }
    }
    p
}

/// Σ w̄·|H| of output `o` over the frequencies of `x` (`ix` 1/x, `dv` D,
/// `mean` the weights w̄); `OVER_X`, the output's `over_x`, a parameter so
/// that the loop has no test.
#[inline(always)]
fn mean_amplitude<const OVER_X: bool>(
    o: &Out,
    x: &[f64],
    ix: &[f64],
    dv: &[f64],
    mean: &[f64],
) -> f64 {
    let c = &o.p[..o.len];
    let mut acc = [0.0; LANES];
    for (((x, ix), d), wm) in lanes(x).zip(lanes(ix)).zip(lanes(dv)).zip(lanes(mean)) {
        let p = horner_block(c, x);
        for l in 0..LANES {
            let h2 = p[l] / d[l] * if OVER_X { ix[l] } else { 1.0 };
            acc[l] += wm[l] * h2.sqrt();
        }
    }
    acc.iter().sum()
}

/// The grid points of `x` (D `dv`, mean weights `mean`) where the blend
/// test `t` flags P < 1, in order; `DISPLACEMENT`, the test's reading, a
/// parameter so that the loop has no test.
#[inline(always)]
fn blend_points<const DISPLACEMENT: bool>(
    t: BlendTest,
    x: &[f64],
    dv: &[f64],
    mean: &[f64],
) -> Vec<usize> {
    let mut blended = Vec::new();
    let c = &t.def.p[..t.def.len];
    for (b, ((x, d), wm)) in lanes(x).zip(lanes(dv)).zip(lanes(mean)).enumerate() {
        // Sh² > Mh² ⇔ P_def(x)·(x for the displacement reading) > Mh²·D.
        let num = horner_block(c, x);
        let mut over = [false; LANES];
        for l in 0..LANES {
            let sh2 = if DISPLACEMENT { num[l] * x[l] } else { num[l] };
            over[l] = (sh2 > t.mh2 * d[l]) & (wm[l] > 0.0);
        }
        if over.iter().any(|o| *o) {
            blended.extend((0..LANES).filter(|&l| over[l]).map(|l| b * LANES + l));
        }
    }
    blended
}

/// |H|² of every output of a network at one frequency.
#[inline(always)]
fn point_abs2(net: &Net, x: f64) -> [f64; KINDS] {
    let inv = 1.0 / horner(&net.den[..net.den_len], x);
    let mut out = [0.0; KINDS];
    for k in 0..KINDS {
        if let Some(o) = &net.outputs[k] {
            out[k] = horner(&o.p[..o.len], x) * inv / if o.over_x { x } else { 1.0 };
        }
    }
    out
}

#[inline(always)]
fn kernel(
    traditional: Traditional,
    hvrs: &TransferSet,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
    needs: Needs,
) -> PairSums {
    let nh = Net::new(hvrs);
    let def = nh.outputs[DEFORMATION].filter(|_| needs.blend && blend != Blend::None);
    let test = def.as_ref().map(|def| BlendTest {
        def,
        mh2: mh * mh,
        displacement: blend == Blend::Displacement,
    });
    let asked = (needs.means, needs.comfort);
    let ph = pass_for(&nh, grid, asked, test);
    let nt = (needs.traditional || !ph.blended.is_empty()).then(|| traditional.net());
    let traditional = match &nt {
        Some(nt) if needs.traditional => pass_for(nt, grid, asked, None).reduce(nt),
        _ => BandSums::NOT_COMPUTED,
    };
    let hvrs = ph.reduce(&nh);
    let mut blended = hvrs;
    if let (Some(_), Some(nt)) = (def, &nt) {
        let mut corr_squares = [0.0; KINDS];
        let mut corr_means = [0.0; AVERAGED];
        let mut corr_comfort = 0.0;
        for &i in &ph.blended {
            let (x, w, wm) = (grid.x[i], grid.trapezoid[i], grid.mean[i]);
            let (ht, hh) = (point_abs2(nt, x), point_abs2(&nh, x));
            let sh2 = if blend == Blend::Displacement {
                hh[DEFORMATION] * x
            } else {
                hh[DEFORMATION]
            };
            let p = mh / sh2.sqrt();
            for k in 0..KINDS {
                if HVRS_ONLY.contains(&k) {
                    corr_squares[k] += w * (p * p - 1.0) * hh[k];
                    continue;
                }
                let h = hh[k].sqrt();
                let bl = p * h + (1.0 - p) * ht[k].sqrt();
                corr_squares[k] += w * (bl * bl - hh[k]);
                if k < AVERAGED && needs.means {
                    corr_means[k] += wm * (bl - h);
                }
                if k == ACCEL && needs.comfort {
                    corr_comfort += grid.trapezoid_wk[i] * (bl * bl - hh[k]);
                }
            }
        }
        for (k, kind) in OutputKind::ALL.into_iter().enumerate() {
            blended.squares[kind] += corr_squares[k];
        }
        for k in 0..AVERAGED {
            blended.means[k] += corr_means[k];
        }
        blended.comfort += corr_comfort;
    }
    PairSums {
        traditional,
        hvrs,
        blended,
        blended_points: ph.blended.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::frequency::blend::probability;
    use crate::frequency::reference::output_response;
    use crate::vehicle::Vehicle;

    /// The paper's cars with a design off the paper's (every HVRS element
    /// matters), and a small grid that is not a whole number of blocks.
    fn cars() -> (Network, Network, FrequencyGrid) {
        let vehicle = Vehicle::paper();
        let design = Design::new(1.2, 3.0, 0.05, 0.1, 0.3).expect("a design");
        let traditional =
            Network::traditional(&vehicle, vehicle.shock_absorber_for(0.3)).expect("a network");
        let hvrs = Network::hvrs(&vehicle, &design.physical(&vehicle)).expect("a network");
        let grid = FrequencyGrid::logarithmic(0.3, 40.0, 21).expect("a grid");
        (traditional, hvrs, grid)
    }

    /// |H(fᵢ)| of every output of a network by a complex solve at each grid
    /// point (`None` for outputs it lacks).
    fn amplitudes(net: &Network, grid: &FrequencyGrid) -> Vec<Option<Vec<f64>>> {
        OutputKind::ALL
            .iter()
            .map(|&kind| {
                let out = net.output(kind).ok()?;
                Some(
                    grid.hz()
                        .iter()
                        .map(|&f| output_response(net, &out, f).expect("solves").norm())
                        .collect(),
                )
            })
            .collect()
    }

    /// Σ wᵢ aᵢ² and Σ aᵢ/N.
    fn quadrature(a: &[f64], grid: &FrequencyGrid) -> (f64, f64) {
        let squares = a.iter().zip(grid.weights()).map(|(a, w)| w * a * a).sum();
        (squares, a.iter().sum::<f64>() / a.len() as f64)
    }

    fn close(a: f64, b: f64, what: &str) {
        assert!(
            (a - b).abs() <= 1e-9 * b.abs().max(1e-300),
            "{what}: {a} vs {b}"
        );
    }

    fn check(sums: &BandSums, amplitudes: &[Option<Vec<f64>>], grid: &FrequencyGrid, who: &str) {
        for kind in OutputKind::ALL {
            match &amplitudes[kind.index()] {
                Some(a) => {
                    let (squares, mean) = quadrature(a, grid);
                    close(
                        sums.squares[kind],
                        squares,
                        &format!("{who} {}", kind.name()),
                    );
                    if kind.index() < AVERAGED {
                        close(
                            sums.means[kind.index()],
                            mean,
                            &format!("{who} mean {}", kind.name()),
                        );
                    }
                }
                None => assert_eq!(sums.squares[kind], 0.0, "{who} {}", kind.name()),
            }
        }
    }

    #[test]
    fn the_moments_are_a_quadrature_of_the_complex_solves() {
        let (traditional, hvrs, grid) = cars();
        let sums = pair_sums(
            &TransferSet::new(&traditional),
            &TransferSet::new(&hvrs),
            &grid,
            Blend::None,
            0.0,
            Needs::ALL,
        );
        check(
            &sums.traditional,
            &amplitudes(&traditional, &grid),
            &grid,
            "traditional",
        );
        check(&sums.hvrs, &amplitudes(&hvrs, &grid), &grid, "HVRS");
        assert_eq!(sums.blended, sums.hvrs);
        assert_eq!(sums.blended_points, 0);
    }

    #[test]
    fn each_moment_is_its_weighted_sum() {
        let (_, hvrs, grid) = cars();
        let set = TransferSet::new(&hvrs);
        let net = Net::new(&set);
        let pass = pass_for(&net, &grid, (false, false), None);
        let d = set.determinant_abs2.coeffs();
        for m in -1..net.moments as i32 {
            let direct: f64 = grid
                .x
                .iter()
                .zip(&grid.trapezoid)
                .map(|(x, w)| w * x.powi(m) / horner(d, *x))
                .sum();
            close(pass.moments[(m + 1) as usize], direct, &format!("M{m}"));
        }
    }

    #[test]
    fn the_blend_is_a_quadrature_of_the_blended_amplitudes() {
        let (traditional, hvrs, grid) = cars();
        let (at, ah) = (amplitudes(&traditional, &grid), amplitudes(&hvrs, &grid));
        let def = ah[DEFORMATION].as_ref().expect("an HVRS deformation");
        for blend in [Blend::Velocity, Blend::Displacement] {
            let sh = |i: usize| {
                let w = 2.0 * std::f64::consts::PI * grid.hz()[i];
                if blend == Blend::Displacement {
                    def[i] * w
                } else {
                    def[i]
                }
            };
            // A limit that about half the grid exceeds (between two
            // levels: at a tie the kernel's division-free test may round
            // either way).
            let mut levels: Vec<f64> = (0..grid.len()).map(sh).collect();
            levels.sort_by(f64::total_cmp);
            let n = grid.len() / 2;
            let mh = (levels[n] * levels[n + 1]).sqrt();
            let p: Vec<f64> = (0..grid.len()).map(|i| probability(sh(i), mh)).collect();
            let mut expected = BandSums::default();
            for kind in OutputKind::ALL {
                let k = kind.index();
                let h = ah[k].as_ref().expect("every output on the HVRS");
                let blended: Vec<f64> = match &at[k] {
                    Some(t) => (0..grid.len())
                        .map(|i| p[i] * h[i] + (1.0 - p[i]) * t[i])
                        .collect(),
                    None => (0..grid.len()).map(|i| p[i] * h[i]).collect(),
                };
                let (squares, mean) = quadrature(&blended, &grid);
                expected.squares[kind] = squares;
                if k < AVERAGED {
                    expected.means[k] = mean;
                }
            }
            let sums = pair_sums(
                &TransferSet::new(&traditional),
                &TransferSet::new(&hvrs),
                &grid,
                blend,
                mh,
                Needs::ALL,
            );
            let over = p.iter().filter(|p| **p < 1.0).count();
            assert_eq!(sums.blended_points, over, "{}", blend.name());
            assert!(over > 0 && over < grid.len());
            for kind in OutputKind::ALL {
                let what = format!("{} {}", blend.name(), kind.name());
                close(sums.blended.squares[kind], expected.squares[kind], &what);
            }
            for k in 0..AVERAGED {
                close(
                    sums.blended.means[k],
                    expected.means[k],
                    &format!("{} mean {k}", blend.name()),
                );
            }
        }
    }

    #[test]
    fn needs_leave_out_what_is_not_asked_for_and_change_nothing_else() {
        let (traditional, hvrs, grid) = cars();
        let (st, sh) = (TransferSet::new(&traditional), TransferSet::new(&hvrs));
        let mh = 1e-3;
        let all = pair_sums(&st, &sh, &grid, Blend::Velocity, mh, Needs::ALL);
        assert_eq!(
            all,
            pair_sums_portable(&st, &sh, &grid, Blend::Velocity, mh, Needs::ALL)
        );
        let lazy = pair_sums_with(
            Traditional::Network(&traditional),
            &sh,
            &grid,
            Blend::Velocity,
            mh,
            Needs::ALL,
        );
        assert_eq!(all, lazy);
        let hvrs_only = Needs {
            traditional: false,
            ..Needs::ALL
        };
        let some = pair_sums(&st, &sh, &grid, Blend::Velocity, mh, hvrs_only);
        assert!(some.traditional.squares.iter().all(|(_, v)| v.is_nan()));
        assert_eq!((some.hvrs, some.blended), (all.hvrs, all.blended));
        let unblended = Needs {
            blend: false,
            ..Needs::ALL
        };
        let plain = pair_sums(&st, &sh, &grid, Blend::Velocity, mh, unblended);
        assert_eq!((plain.blended, plain.blended_points), (all.hvrs, 0));
        let no_means = Needs {
            means: false,
            ..Needs::ALL
        };
        let squares = pair_sums(&st, &sh, &grid, Blend::Velocity, mh, no_means);
        assert_eq!(squares.hvrs.squares, all.hvrs.squares);
        assert_eq!(squares.hvrs.means, [0.0; AVERAGED]);
        // A limit every point exceeds blends every point, and not the
        // padding of the last block.
        let everywhere = pair_sums(&st, &sh, &grid, Blend::Velocity, 1e-12, Needs::ALL);
        assert_eq!(everywhere.blended_points, grid.len());
        assert!(grid.x.len() > grid.len());
    }
}
