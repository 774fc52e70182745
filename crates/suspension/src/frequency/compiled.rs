//! The compiled path: the two configurations the model builds, the
//! traditional 2-DOF car ([`Network::traditional`]) and the HVRS 3-DOF car
//! ([`Network::hvrs`]), with their transfer functions in closed form.
//!
//! What is compiled, and how. A [`FrequencyModel`](super::FrequencyModel)
//! only ever builds these two topologies, so it compiles them once (per
//! model: [`QuarterCar`] holds the vehicle's constants) into the coefficient
//! expressions of det D(s) and of every output's numerator N(s) in the
//! design's physical parameters (cs, kh, ch, mh). Per design, the set-up
//! ([`QuarterCar::setup`]) evaluates those expressions on stack arrays: no
//! `Poly` algebra, no `Network`, no heap. The expressions are the cofactor
//! expansion of the networks' dynamic stiffness, written out by hand (not
//! generated from an arbitrary `Network`); any other topology goes through
//! the generic [`TransferSet`](super::TransferSet) path, which is also the
//! test oracle of this one (`tests/fast_path.rs` holds every coefficient and
//! every metric to it and to the complex-solve reference).
//!
//! The algebra. With Cᵢ the cofactors of the wheel's column of D(s) and
//! R = ku + cu·s, each node is Zᵢ = Cᵢ·R/(s·det) per unit road velocity, and
//! the force balance on the whole car gives det = R·C_u + s²·S with
//! S = Σ mᵢ·Cᵢ: every coefficient of det is a sum of positive terms. The
//! cofactors share their constant and linear terms, so every difference of
//! two of them keeps a factor s²: each output is s^a·Q(s)·R/det (or s²·S/det
//! for the tyre's deformation velocity), and |N(jω)|² = x^a·|Q·R|²(x) with
//! x = ω². Every |N|² therefore has a factor x: the moments M₋₁ and M₀ of
//! the generic path have zero coefficients and are not computed.
//!
//! The kernel ([`pair_sums`]): one pass per network over blocks of
//! [`LANES`] frequencies, two blocks at a time so that one division
//! 1/(Dₐ·D_b) serves both (1/Dₐ = D_b/(Dₐ·D_b)); D = Re² + x·Im² from the
//! real and imaginary parts of det(jω) by Horner; the moments
//! Mₘ = Σ wᵢ xᵢᵐ/Dᵢ, m = 1 … (6 for the HVRS, 4 for the traditional car), in
//! per-lane accumulators; the blend test Sh² > Mh² division-free in the same
//! loop, and the blend itself, vectorised over the block, only in the blocks
//! where some lane has P < 1, reusing the pass's 1/D. No fused multiply-add
//! and a fixed order of every sum: the AVX2 and AVX-512 builds give bitwise
//! the portable build's results.

// Explicit lane indices over fixed-size blocks are the idiom the
// auto-vectoriser turns into packed arithmetic.
#![allow(clippy::needless_range_loop)]

use super::baseline::{BandSums, PairSums};
use super::blend::Blend;
use super::fast::Needs;
use super::grid::{FrequencyGrid, LANES, POWERS};
use crate::design::HvrsElements;
use crate::network::{OutputKind, PerOutput};
use crate::vehicle::Vehicle;

const KINDS: usize = OutputKind::COUNT;
/// Outputs whose average amplitude is a metric (acceleration, load, deflection).
const AVERAGED: usize = 3;
const ACCEL: usize = OutputKind::SprungAcceleration.index();
const LOAD: usize = OutputKind::RelativeDynamicLoad.index();
const DEFLECTION: usize = OutputKind::Deflection.index();
const SHOCK: usize = OutputKind::ShockAbsorberVelocity.index();
const HVRS_VELOCITY: usize = OutputKind::HvrsVelocity.index();
const DEFORMATION: usize = OutputKind::HvrsDeformation.index();
const WHEEL: usize = OutputKind::WheelDeformationVelocity.index();

