//! The measuring loop of linear models stepped by their RK4 map
//! ([`Rk4Linear`]), `L` designs at a time: one design per lane of fixed-size
//! arrays (`[f64; L]`, which the compiler packs into SIMD registers), every
//! lane on the one shared road. The map, the accelerations and the powers
//! are each lane's own; the road samples, the loop and the trapezoid weights
//! are shared.
//!
//! Every lane does exactly the operations, in exactly the order, of the
//! general loop ([`super::measure::measure`] driving [`Rk4Linear`]): the map
//! row by row, the sprung mass's acceleration as [`System::rates`] forms it,
//! the outputs and powers as `measure`'s `instant` does, the weighted sums
//! as its `Sums::add` does (Rust never contracts a multiply and an add into
//! an FMA). So a lane's metrics are bitwise those of the design simulated
//! alone, whatever `L` and whatever the other lanes hold (tested). With
//! `L = 1` it is the single-design path of [`super::simulate`]: the general
//! loop's points, rates and observers reduced to the few numbers a linear
//! model's metrics need, in registers.
//!
//! The window's two end corrections, the energy at its ends and the first
//! point's outputs are computed per lane by the general loop's own scalar
//! functions. The sprung acceleration of every step, warm-up included, is
//! weighted by Wk lane by lane ([`super::comfort`], as the general loop
//! weights a fixed-step method's points).

// Index loops over masses and lanes read as the equations they implement.
#![allow(clippy::needless_range_loop)]

use super::comfort::{Comfort, Unweighted, Weigh, WkFilter};
use super::measure::{Measured, Sums};
use super::road::RoadSamples;
use super::simulate::Series;
use super::stepper::{Point, Rk4Linear, State};
use super::system::{System, role_index};
use crate::network::Role;

/// Designs per batch of [`super::simulate::simulate_many`] where the loop
/// runs on AVX2: eight lanes, two AVX2 registers per quantity (per design
/// of a linear HVRS car, 81 M instructions per 10⁶ steps against 129 M in
/// batches of four; a traditional car 53 M either way).
pub(crate) const WIDE: usize = 8;

/// Designs per batch on the baseline instruction set: four lanes, two SSE2
/// registers per quantity (eight take 221 M instructions per design of a
/// linear HVRS car against 213 M, and 146 M against 125 M for a
/// traditional one).
pub(crate) const NARROW: usize = 4;

/// Designs per batch of [`super::simulate::simulate_many`] on this
/// processor: 8 where it has AVX2 (detected at run time; the loop then runs
/// on AVX2), else 4. Callers that split work into batches use it; the
/// results do not depend on it.
pub fn batch_lanes() -> usize {
    if avx2() { WIDE } else { NARROW }
}

/// True when the processor runs the AVX2 build of the loop.
fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// What a batch's lanes must share to run together: the indices of the
/// sprung, wheel and HVRS masses, of the tyre's links and of the linear
/// dampers (their values are each lane's own).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Shape {
    sprung: usize,
    wheel: usize,
    stroke: Option<(usize, usize)>,
    tyre: Vec<usize>,
    dampers: Vec<(usize, usize, usize)>,
}

impl Shape {
    /// The shape of a linear system, or None when it holds more tyre links
    /// than masses or more than [`MAX_DAMPERS`] dampers (the general loop
    /// then measures it).
    pub(crate) fn of<const N: usize>(sys: &System<N>) -> Option<Self> {
        if sys.tyre.len() > N || sys.dampers.len() > MAX_DAMPERS {
            return None;
        }
        Some(Self {
            sprung: sys.sprung,
            wheel: sys.wheel,
            stroke: sys.stroke,
            tyre: sys.tyre.iter().map(|t| t.0).collect(),
            dampers: sys
                .dampers
                .iter()
                .map(|&(a, b, _, r)| (a, b, role_index(r)))
                .collect(),
        })
    }
}

/// Linear dampers between masses a batch holds (one a pair of 5 masses).
const MAX_DAMPERS: usize = 10;

/// Where a batch's masses and links sit, as the loop reads them: from its
/// [`Shape`] at run time, or fixed for the two shipped cars ([`TwoMass`],
/// [`ThreeMass`]), whose indices are then constants (no bounds checks, the
/// links' loops unrolled). The same indices in the same order either way.
trait Layout {
    /// The sprung and wheel masses.
    fn masses(&self) -> (usize, usize);
    /// The HVRS stroke's ends (HVRS mass, wheel).
    fn stroke(&self) -> Option<(usize, usize)>;
    /// Tyre links, and the mass of link `t`.
    fn tyres(&self) -> usize;
    fn tyre(&self, t: usize) -> usize;
    /// Linear dampers between masses, and damper `d`'s ends and role index.
    fn dampers(&self) -> usize;
    fn damper(&self, d: usize) -> (usize, usize, usize);
}

