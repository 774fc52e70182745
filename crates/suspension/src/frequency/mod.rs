//! Frequency domain: responses relative to road velocity, band metrics, the
//! paper's P(H) blend, and the fast polynomial path.

/// `$vis fn $name(args) -> T`, running `$kernel(args)` compiled for AVX-512
/// or AVX2 where the processor has them (detected at run time) and for the
/// baseline instruction set otherwise. The kernels use no fused
/// multiply-add, so every build computes the same bits.
macro_rules! dispatched {
    ($(#[$doc:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty = $kernel:ident;) => {
        $(#[$doc])*
        $vis fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                unsafe fn avx512($($arg: $ty),*) -> $ret {
                    $kernel($($arg),*)
                }
                #[target_feature(enable = "avx2")]
                unsafe fn avx2($($arg: $ty),*) -> $ret {
                    $kernel($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the processor supports AVX-512F, checked just above.
                    return unsafe { avx512($($arg),*) };
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the processor supports AVX2, checked just above.
                    return unsafe { avx2($($arg),*) };
                }
            }
            $kernel($($arg),*)
        }
    };
}

pub mod baseline;
pub mod blend;
pub mod compiled;
pub mod evaluator;
pub mod fast;
pub mod grid;
pub mod reference;
pub mod spectral;
pub mod transfer;

pub use blend::{Blend, Peak, reference_peak};
pub use evaluator::{FrequencyModel, PairMetrics};
pub use grid::FrequencyGrid;
pub use spectral::Magnitudes;
pub use transfer::TransferSet;