type Block = [f64; LANES];

/// One network in closed form at one design: det(jω) = re(x) + jω·im(x)
/// and, per output, |N(jω)|²/x as coefficients of x⁰ … x^{M−1} (so that
/// |H|² = x·out(x)/D(x) with D = re² + x·im²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients<const R: usize, const I: usize, const M: usize> {
    /// Real part of det(jω) in x, ascending.
    pub re: [f64; R],
    /// Imaginary part of det(jω) over ω, in x, ascending.
    pub im: [f64; I],
    /// Per [`OutputKind`] index: |N|²/x in x, ascending (zeros for an
    /// output the network does not have).
    pub out: [[f64; M]; KINDS],
    /// Whether the network has each output.
    pub present: [bool; KINDS],
}

/// The traditional car's coefficients: det of degree 4, |N|² up to x⁴.
pub type TraditionalCoefficients = Coefficients<3, 2, 4>;
/// The HVRS car's coefficients: det of degree 6, |N|² up to x⁶.
pub type HvrsCoefficients = Coefficients<4, 3, 6>;

impl<const R: usize, const I: usize, const M: usize> Coefficients<R, I, M> {
    /// |det D(jω)|² at ω² = `x` (rad²/s²).
    pub fn determinant_abs2(&self, x: f64) -> f64 {
        let (re, im) = (horner(&self.re, x), horner(&self.im, x));
        re * re + x * (im * im)
    }

    /// |N(jω)|² of output `kind` at ω² = `x` (0 if absent).
    pub fn numerator_abs2(&self, kind: OutputKind, x: f64) -> f64 {
        x * horner(&self.out[kind.index()], x)
    }
}

/// The compiled quarter car of a model: the vehicle's constants that the
/// closed forms use (SI: kg, N/m, N·s/m, N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCar {
    ms: f64,
    mu: f64,
    ks: f64,
    ku: f64,
    cu: f64,
    /// 1/G², N⁻², G = (ms + mu)·g the static weight.
    inv_weight2: f64,
}

impl QuarterCar {
    /// Compiles the two configurations for `vehicle` (the vehicle driven).
    pub fn new(vehicle: &Vehicle) -> Self {
        let g = vehicle.weight();
        Self {
            ms: vehicle.ms(),
            mu: vehicle.mu(),
            ks: vehicle.ks(),
            ku: vehicle.ku(),
            cu: vehicle.cu(),
            inv_weight2: 1.0 / (g * g),
        }
    }

    /// The per-design set-up of both networks: the traditional car with the
    /// shock absorber `e.cs`, the HVRS car with `e` (SI), on stack arrays.
    #[inline(always)]
    pub fn setup(&self, e: &HvrsElements) -> (TraditionalCoefficients, HvrsCoefficients) {
        (self.traditional(e.cs), self.hvrs(e))
    }

    /// The traditional car: ks ∥ cs between body and wheel, ku ∥ cu to the
    /// road. `cs` in N·s/m.
    #[inline(always)]
    pub fn traditional(&self, cs: f64) -> TraditionalCoefficients {
        let Self {
            ms, mu, ks, ku, cu, ..
        } = *self;
        let r = [ku, cu];
        let m = ms + mu;
        // Cofactors: C_s = ks + cs·s (body), C_u = ks + cs·s + ms·s² (wheel).
        let czs = [ks, cs];
        // S = ms·C_s + mu·C_u.
        let sum = [m * ks, m * cs, mu * ms];
        // det = R·C_u + s²·S.
        let det = [
            ku * ks,
            ku * cs + cu * ks,
            ku * ms + cu * cs + sum[0],
            cu * ms + sum[1],
            sum[2],
        ];
        let mut out = [[0.0; 4]; KINDS];
        // Acceleration: s·C_s·R.
        place(&mut out[ACCEL], 0, &abs2(mul::<2, 2, 3>(czs, r)));
        // Dynamic load: s·S·R/G.
        place(
            &mut out[LOAD],
            0,
            &scale(abs2(mul::<3, 2, 4>(sum, r)), self.inv_weight2),
        );
        // Deflection: C_s − C_u = −ms·s², so s·ms·R (sign dropped).
        let r2 = scale(abs2(r), ms * ms);
        place(&mut out[DEFLECTION], 0, &r2);
        // Shock absorber velocity: s²·ms·R.
        place(&mut out[SHOCK], 1, &r2);
        // Tyre deformation velocity: s·Z_u − 1 = −s²·S/det.
        place(&mut out[WHEEL], 1, &abs2(sum));
        let mut present = [true; KINDS];
        present[HVRS_VELOCITY] = false;
        present[DEFORMATION] = false;
        Coefficients {
            re: [det[0], -det[2], det[4]],
            im: [det[1], -det[3]],
            out,
            present,
        }
    }