/// The layout a batch's systems give at run time.
impl<const N: usize, const L: usize> Layout for Lanes<N, L> {
    fn masses(&self) -> (usize, usize) {
        (self.sprung, self.wheel)
    }
    fn stroke(&self) -> Option<(usize, usize)> {
        self.stroke
    }
    fn tyres(&self) -> usize {
        self.tyres
    }
    fn tyre(&self, t: usize) -> usize {
        self.tyre[t].0
    }
    fn dampers(&self) -> usize {
        self.n_dampers
    }
    fn damper(&self, d: usize) -> (usize, usize, usize) {
        let (a, b, _, r) = self.dampers[d];
        (a, b, r)
    }
}

/// The traditional car's shape: body 0, wheel 1, the tyre on the wheel,
/// the shock absorber from the body to the wheel.
struct TwoMass;

impl Layout for TwoMass {
    #[inline(always)]
    fn masses(&self) -> (usize, usize) {
        (0, 1)
    }
    #[inline(always)]
    fn stroke(&self) -> Option<(usize, usize)> {
        None
    }
    #[inline(always)]
    fn tyres(&self) -> usize {
        1
    }
    #[inline(always)]
    fn tyre(&self, _: usize) -> usize {
        1
    }
    #[inline(always)]
    fn dampers(&self) -> usize {
        1
    }
    #[inline(always)]
    fn damper(&self, _: usize) -> (usize, usize, usize) {
        (0, 1, role_index(Role::Suspension))
    }
}

/// The linear HVRS car's shape: body 0, HVRS mass 1, wheel 2, the tyre on
/// the wheel, the shock absorber from the body to the HVRS mass and the
/// HVRS damper from the HVRS mass to the wheel.
struct ThreeMass;

impl Layout for ThreeMass {
    #[inline(always)]
    fn masses(&self) -> (usize, usize) {
        (0, 2)
    }
    #[inline(always)]
    fn stroke(&self) -> Option<(usize, usize)> {
        Some((1, 2))
    }
    #[inline(always)]
    fn tyres(&self) -> usize {
        1
    }
    #[inline(always)]
    fn tyre(&self, _: usize) -> usize {
        2
    }
    #[inline(always)]
    fn dampers(&self) -> usize {
        2
    }
    #[inline(always)]
    fn damper(&self, d: usize) -> (usize, usize, usize) {
        match d {
            0 => (0, 1, role_index(Role::Suspension)),
            _ => (1, 2, role_index(Role::Hvrs)),
        }
    }
}

/// Whether two layouts put the masses and links in the same places.
fn same(x: &impl Layout, y: &impl Layout) -> bool {
    x.masses() == y.masses()
        && x.stroke() == y.stroke()
        && x.tyres() == y.tyres()
        && (0..x.tyres()).all(|t| x.tyre(t) == y.tyre(t))
        && x.dampers() == y.dampers()
        && (0..x.dampers()).all(|d| x.damper(d) == y.damper(d))
}

/// A vector of the N masses, lane by lane.
type Masses<const N: usize, const L: usize> = [[f64; L]; N];

/// `L` linear systems and their RK4 maps, lane by lane.
struct Lanes<const N: usize, const L: usize> {
    /// The map's blocks by columns: `qq[j][i]` is [`Rk4Linear`]'s
    /// `qq[i][j]` (the step takes a column at a time for all the masses,
    /// each mass's sum still in the order of its row).
    qq: [[[f64; L]; N]; N],
    qv: [[[f64; L]; N]; N],
    vq: [[[f64; L]; N]; N],
    vv: [[[f64; L]; N]; N],
    /// `g[s][c]`: the (q⁺, v⁺) response to unit road component c (0: zr,
    /// 1: zr') at stage s (start, middle, end).
    g: [[(Masses<N, L>, Masses<N, L>); 2]; 3],
    /// The sprung mass's rows of K and C, its road terms and 1/m.
    k_row: [[f64; L]; N],
    c_row: [[f64; L]; N],
    kr: [f64; L],
    cr: [f64; L],
    minv: [f64; L],
    /// Tyre links (mass, k, c): the first `tyres` (at most one a mass).
    tyre: [(usize, [f64; L], [f64; L]); N],
    tyres: usize,
    /// Linear dampers between masses (a, b, c, role index): the first
    /// `n_dampers` (at most [`MAX_DAMPERS`]).
    dampers: [(usize, usize, [f64; L], usize); MAX_DAMPERS],
    n_dampers: usize,
    weight: [f64; L],
    sprung: usize,
    wheel: usize,
    stroke: Option<(usize, usize)>,
}

/// The integrands of one point, lane by lane (the order of `Sums::add`).
struct Observed<const L: usize> {
    accel: [f64; L],
    dyn_load: [f64; L],
    deflection: [f64; L],
    hvrs_stroke: [f64; L],
    shock_absorber: [f64; L],
    tyre: [f64; L],
    hvrs: [f64; L],
    road: [f64; L],
}

/// The sums of `Sums::add`, lane by lane.
#[derive(Clone, Copy)]
struct LaneSums<const L: usize> {
    accel: [f64; L],
    dyn_load: [f64; L],
    deflection: [f64; L],
    hvrs_stroke: [f64; L],
    shock_absorber: [f64; L],
    tyre: [f64; L],
    hvrs: [f64; L],
    road: [f64; L],
    peak_stroke: [f64; L],
}

