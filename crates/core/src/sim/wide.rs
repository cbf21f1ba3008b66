//! Code compiled for wider vector units, chosen at run time: on an x86-64 processor with AVX2
//! (checked once, then cached by the standard library), [`widest`] runs a [`Kernel`] inside a
//! function compiled with AVX2 enabled, so that the kernel's inlined body (the robot step: its
//! ten rays laid out and tested four at a time instead of two) is compiled for it; elsewhere it
//! runs the kernel as built. The shipped binary stays portable (no `-C target-cpu`), and the
//! results do not depend on the path taken: both are the same IEEE double arithmetic,
//! operation for operation, and Rust never fuses a multiply and an add unless told to, so every
//! operation rounds the same way in any vector width.
//!
//! This is the one place in the core that needs `unsafe`: calling a function compiled for a
//! feature the caller was not compiled for, which is sound once the processor is known to have
//! it.

#![allow(unsafe_code)]

/// Work to compile for the widest vector unit: its [`Kernel::run`] must be
/// `#[inline(always)]`, so that it is compiled inside the function that calls it.
pub(crate) trait Kernel {
    /// What the work gives.
    type Output;
    /// Does the work.
    fn run(self) -> Self::Output;
}

/// `kernel.run()`, compiled for the widest vector unit this processor has.
#[inline]
pub(crate) fn widest<K: Kernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { avx2(kernel) };
    }
    kernel.run()
}

/// `kernel.run()`, compiled with AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn avx2<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}
