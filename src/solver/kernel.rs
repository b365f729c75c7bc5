//! Run-time selection of the arithmetic kernel the exact step runs on.
//!
//! An FMU must run on any x86-64, so the crate is compiled for the baseline instruction set
//! (SSE2: two doubles per instruction). Where the processor has AVX2 the same loops are compiled
//! a second time with AVX2 enabled (four doubles per instruction) and chosen at run time.
//!
//! Both kernels give bit-identical results: they are the same Rust source (one
//! `#[inline(always)]` body instantiated twice), every sum is formed in the order that source
//! writes, and neither uses fused multiply-add (Rust never contracts `a * b + c`, and FMA is not
//! enabled). Vectorising runs the independent rows side by side; it does not reorder any row's sum.
//! `tests/kernels.rs` runs both and compares the bits.
//!
//! On other architectures (aarch64 for macOS arm64, where NEON is baseline anyway) only the
//! portable kernel exists.

/// Which compiled copy of the step's loops runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Kernel(Choice);

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Choice {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2,
}

impl Kernel {
    /// The baseline kernel, compiled for the target's minimum instruction set.
    pub const PORTABLE: Kernel = Kernel(Choice::Portable);

    /// The widest kernel this processor runs.
    pub fn detect() -> Kernel {
        Self::avx2().unwrap_or(Self::PORTABLE)
    }

    /// The AVX2 kernel, if this processor has AVX2 (never on other architectures).
    pub fn avx2() -> Option<Kernel> {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                return Some(Kernel(Choice::Avx2));
            }
        }
        None
    }

    /// Short name for figures: `"portable"` or `"avx2"`.
    pub fn name(self) -> &'static str {
        match self.0 {
            Choice::Portable => "portable",
            #[cfg(target_arch = "x86_64")]
            Choice::Avx2 => "avx2",
        }
    }

    /// Run `body` compiled for this kernel. `body` must be an `#[inline(always)]` function (or
    /// a closure calling one) so that its loops are compiled inside the wrapper.
    #[inline(always)]
    pub(crate) fn run<R>(self, body: impl FnOnce() -> R) -> R {
        match self.0 {
            Choice::Portable => body(),
            #[cfg(target_arch = "x86_64")]
            Choice::Avx2 => {
                // SAFETY: a `Kernel` with `Choice::Avx2` is only constructed by `Kernel::avx2`
                // after `is_x86_feature_detected!("avx2")` returned true on this processor, so
                // the AVX2 instructions of `with_avx2` are available.
                #[allow(unsafe_code)]
                unsafe {
                    with_avx2(body)
                }
            }
        }
    }
}

impl Default for Kernel {
    fn default() -> Self {
        Self::detect()
    }
}

/// `body` inlined into a function compiled with AVX2 enabled (FMA stays off).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn with_avx2<R>(body: impl FnOnce() -> R) -> R {
    body()
}