    /// The HVRS car (the paper's Eq. 10): ks between body and wheel, cs
    /// between body and mh, kh ∥ ch between mh and the wheel, ku ∥ cu to the
    /// road.
    #[inline(always)]
    pub fn hvrs(&self, e: &HvrsElements) -> HvrsCoefficients {
        let Self {
            ms, mu, ks, ku, cu, ..
        } = *self;
        let HvrsElements { cs, kh, ch, mh } = *e;
        let r = [ku, cu];
        // The cofactors of the wheel's column share k0 + c1·s.
        let k0 = ks * kh;
        let c1 = cs * kh + ks * (cs + ch);
        let czs2 = cs * ch + ks * mh;
        let czh2 = ms * kh + cs * ch;
        let czh3 = ms * ch;
        let czu2 = ms * kh + cs * ch + ks * mh;
        let czu3 = ms * (cs + ch) + cs * mh;
        let czu4 = ms * mh;
        let czs = [k0, c1, czs2];
        let m = ms + mh + mu;
        // S = ms·C_s + mh·C_h + mu·C_u.
        let sum = [
            m * k0,
            m * c1,
            ms * czs2 + mh * czh2 + mu * czu2,
            mh * czh3 + mu * czu3,
            mu * czu4,
        ];
        // det = R·C_u + s²·S.
        let det = [
            ku * k0,
            ku * c1 + cu * k0,
            ku * czu2 + cu * c1 + sum[0],
            ku * czu3 + cu * czu2 + sum[1],
            ku * czu4 + cu * czu3 + sum[2],
            cu * czu4 + sum[3],
            sum[4],
        ];
        // C_s − C_u = −s²·A, C_h − C_u = −s²·B, C_s − C_h = s²·L.
        let a = [ms * kh, czu3, czu4];
        let b = [ks * mh, cs * (ms + mh), czu4];
        let l = [ks * mh - ms * kh, -czh3];
        let br = abs2(mul::<3, 2, 4>(b, r));
        let mut out = [[0.0; 6]; KINDS];
        // Acceleration: s·C_s·R.
        place(&mut out[ACCEL], 0, &abs2(mul::<3, 2, 4>(czs, r)));
        // Dynamic load: R·(1/s − Z_u)/G = s·S·R/(G·det).
        place(
            &mut out[LOAD],
            0,
            &scale(abs2(mul::<5, 2, 6>(sum, r)), self.inv_weight2),
        );
        // Deflection: (C_s − C_u)·R/s = −s·A·R.
        place(&mut out[DEFLECTION], 0, &abs2(mul::<3, 2, 4>(a, r)));
        // Shock absorber velocity: s·(Z_s − Z_h) = s²·L·R.
        place(&mut out[SHOCK], 1, &abs2(mul::<2, 2, 3>(l, r)));
        // HVRS damper velocity: s·(Z_h − Z_u) = −s²·B·R.
        place(&mut out[HVRS_VELOCITY], 1, &br);
        // HVRS deformation: Z_h − Z_u = −s·B·R.
        place(&mut out[DEFORMATION], 0, &br);
        // Tyre deformation velocity: −s²·S.
        place(&mut out[WHEEL], 1, &abs2(sum));
        Coefficients {
            re: [det[0], -det[2], det[4], -det[6]],
            im: [det[1], -det[3], det[5]],
            out,
            present: [true; KINDS],
        }
    }
}