impl<const L: usize> LaneSums<L> {
    /// Nothing summed yet.
    const ZERO: Self = Self {
        accel: [0.0; L],
        dyn_load: [0.0; L],
        deflection: [0.0; L],
        hvrs_stroke: [0.0; L],
        shock_absorber: [0.0; L],
        tyre: [0.0; L],
        hvrs: [0.0; L],
        road: [0.0; L],
        peak_stroke: [0.0; L],
    };

    /// Lane `l`'s sums in `s` (its end corrections kept).
    fn lane(&self, l: usize, mut s: Sums) -> Sums {
        s.accel = self.accel[l];
        s.dyn_load = self.dyn_load[l];
        s.deflection = self.deflection[l];
        s.hvrs_stroke = self.hvrs_stroke[l];
        s.shock_absorber = self.shock_absorber[l];
        s.tyre = self.tyre[l];
        s.hvrs = self.hvrs[l];
        s.road = self.road[l];
        s.peak_stroke = self.peak_stroke[l];
        s
    }

    /// `Sums::add` with weight `w` (s), lane by lane, in its order.
    #[inline(always)]
    fn add(&mut self, w: f64, o: &Observed<L>) {
        for l in 0..L {
            self.accel[l] += w * o.accel[l] * o.accel[l];
            self.dyn_load[l] += w * o.dyn_load[l] * o.dyn_load[l];
            self.deflection[l] += w * o.deflection[l] * o.deflection[l];
            self.hvrs_stroke[l] += w * o.hvrs_stroke[l] * o.hvrs_stroke[l];
            self.shock_absorber[l] += w * o.shock_absorber[l];
            self.tyre[l] += w * o.tyre[l];
            self.hvrs[l] += w * o.hvrs[l];
            self.road[l] += w * o.road[l];
            self.peak_stroke[l] = self.peak_stroke[l].max(o.hvrs_stroke[l].abs());
        }
    }
}

impl<const N: usize, const L: usize> Lanes<N, L> {
    fn new(systems: &[&System<N>; L], maps: &[&Rk4Linear<N>; L]) -> Self {
        let s0 = systems[0];
        let lane = |f: &dyn Fn(usize) -> f64| -> [f64; L] { std::array::from_fn(f) };
        let block = |f: &dyn Fn(usize, usize, usize) -> f64| -> [[[f64; L]; N]; N] {
            std::array::from_fn(|i| std::array::from_fn(|j| lane(&|l| f(l, i, j))))
        };
        let vector = |f: &dyn Fn(usize, usize) -> f64| -> [[f64; L]; N] {
            std::array::from_fn(|i| lane(&|l| f(l, i)))
        };
        let sp = s0.sprung;
        Self {
            qq: block(&|l, j, i| maps[l].qq[i][j]),
            qv: block(&|l, j, i| maps[l].qv[i][j]),
            vq: block(&|l, j, i| maps[l].vq[i][j]),
            vv: block(&|l, j, i| maps[l].vv[i][j]),
            g: std::array::from_fn(|s| {
                std::array::from_fn(|c| {
                    (
                        vector(&|l, i| maps[l].g[s][c].0[i]),
                        vector(&|l, i| maps[l].g[s][c].1[i]),
                    )
                })
            }),
            k_row: vector(&|l, j| systems[l].k[sp][j]),
            c_row: vector(&|l, j| systems[l].c[sp][j]),
            kr: lane(&|l| systems[l].kr[sp]),
            cr: lane(&|l| systems[l].cr[sp]),
            minv: lane(&|l| systems[l].minv[sp]),
            tyre: std::array::from_fn(|t| match s0.tyre.get(t) {
                Some(&(i, _, _)) => (
                    i,
                    lane(&|l| systems[l].tyre[t].1),
                    lane(&|l| systems[l].tyre[t].2),
                ),
                None => (0, [0.0; L], [0.0; L]),
            }),
            tyres: s0.tyre.len().min(N),
            dampers: std::array::from_fn(|d| match s0.dampers.get(d) {
                Some(&(a, b, _, r)) => (a, b, lane(&|l| systems[l].dampers[d].2), role_index(r)),
                None => (0, 0, [0.0; L], 0),
            }),
            n_dampers: s0.dampers.len().min(MAX_DAMPERS),
            weight: lane(&|l| systems[l].weight),
            sprung: sp,
            wheel: s0.wheel,
            stroke: s0.stroke,
        }
    }

