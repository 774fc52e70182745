//! The compiled path: the two configurations the model builds, the
//! traditional 2-DOF car ([`crate::network::Network::traditional`]) and the HVRS 3-DOF car
//! ([`crate::network::Network::hvrs`]), with their transfer functions in closed form.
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
//!
//! The rooms: `closed_form` (the coefficients and their set-up per
//! design), `block` (polynomials evaluated over a block of [`LANES`]
//! frequencies), `pass` (one network's pass over the grid), `corrections`
//! (the blend inside the HVRS pass), and here the pair's kernel.

mod block;
mod closed_form;
mod corrections;
mod pass;

pub use closed_form::{Coefficients, HvrsCoefficients, QuarterCar, TraditionalCoefficients};

use super::baseline::{BandSums, PairSums};
use super::blend::Blend;
use super::fast::Needs;
use super::grid::{FrequencyGrid, LANES};
use crate::network::OutputKind;
use block::total;
use corrections::{BlendPlan, TEST};
use pass::pass;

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
        pass::<4, 3, 6, true>(hvrs, grid, plan.as_ref(), needs.comfort)
    } else {
        pass::<4, 3, 6, false>(hvrs, grid, plan.as_ref(), needs.comfort)
    };
    let hv = ph.reduce(hvrs);
    let traditional = if needs.traditional {
        let pt = if needs.means {
            pass::<3, 2, 4, true>(traditional, grid, None, needs.comfort)
        } else {
            pass::<3, 2, 4, false>(traditional, grid, None, needs.comfort)
        };
        pt.reduce(traditional)
    } else {
        BandSums::NOT_COMPUTED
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
        blended.comfort += total(&c.comfort);
    }
    PairSums {
        traditional,
        hvrs: hv,
        blended,
        blended_points: c.points,
    }
}