/// Σ cₖ xᵏ (Horner).
#[inline(always)]
fn horner<const N: usize>(c: &[f64; N], x: f64) -> f64 {
    let mut acc = c[N - 1];
    for k in (0..N - 1).rev() {
        acc = acc * x + c[k];
    }
    acc
}

/// The product of two polynomials (ascending coefficients); `C` = `A + B − 1`.
#[inline(always)]
fn mul<const A: usize, const B: usize, const C: usize>(a: [f64; A], b: [f64; B]) -> [f64; C] {
    let mut c = [0.0; C];
    for i in 0..A {
        for j in 0..B {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}

/// |P(jω)|² as a polynomial in x = ω² of a real polynomial P(s) with `N`
/// coefficients: cₘ = Σⱼ (−1)^{m+j} p_{2m−j}·pⱼ, m = 0 … N−1.
#[inline(always)]
fn abs2<const N: usize>(p: [f64; N]) -> [f64; N] {
    let mut c = [0.0; N];
    for m in 0..N {
        // Pairs (j, 2m − j), j < m, twice, and the square of p_m.
        let mut s = p[m] * p[m];
        let lo = (2 * m + 1).saturating_sub(N);
        for j in lo..m {
            let t = 2.0 * (p[j] * p[2 * m - j]);
            if (m - j) % 2 == 0 { s += t } else { s -= t }
        }
        c[m] = s;
    }
    c
}

/// Every coefficient times `k`.
#[inline(always)]
fn scale<const N: usize>(mut p: [f64; N], k: f64) -> [f64; N] {
    for c in &mut p {
        *c *= k;
    }
    p
}

/// Writes `p` into `dst` from index `at`.
#[inline(always)]
fn place<const M: usize, const N: usize>(dst: &mut [f64; M], at: usize, p: &[f64; N]) {
    dst[at..at + N].copy_from_slice(p);
}

/// D = re² + x·im² per lane.
#[inline(always)]
fn determinant<const R: usize, const I: usize, const M: usize>(
    n: &Coefficients<R, I, M>,
    x: &Block,
) -> Block {
    let mut re = [n.re[R - 1]; LANES];
    for k in (0..R - 1).rev() {
        for l in 0..LANES {
            re[l] = re[l] * x[l] + n.re[k];
        }
    }
    let mut im = [n.im[I - 1]; LANES];
    for k in (0..I - 1).rev() {
        for l in 0..LANES {
            im[l] = im[l] * x[l] + n.im[k];
        }
    }
    let mut d = [0.0; LANES];
    for l in 0..LANES {
        d[l] = re[l] * re[l] + x[l] * (im[l] * im[l]);
    }
    d
}

/// What the HVRS pass needs for the blend.
#[derive(Clone, Copy)]
struct BlendPlan<'a> {
    traditional: &'a TraditionalCoefficients,
    mh: f64,
    /// The test's polynomial: Sh² > Mh² ⇔ x·q(x) > D(x), with
    /// q = |N_def|²/(x·Mh²) (velocity reading) or x times that (displacement).
    q: [f64; TEST + 1],
    displacement: bool,
    means: bool,
}

/// Coefficients of the HVRS deformation's |N|²/x: |B·R|² has four.
const TEST: usize = 4;

/// The blend's corrections of the blocks where some P < 1, per lane.
struct Corrections {
    squares: [Block; KINDS],
    means: [Block; AVERAGED],
    points: usize,
}

/// One network's pass: the moments M₁ … M_M, the average amplitudes and
/// the blend's corrections, summed over the lanes.
struct Pass<const M: usize> {
    moments: [f64; M],
    means: [f64; AVERAGED],
    corrections: Corrections,
}

/// x·Σ cₖ xᵏ per lane (a fixed trip count: the zero coefficients above an
/// output's degree cost a multiply-add each, and change nothing).
#[inline(always)]
fn numerator<const M: usize>(c: &[f64; M], x: &Block) -> Block {
    let mut p = [c[M - 1]; LANES];
    for k in (0..M - 1).rev() {
        for l in 0..LANES {
            p[l] = p[l] * x[l] + c[k];
        }
    }
    for l in 0..LANES {
        p[l] *= x[l];
    }
    p
}

/// The blend in one block: in the lanes with P < 1, each amplitude becomes
/// P·|H_HVRS| + (1 − P)·|H_traditional| and the HVRS's own P·|H_HVRS|; the
/// corrections to the HVRS sums are accumulated per lane. `inv` is the
/// pass's 1/D of the block.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn blend_block<const R: usize, const I: usize, const M: usize>(
    net: &Coefficients<R, I, M>,
    plan: &BlendPlan,
    x: &Block,
    w: &Block,
    wm: &Block,
    d: &Block,
    inv: &Block,
    c: &mut Corrections,
) {
    let t = plan.traditional;
    let dt = determinant(t, x);
    let def = numerator(&net.out[DEFORMATION], x);
    let mut invt = [0.0; LANES];
    let mut p = [0.0; LANES];
    let mut over = [false; LANES];
    for l in 0..LANES {
        invt[l] = 1.0 / dt[l];
        let sh2 = def[l] * inv[l] * if plan.displacement { x[l] } else { 1.0 };
        over[l] = (x[l] * horner(&plan.q, x[l]) - d[l] > 0.0) & (wm[l] > 0.0);
        p[l] = plan.mh / sh2.sqrt();
    }
    for k in [HVRS_VELOCITY, DEFORMATION] {
        let hh = numerator(&net.out[k], x);
        for l in 0..LANES {
            let v = w[l] * (p[l] * p[l] - 1.0) * (hh[l] * inv[l]);
            c.squares[k][l] += if over[l] { v } else { 0.0 };
        }
    }
    for k in [ACCEL, LOAD, DEFLECTION, SHOCK, WHEEL] {
        let hh = numerator(&net.out[k], x);
        let ht = numerator(&t.out[k], x);
        let mut bl = [0.0; LANES];
        let mut h = [0.0; LANES];
        for l in 0..LANES {
            let h2 = hh[l] * inv[l];
            h[l] = h2.sqrt();
            bl[l] = p[l] * h[l] + (1.0 - p[l]) * (ht[l] * invt[l]).sqrt();
            let v = w[l] * (bl[l] * bl[l] - h2);
            c.squares[k][l] += if over[l] { v } else { 0.0 };
        }
        if k < AVERAGED && plan.means {
            for l in 0..LANES {
                let v = wm[l] * (bl[l] - h[l]);
                c.means[k][l] += if over[l] { v } else { 0.0 };
            }
        }
    }
    c.points += over.iter().filter(|o| **o).count();
}