    /// One RK4 step by the map, as [`Rk4Linear`] takes it.
    #[inline(always)]
    fn step(
        &self,
        q: &[[f64; L]; N],
        v: &[[f64; L]; N],
        u: [(f64, f64); 3],
    ) -> ([[f64; L]; N], [[f64; L]; N]) {
        // Each mass's sums in the order of its row (the masses, then the
        // road's three samples), either a column at a time across the
        // masses or a row at a time: the same operations, bitwise. Measured
        // (`cargo bench -p suspension --bench time_domain`): columns are
        // faster for one design (its scalars pair up in SIMD registers) and
        // for batches of three masses (72.5 against 89.5 ms for 4 linear
        // HVRS cars), rows for batches of two (47.5 against 57.7 ms for 4
        // traditional cars, whose row sums then stay in registers).
        let mut nq = [[0.0; L]; N];
        let mut nv = [[0.0; L]; N];
        if L > 1 && N <= 2 {
            for i in 0..N {
                let (mut a, mut b) = ([0.0; L], [0.0; L]);
                for j in 0..N {
                    for l in 0..L {
                        a[l] += self.qq[j][i][l] * q[j][l] + self.qv[j][i][l] * v[j][l];
                        b[l] += self.vq[j][i][l] * q[j][l] + self.vv[j][i][l] * v[j][l];
                    }
                }
                for (s, us) in u.iter().enumerate() {
                    let (gz, gv) = (&self.g[s][0], &self.g[s][1]);
                    for l in 0..L {
                        a[l] += gz.0[i][l] * us.0 + gv.0[i][l] * us.1;
                        b[l] += gz.1[i][l] * us.0 + gv.1[i][l] * us.1;
                    }
                }
                nq[i] = a;
                nv[i] = b;
            }
            return (nq, nv);
        }
        for j in 0..N {
            for i in 0..N {
                for l in 0..L {
                    nq[i][l] += self.qq[j][i][l] * q[j][l] + self.qv[j][i][l] * v[j][l];
                    nv[i][l] += self.vq[j][i][l] * q[j][l] + self.vv[j][i][l] * v[j][l];
                }
            }
        }
        for (s, us) in u.iter().enumerate() {
            let (gz, gv) = (&self.g[s][0], &self.g[s][1]);
            for i in 0..N {
                for l in 0..L {
                    nq[i][l] += gz.0[i][l] * us.0 + gv.0[i][l] * us.1;
                    nv[i][l] += gz.1[i][l] * us.0 + gv.1[i][l] * us.1;
                }
            }
        }
        (nq, nv)
    }

    /// One step from road sample `i` (the step's start) on, as
    /// [`Rk4Linear`] takes it; returns the road at the step's end (its
    /// sample index then in `i`).
    #[inline(always)]
    fn advance(
        &self,
        (z, zv): (&[f64], &[f64]),
        q: &mut Masses<N, L>,
        v: &mut Masses<N, L>,
        i: &mut usize,
    ) -> (f64, f64) {
        let n = z.len();
        // The velocities cut to the displacements' length: one bound for both.
        let zv = &zv[..n];
        let wrap = |i: usize| if i >= n { i - n } else { i };
        let at = |i: usize| (z[i], zv[i]);
        let u0 = at(*i);
        let m = wrap(*i + 1);
        *i = wrap(m + 1);
        let u1 = at(*i);
        (*q, *v) = self.step(q, v, [u0, at(m), u1]);
        u1
    }

    /// The sprung mass's acceleration at state (q, v) under road (zr, vr),
    /// as [`System::rates`] forms it.
    #[inline(always)]
    fn accel(&self, q: &[[f64; L]; N], v: &[[f64; L]; N], zr: f64, vr: f64) -> [f64; L] {
        let mut accel = [0.0; L];
        for l in 0..L {
            let mut f = self.kr[l] * zr + self.cr[l] * vr;
            for j in 0..N {
                f -= self.k_row[j][l] * q[j][l] + self.c_row[j][l] * v[j][l];
            }
            accel[l] = f * self.minv[l];
        }
        accel
    }

    /// The integrands at state (q, v) under road (zr, vr), as `instant`
    /// forms them for a linear model (whose nonlinear terms are zeros).
    #[inline(always)]
    fn observe(
        &self,
        y: &impl Layout,
        q: &[[f64; L]; N],
        v: &[[f64; L]; N],
        zr: f64,
        vr: f64,
    ) -> Observed<L> {
        let (sp, wheel) = y.masses();
        let accel = self.accel(q, v, zr, vr);
        let (mut load, mut tyre) = ([0.0; L], [0.0; L]);
        for t in 0..y.tyres() {
            let (i, (_, k, c)) = (y.tyre(t), &self.tyre[t]);
            for l in 0..L {
                load[l] += k[l] * (zr - q[i][l]) + c[l] * (vr - v[i][l]);
                tyre[l] += c[l] * (v[i][l] - vr) * (v[i][l] - vr);
            }
        }
        let mut power = [[0.0; L]; 3];
        for d in 0..y.dampers() {
            let ((a, b, r), (_, _, c, _)) = (y.damper(d), &self.dampers[d]);
            for l in 0..L {
                power[r][l] += c[l] * (v[a][l] - v[b][l]) * (v[a][l] - v[b][l]);
            }
        }
        let mut o = Observed {
            accel,
            dyn_load: [0.0; L],
            deflection: [0.0; L],
            hvrs_stroke: [0.0; L],
            shock_absorber: [0.0; L],
            tyre: [0.0; L],
            hvrs: [0.0; L],
            road: [0.0; L],
        };
        let (shock, hv) = (role_index(Role::Suspension), role_index(Role::Hvrs));
        for l in 0..L {
            // The nonlinear elements' zeros, added as `instant` adds them.
            let load = load[l] + 0.0;
            o.dyn_load[l] = load / self.weight[l];
            o.deflection[l] = q[sp][l] - q[wheel][l];
            o.hvrs_stroke[l] = y.stroke().map_or(0.0, |(h, w)| q[h][l] - q[w][l]);
            o.shock_absorber[l] = power[shock][l] + 0.0;
            o.tyre[l] = tyre[l] + 0.0;
            o.hvrs[l] = power[hv][l] + 0.0;
            o.road[l] = load * vr;
        }
        o
    }
}