/// A block of a padded grid array.
#[inline(always)]
fn at(s: &[f64], i: usize) -> &Block {
    s.get(i..i + LANES)
        .and_then(|b| b.try_into().ok())
        .unwrap_or(&[0.0; LANES])
}

/// Whether some lane is positive (NaN is not): the blend test's verdict
/// on a block, from x·q(x) − D per lane.
#[inline(always)]
fn any_positive(g: &Block) -> bool {
    let mut m = [0.0; LANES / 2];
    for l in 0..LANES / 2 {
        m[l] = if g[l] > g[l + LANES / 2] {
            g[l]
        } else {
            g[l + LANES / 2]
        };
    }
    m.iter().fold(false, |a, &v| a | (v > 0.0))
}

/// The average amplitudes of one block: Σ w̄·|H| of the first outputs.
#[inline(always)]
fn means_block<const R: usize, const I: usize, const M: usize>(
    net: &Coefficients<R, I, M>,
    x: &Block,
    wm: &Block,
    inv: &Block,
    a: &mut [Block; AVERAGED],
) {
    for k in 0..AVERAGED {
        let p = numerator(&net.out[k], x);
        for l in 0..LANES {
            a[k][l] += wm[l] * (p[l] * inv[l]).sqrt();
        }
    }
}

/// Blocks per strip of a pass (even, so that the pairs of a division stay
/// inside a strip): D and 1/D of a strip live on the stack.
const STRIP: usize = 32;