/// A lane's state as the general loop's point (its rates by [`System::rates`]).
fn point<const N: usize, const L: usize>(
    sys: &System<N>,
    q: &[[f64; L]; N],
    v: &[[f64; L]; N],
    l: usize,
    t: f64,
    (zr, vr): (f64, f64),
) -> Point<N> {
    let x = State {
        q: std::array::from_fn(|i| q[i][l]),
        v: std::array::from_fn(|i| v[i][l]),
    };
    Point {
        t,
        x,
        rates: sys.rates(&x.q, &x.v, zr, vr),
        zr,
        vr,
        pieces: 0,
    }
}

/// Each lane's stored energy (J) at the window's start (time `t`, s, the
/// road `u` there) and, when the window is not empty (`measuring`), its
/// first end correction, as `measure`'s first visit makes it (steps `dt`, s).
fn window_start<const N: usize, const L: usize>(
    systems: &[&System<N>; L],
    road: &RoadSamples,
    (q, v): (&Masses<N, L>, &Masses<N, L>),
    t: f64,
    u: (f64, f64),
    dt: f64,
    measuring: bool,
) -> ([f64; L], [Sums; L]) {
    let start: [Point<N>; L] = std::array::from_fn(|l| point(systems[l], q, v, l, t, u));
    let e_start: [f64; L] = std::array::from_fn(|l| {
        let p = &start[l];
        systems[l].energy(&p.x.q, &p.x.v, (p.zr, p.vr), p.pieces)
    });
    let mut corrections: [Sums; L] = std::array::from_fn(|_| Sums::default());
    if measuring {
        for l in 0..L {
            corrections[l].correct((systems[l], systems[l]), road, &start[l], 0.0, dt);
        }
    }
    (e_start, corrections)
}

/// One point's outputs into each lane's series (the lanes that record).
#[inline(always)]
fn record<const L: usize>(series: &mut [Option<Series>; L], o: &Observed<L>) {
    for (l, s) in series.iter_mut().enumerate() {
        if let Some(s) = s {
            s.accel.push(o.accel[l]);
            s.dyn_load.push(o.dyn_load[l]);
            s.deflection.push(o.deflection[l]);
            s.hvrs_stroke.push(o.hvrs_stroke[l]);
        }
    }
}

/// Runs `L` linear systems by their RK4 maps (each of step `dt`, s) from
/// rest at t = −`warmup` (s) to 0, then over one road period, measuring
/// every step's point and recording series every `record_dt` s (rounded to
/// whole steps), the sprung acceleration weighted by `wk` (Wk at `dt`;
/// None: the comfort metrics NaN):
/// what [`super::measure::measure`] returns for each driving
/// [`Rk4Linear`], bitwise. The systems must share a [`Shape`] (not None).
pub(crate) fn measure_lanes<const N: usize, const L: usize>(
    systems: &[&System<N>; L],
    maps: &[&Rk4Linear<N>; L],
    road: &RoadSamples,
    (dt, wk): (f64, Option<&WkFilter>),
    warmup: f64,
    record_dt: Option<f64>,
) -> [Measured; L] {
    debug_assert!(
        systems
            .iter()
            .all(|s| Shape::of(s) == Shape::of(systems[0]))
    );
    debug_assert!(wk.is_none_or(|w| w.step_s() == dt));
    measure_lanes_on(
        Isa::Detected,
        systems,
        maps,
        road,
        (dt, wk),
        warmup,
        record_dt,
    )
}

/// The instruction sets [`run`] is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Isa {
    /// AVX2 where the processor has it (detected at run time), else the
    /// baseline.
    Detected,
    /// The baseline instruction set only (SSE2 on x86-64): the bits every
    /// build must give.
    #[cfg_attr(not(test), allow(dead_code))]
    Baseline,
}

/// [`measure_lanes`] with [`run`] compiled for `isa`. No build contracts a
/// multiply and an add into an FMA, so every `isa` gives the same bits
/// (tested); AVX2 holds four lanes in one register where SSE2 takes two.
fn measure_lanes_on<const N: usize, const L: usize>(
    isa: Isa,
    systems: &[&System<N>; L],
    maps: &[&Rk4Linear<N>; L],
    road: &RoadSamples,
    (dt, wk): (f64, Option<&WkFilter>),
    warmup: f64,
    record_dt: Option<f64>,
) -> [Measured; L] {
    let lanes = Lanes::new(systems, maps);
    // The comfort weighting and the layout, each a type of its own; the
    // loop compiled for AVX2 where it runs and `isa` allows it.
    macro_rules! run {
        ($layout:expr) => {
            match wk {
                Some(wk) => dispatch(
                    isa,
                    &lanes,
                    systems,
                    road,
                    dt,
                    warmup,
                    record_dt,
                    Comfort::<L>::new(wk),
                    $layout,
                ),
                None => dispatch(
                    isa, &lanes, systems, road, dt, warmup, record_dt, Unweighted, $layout,
                ),
            }
        };
    }
    if N == 2 && same(&lanes, &TwoMass) {
        run!(&TwoMass)
    } else if N == 3 && same(&lanes, &ThreeMass) {
        run!(&ThreeMass)
    } else {
        run!(&lanes)
    }
}

/// [`run`] compiled for AVX2 where `isa` allows it and the processor has
/// it, else for the baseline instruction set.
#[allow(clippy::too_many_arguments)]
fn dispatch<const N: usize, const L: usize>(
    isa: Isa,
    lanes: &Lanes<N, L>,
    systems: &[&System<N>; L],
    road: &RoadSamples,
    dt: f64,
    warmup: f64,
    record_dt: Option<f64>,
    comfort: impl Weigh<L>,
    layout: &impl Layout,
) -> [Measured; L] {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn on_avx2<const N: usize, const L: usize>(
            lanes: &Lanes<N, L>,
            systems: &[&System<N>; L],
            road: &RoadSamples,
            dt: f64,
            warmup: f64,
            record_dt: Option<f64>,
            comfort: impl Weigh<L>,
            layout: &impl Layout,
        ) -> [Measured; L] {
            run(lanes, systems, road, dt, warmup, record_dt, comfort, layout)
        }
        if isa == Isa::Detected && avx2() {
            // SAFETY: the processor supports AVX2, checked just above.
            return unsafe {
                on_avx2(lanes, systems, road, dt, warmup, record_dt, comfort, layout)
            };
        }
    }
    run(lanes, systems, road, dt, warmup, record_dt, comfort, layout)
}