/// One network's pass over the grid, strip by strip: D and 1/D, two blocks
/// per division; then each moment as one dot product over the strip (its
/// accumulator stays in registers); the blend test per block and, where it
/// flags a lane, the blend; the means (`MEANS`).
#[inline(always)]
fn pass<const R: usize, const I: usize, const M: usize, const MEANS: bool>(
    net: &Coefficients<R, I, M>,
    grid: &FrequencyGrid,
    blend: Option<&BlendPlan>,
) -> Pass<M> {
    let mut m = [[0.0; LANES]; POWERS];
    let mut a = [[0.0; LANES]; AVERAGED];
    let mut c = Corrections {
        squares: [[0.0; LANES]; KINDS],
        means: [[0.0; LANES]; AVERAGED],
        points: 0,
    };
    // Without a blend the test never fires (q = 0, D > 0).
    let q = blend.map_or([0.0; TEST + 1], |p| p.q);
    let n = grid.x.len();
    let blocks = n / LANES;
    let mut d = [[0.0; LANES]; STRIP];
    let mut inv = [[0.0; LANES]; STRIP];
    let mut start = 0;
    while start < blocks {
        let len = STRIP.min(blocks - start);
        let (lo, hi) = (start * LANES, (start + len) * LANES);
        let x = &grid.x[lo..hi];
        for (dv, x) in d.iter_mut().zip(x.chunks_exact(LANES)) {
            if let Ok(x) = <&Block>::try_from(x) {
                *dv = determinant(net, x);
            }
        }
        let pairs = len / 2;
        for (i, dp) in inv.chunks_exact_mut(2).zip(d.chunks_exact(2)).take(pairs) {
            for l in 0..LANES {
                let r = 1.0 / (dp[0][l] * dp[1][l]);
                i[0][l] = r * dp[1][l];
                i[1][l] = r * dp[0][l];
            }
        }
        if len % 2 == 1 {
            let k = len - 1;
            for l in 0..LANES {
                inv[k][l] = 1.0 / d[k][l];
            }
        }
        for (k, acc) in m.iter_mut().enumerate().take(M) {
            let p = &grid.powers[k * n + lo..k * n + hi];
            let mut s = *acc;
            for (iv, p) in inv.iter().zip(p.chunks_exact(LANES)) {
                for l in 0..LANES {
                    s[l] += iv[l] * p[l];
                }
            }
            *acc = s;
        }
        if blend.is_some() || MEANS {
            for (b, ((x, dv), iv)) in x.chunks_exact(LANES).zip(&d).zip(&inv).enumerate() {
                let Ok(x) = <&Block>::try_from(x) else {
                    continue;
                };
                let i = lo + b * LANES;
                if MEANS {
                    means_block(net, x, at(&grid.mean, i), iv, &mut a);
                }
                if let Some(plan) = blend {
                    let mut g = [0.0; LANES];
                    for l in 0..LANES {
                        g[l] = x[l] * horner(&q, x[l]) - dv[l];
                    }
                    if any_positive(&g) {
                        let (w, wm) = (at(&grid.trapezoid, i), at(&grid.mean, i));
                        blend_block(net, plan, x, w, wm, dv, iv, &mut c);
                    }
                }
            }
        }
        start += len;
    }
    Pass {
        moments: std::array::from_fn(|k| total(&m[k])),
        means: a.map(|b| total(&b)),
        corrections: c,
    }
}