/// [`measure_lanes`], its sprung accelerations handed to `comfort` (a
/// type of its own for each choice, so that the loop without the
/// weighting compiles as it did before it). Always inlined, so that it is
/// compiled for the instruction set of the [`dispatch`] that calls it.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn run<const N: usize, const L: usize>(
    lanes: &Lanes<N, L>,
    systems: &[&System<N>; L],
    road: &RoadSamples,
    dt: f64,
    warmup: f64,
    record_dt: Option<f64>,
    mut comfort: impl Weigh<L>,
    layout: &impl Layout,
) -> [Measured; L] {
    let samples = road.samples();
    // As `Rk4Linear::init`: time in whole steps, two road samples a step.
    let mut k = (-warmup / dt).round() as i64;
    let mut i = (2 * k).rem_euclid(road.len() as i64) as usize;
    let (mut q, mut v) = ([[0.0; L]; N], [[0.0; L]; N]);
    let mut steps = 0usize;
    let advance =
        |q: &mut Masses<N, L>, v: &mut Masses<N, L>, i: &mut usize| lanes.advance(samples, q, v, i);
    let mut u = road.at(i);
    while k < 0 {
        comfort.warm(|| lanes.accel(&q, &v, u.0, u.1));
        u = advance(&mut q, &mut v, &mut i);
        k += 1;
        steps += 1;
    }
    let k_stop = (road.period() / dt).round() as i64;
    let every = record_dt.map(|r| ((r / dt).round() as usize).max(1));
    let mut series: [Option<Series>; L] = std::array::from_fn(|_| {
        every.map(|e| Series {
            dt: e as f64 * dt,
            ..Series::default()
        })
    });
    let t_start = k as f64 * dt;
    let (e_start, corrections) = window_start(systems, road, (&q, &v), t_start, u, dt, k < k_stop);
    let mut sums = LaneSums::ZERO;
    let half = 0.5 * dt;
    // `measure`'s weights: the pending half step plus this one's half.
    let mut w = 0.0 + half;
    let mut k_window = 0usize;
    while k < k_stop {
        let o = lanes.observe(layout, &q, &v, u.0, u.1);
        sums.add(w, &o);
        comfort.measure(&o.accel);
        if let Some(e) = every {
            if k_window % e == 0 {
                record(&mut series, &o);
            }
        }
        w = half + half;
        u = advance(&mut q, &mut v, &mut i);
        k += 1;
        steps += 1;
        k_window += 1;
    }
    let last = if k_window == 0 { 0.0 } else { half };
    sums.add(last, &lanes.observe(layout, &q, &v, u.0, u.1));
    let t_end = k as f64 * dt;
    let duration = t_end - t_start;
    std::array::from_fn(|l| {
        let p = point(systems[l], &q, &v, l, t_end, u);
        let mut s = sums.lane(l, corrections[l]);
        s.correct((systems[l], systems[l]), road, &p, 2.0 * last, 0.0);
        let e_end = systems[l].energy(&p.x.q, &p.x.v, (p.zr, p.vr), p.pieces);
        let mut metrics = s.finish(duration, e_end - e_start[l]);
        comfort.finish(l).write(&mut metrics);
        Measured {
            metrics,
            series: series[l].take(),
            steps,
            rejected: 0,
            switches: 0,
            duration,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::TimeMetric;
    use crate::time::measure::measure;
    use crate::time::model::TimeModel;
    use crate::time::road::ProfileSpec;
    use crate::time::simulate::{SimulationConfig, simulate, simulate_many};
    use crate::{Design, FrequencyModel};

    /// Six designs about the paper's (a stiff one among them, whose map
    /// takes substeps), their (traditional, HVRS) linear models.
    fn models() -> Vec<(TimeModel, TimeModel)> {
        let fm = FrequencyModel::paper().unwrap();
        let mut designs = vec![Design::paper()];
        for (delta, chi, varsigma, u_h, xi) in [
            (1.2, 4.0, 0.02, 0.15, 0.3),
            (2.0, 6.0, 0.005, 0.05, 0.5),
            (4.5, 15.0, 0.01, 0.02, 0.2),
            (1.0, 3.0, 0.03, 0.3, 0.8),
            (3.0, 9.0, 0.002, 0.01, 1.5),
        ] {
            designs.push(Design::new(delta, chi, varsigma, u_h, xi).unwrap());
        }
        designs
            .iter()
            .map(|d| {
                let (t, h) = fm.networks(d).unwrap();
                (TimeModel::linear(&t), TimeModel::linear(&h))
            })
            .collect()
    }

    fn road() -> RoadSamples {
        let spec = ProfileSpec {
            duration_s: 10.0,
            ..ProfileSpec::paper()
        };
        RoadSamples::generate(&spec, 5e-5).unwrap()
    }

    fn bits(m: &crate::TimeMetrics) -> Vec<u64> {
        TimeMetric::ALL.iter().map(|t| t.get(m).to_bits()).collect()
    }

    /// Whether the comfort metrics were measured.
    fn weighted(m: &crate::TimeMetrics) -> bool {
        TimeMetric::COMFORT.iter().all(|t| t.get(m).is_finite())
    }

    fn one_lane<const N: usize>(model: &TimeModel, road: &RoadSamples, record: Option<f64>) {
        let sys = System::<N>::new(model).unwrap();
        let substeps = crate::time::simulate::rk4_substeps(model.fastest_mode(), 1e-4);
        let map = Rk4Linear::new(&sys, 1e-4, substeps);
        let want = measure(&sys, road, &mut map.clone(), 1.0, record, true).unwrap();
        let wk = WkFilter::new(1e-4).unwrap();
        let [got] = measure_lanes::<N, 1>(&[&sys], &[&map], road, (1e-4, Some(&wk)), 1.0, record);
        assert_eq!(bits(&got.metrics), bits(&want.metrics));
        // Weighted, not NaN on both sides.
        assert!(weighted(&got.metrics));
        assert_eq!((got.steps, got.duration), (want.steps, want.duration));
        assert_eq!(got.series, want.series);
    }

    /// One lane gives the general loop's numbers bitwise: every metric, the
    /// records, the counts.
    #[test]
    fn one_lane_is_the_general_loop() {
        let road = road();
        for (t, h) in models() {
            one_lane::<2>(&t, &road, Some(1e-3));
            one_lane::<3>(&h, &road, None);
            one_lane::<3>(&h, &road, Some(5e-4));
        }
    }

    /// The shipped cars take the fixed layouts, and the layout read at run
    /// time gives the same numbers on them, bitwise (one design and a
    /// batch of four, with and without the comfort weighting and records).
    #[test]
    fn fixed_layouts_are_the_run_time_layout() {
        fn check<const N: usize, const L: usize>(models: [&TimeModel; L], fixed: &impl Layout) {
            let road = road();
            let systems: [System<N>; L] = models.map(|m| System::<N>::new(m).unwrap());
            let substeps =
                |m: &TimeModel| crate::time::simulate::rk4_substeps(m.fastest_mode(), 1e-4);
            let maps: [Rk4Linear<N>; L] =
                std::array::from_fn(|l| Rk4Linear::new(&systems[l], 1e-4, substeps(models[l])));
            let (systems, maps) = (systems.each_ref(), maps.each_ref());
            let lanes = Lanes::new(&systems, &maps);
            assert!(same(&lanes, fixed));
            let wk = WkFilter::new(1e-4).unwrap();
            for record in [None, Some(1e-3)] {
                let a = run(
                    &lanes,
                    &systems,
                    &road,
                    1e-4,
                    0.5,
                    record,
                    Comfort::<L>::new(&wk),
                    fixed,
                );
                let b = run(
                    &lanes,
                    &systems,
                    &road,
                    1e-4,
                    0.5,
                    record,
                    Comfort::<L>::new(&wk),
                    &lanes,
                );
                let c = run(
                    &lanes, &systems, &road, 1e-4, 0.5, record, Unweighted, &lanes,
                );
                for l in 0..L {
                    assert_eq!(bits(&a[l].metrics), bits(&b[l].metrics));
                    assert_eq!(a[l].series, b[l].series);
                    assert!(a[l].metrics.power_total.is_finite());
                    assert!(weighted(&a[l].metrics) && !weighted(&c[l].metrics));
                }
            }
        }
        let models = models();
        let (t, h) = &models[0];
        check::<2, 1>([t], &TwoMass);
        check::<3, 1>([h], &ThreeMass);
        let hs: Vec<&TimeModel> = models.iter().map(|m| &m.1).take(4).collect();
        check::<3, 4>([hs[0], hs[1], hs[2], hs[3]], &ThreeMass);
        let ts: Vec<&TimeModel> = models.iter().map(|m| &m.0).take(4).collect();
        check::<2, 4>([ts[0], ts[1], ts[2], ts[3]], &TwoMass);
        // Another layout is not taken for them.
        let sys = System::<3>::new(h).unwrap();
        let map = Rk4Linear::new(&sys, 1e-4, 1);
        let lanes = Lanes::new(&[&sys], &[&map]);
        assert!(!same(&lanes, &TwoMass) && same(&lanes, &ThreeMass));
    }

    /// The loop compiled for AVX2 (where the processor has it) gives the
    /// baseline build's bits: every metric and record of one design and of
    /// batches of four and eight, with and without comfort and records.
    #[test]
    fn every_instruction_set_gives_the_baseline_bits() {
        fn check<const N: usize, const L: usize>(models: [&TimeModel; L]) {
            let road = road();
            let systems: [System<N>; L] = models.map(|m| System::<N>::new(m).unwrap());
            let substeps =
                |m: &TimeModel| crate::time::simulate::rk4_substeps(m.fastest_mode(), 1e-4);
            let maps: [Rk4Linear<N>; L] =
                std::array::from_fn(|l| Rk4Linear::new(&systems[l], 1e-4, substeps(models[l])));
            let (systems, maps) = (systems.each_ref(), maps.each_ref());
            let wk = WkFilter::new(1e-4).unwrap();
            for (wk, record) in [(None, None), (Some(&wk), Some(1e-3))] {
                let on =
                    |isa| measure_lanes_on(isa, &systems, &maps, &road, (1e-4, wk), 0.5, record);
                let (a, b) = (on(Isa::Detected), on(Isa::Baseline));
                for l in 0..L {
                    assert_eq!(bits(&a[l].metrics), bits(&b[l].metrics));
                    assert_eq!(a[l].series, b[l].series);
                    assert!(a[l].metrics.power_total.is_finite());
                    assert_eq!(weighted(&a[l].metrics), wk.is_some());
                }
            }
        }
        let models = models();
        let (t, h) = &models[0];
        check::<2, 1>([t]);
        check::<3, 1>([h]);
        let hs: Vec<&TimeModel> = models.iter().map(|m| &m.1).take(4).collect();
        check::<3, 4>([hs[0], hs[1], hs[2], hs[3]]);
        let ts: Vec<&TimeModel> = models.iter().map(|m| &m.0).take(4).collect();
        check::<2, 4>([ts[0], ts[1], ts[2], ts[3]]);
        // Eight lanes, as `simulate_many` batches them on AVX2.
        let k = models.len();
        check::<3, 8>(std::array::from_fn(|l| &models[l % k].1));
        check::<2, 8>(std::array::from_fn(|l| &models[(l + 1) % k].0));
    }

    /// Designs in lanes give the numbers each gives alone, bitwise, however
    /// they are batched (a short last batch, a stiff design among them).
    #[test]
    fn lanes_are_each_design_alone() {
        let road = road();
        let cfg = SimulationConfig {
            warmup_s: 1.0,
            linear_substeps: true,
            comfort: true,
            ..SimulationConfig::default()
        };
        let all = models();
        // Interleaved: 2- and 3-mass models, six of each and again the first
        // five (a full batch and a short one at 8 lanes and at 4).
        let list: Vec<&TimeModel> = all
            .iter()
            .chain(&all[..5])
            .flat_map(|(t, h)| [t, h])
            .collect();
        assert_eq!(all.len(), 6);
        let many = simulate_many(&list, &road, &cfg);
        let mut stiff = false;
        for (m, got) in list.iter().zip(many) {
            let got = got.unwrap();
            let want = simulate(m, &road, &cfg).unwrap();
            assert_eq!(bits(&got.metrics), bits(&want.metrics));
            assert!(weighted(&got.metrics));
            assert_eq!(
                (got.steps, got.rk4_substeps, got.measured_s),
                (want.steps, want.rk4_substeps, want.measured_s)
            );
            stiff |= got.rk4_substeps > 1;
        }
        assert!(stiff, "no design took substeps");
        // A batch of one design and one of the first three: the same.
        let again = simulate_many(&list[1..2], &road, &cfg);
        let first = simulate(list[1], &road, &cfg).unwrap();
        assert_eq!(
            bits(&again[0].as_ref().unwrap().metrics),
            bits(&first.metrics)
        );
    }
}