/// Σ over lanes, in lane order.
#[inline(always)]
fn total(b: &Block) -> f64 {
    b.iter().sum()
}

impl<const M: usize> Pass<M> {
    /// The band sums: Σ w|H|² = Σₘ cₘ·Mₘ₊₁ per output.
    #[inline(always)]
    fn reduce<const R: usize, const I: usize>(&self, net: &Coefficients<R, I, M>) -> BandSums {
        BandSums {
            squares: PerOutput::from_fn(|kind| {
                let c = &net.out[kind.index()];
                let mut s = 0.0;
                for k in 0..M {
                    s += c[k] * self.moments[k];
                }
                s
            }),
            means: self.means,
        }
    }
}

dispatched! {
    /// Band sums of the traditional car, the HVRS and the blend from the
    /// compiled coefficients of one design (as [`super::fast::pair_sums`]
    /// computes them from transfer sets). `mh` = u_h·M is the blend's amplitude
    /// limit (ignored without a blend). Dispatched at run time to AVX-512 or
    /// AVX2 where present; the results are bitwise those of
    /// [`pair_sums_portable`].
    pub fn pair_sums(
        traditional: &TraditionalCoefficients,
        hvrs: &HvrsCoefficients,
        grid: &FrequencyGrid,
        blend: Blend,
        mh: f64,
        needs: Needs,
    ) -> PairSums = kernel;
}

/// [`pair_sums`] compiled for the baseline instruction set only.
pub fn pair_sums_portable(
    traditional: &TraditionalCoefficients,
    hvrs: &HvrsCoefficients,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
    needs: Needs,
) -> PairSums {
    kernel(traditional, hvrs, grid, blend, mh, needs)
}

#[inline(always)]
fn kernel(
    traditional: &TraditionalCoefficients,
    hvrs: &HvrsCoefficients,
    grid: &FrequencyGrid,
    blend: Blend,
    mh: f64,
    needs: Needs,
) -> PairSums {
    let inv_mh2 = 1.0 / (mh * mh);
    let def = &hvrs.out[DEFORMATION];
    let plan = (needs.blend && blend != Blend::None).then_some(BlendPlan {
        traditional,
        mh,
        q: std::array::from_fn(|k| {
            // Velocity: q₀ … q₃, 0; displacement: 0, q₀ … q₃.
            let k = if blend == Blend::Displacement {
                k.wrapping_sub(1)
            } else {
                k
            };
            def.get(..TEST)
                .and_then(|d| d.get(k))
                .map_or(0.0, |c| c * inv_mh2)
        }),
        displacement: blend == Blend::Displacement,
        means: needs.means,
    });
    let ph = if needs.means {
        pass::<4, 3, 6, true>(hvrs, grid, plan.as_ref())
    } else {
        pass::<4, 3, 6, false>(hvrs, grid, plan.as_ref())
    };
    let hv = ph.reduce(hvrs);
    let traditional = if needs.traditional {
        let pt = if needs.means {
            pass::<3, 2, 4, true>(traditional, grid, None)
        } else {
            pass::<3, 2, 4, false>(traditional, grid, None)
        };
        pt.reduce(traditional)
    } else {
        BandSums {
            squares: PerOutput::from_fn(|_| f64::NAN),
            means: [f64::NAN; AVERAGED],
        }
    };
    let mut blended = hv;
    let c = &ph.corrections;
    if c.points > 0 {
        for kind in OutputKind::ALL {
            blended.squares[kind] += total(&c.squares[kind.index()]);
        }
        for k in 0..AVERAGED {
            blended.means[k] += total(&c.means[k]);
        }
    }
    PairSums {
        traditional,
        hvrs: hv,
        blended,
        blended_points: c.points,
    }
}
