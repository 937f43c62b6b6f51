//! `C ← A·B` in f32 on x86-64 CPUs with AVX-512, computing every element exactly as
//! matrixmultiply's FMA kernels do (`KernelAvx512`, and `KernelFmaAvx2` where matrixmultiply
//! is built without AVX-512): from +0, one fused multiply-add per k in order, within blocks
//! of [`KC`] k's whose sums are then added in order. So the numbers are bit for bit those of
//! `matrixmultiply::sgemm`, without its packing of both operands into a freshly allocated
//! buffer on every call — that packing was 18% of a CartPole DQN run (`perf`, 80,80
//! network), more than half as much as the products themselves, at these small sizes.
//! A tile is up to 80 rows (five vectors) by 4 columns of `C`: a whole hidden layer's
//! column in 20 of the 32 vector registers.
//!
//! The vectors run down the columns of `C` (and of `A`), so `A` needs contiguous columns; a
//! transposed `A` (`Wᵀ·dY` in a backward pass) is copied into a scratch buffer first.

use super::kernel::Product;
use std::arch::x86_64::*;
use std::cell::RefCell;

/// matrixmultiply's `S_KC`: how many k's its kernel sums before adding into `C`.
const KC: usize = 256;
/// Lanes of a 512-bit vector of f32.
const LANES: usize = 16;
/// Vectors of rows in one tile.
const MAX_VECTORS: usize = 5;
/// Columns in one tile.
const COLUMNS: usize = 4;

thread_local! {
    /// The transposed `A` of the last call that needed one (grown, never shrunk).
    static TRANSPOSED: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// `c ← A·B` (`c` dense column-major `m × n`, `β = 0`) when this CPU has AVX-512 and
/// `k > 0`; returns false (and leaves `c` alone) otherwise, for the caller to use
/// matrixmultiply.
pub fn sgemm(p: &Product<'_, f32>, c: &mut [f32]) -> bool {
    if p.k == 0 || !is_x86_feature_detected!("avx512f") {
        return false;
    }
    assert_eq!(c.len(), p.m * p.n, "sgemm: output has the wrong length");
    if p.rsa == 1 {
        // SAFETY: the feature is present; `Product`'s strides describe its slices.
        unsafe { kernel(p, p.a, p.csa, c) };
    } else {
        TRANSPOSED.with(|buffer| {
            let mut a = buffer.borrow_mut();
            a.resize(p.m * p.k, 0.0);
            // Row i of Aᵀ's source is read contiguously when csa == 1 (a transposed W).
            for i in 0..p.m {
                for kk in 0..p.k {
                    a[i + kk * p.m] = p.a[i * p.rsa + kk * p.csa];
                }
            }
            // SAFETY: as above; `a` is `m × k` with contiguous columns.
            unsafe { kernel(p, &a, p.m, c) };
        });
    }
    true
}

/// `c ← A·B` with `A`'s element `(i, k)` at `a[i + k·lda]` and `B`'s as `p` says.
#[target_feature(enable = "avx512f")]
unsafe fn kernel(p: &Product<'_, f32>, a: &[f32], lda: usize, c: &mut [f32]) {
    assert!(a.len() >= p.m + (p.k - 1) * lda, "sgemm: A is too short");
    let last_b = (p.k - 1) * p.rsb + (p.n - 1) * p.csb;
    assert!(p.b.len() > last_b, "sgemm: B is too short");
    let (a, b, c) = (a.as_ptr(), p.b.as_ptr(), c.as_mut_ptr());
    let mut k0 = 0;
    while k0 < p.k {
        let block = Block {
            kc: KC.min(p.k - k0),
            a: a.wrapping_add(k0 * lda),
            lda,
            b: b.wrapping_add(k0 * p.rsb),
            rsb: p.rsb,
            first: k0 == 0,
        };
        let mut j = 0;
        while j + COLUMNS <= p.n {
            // SAFETY: columns j..j+COLUMNS of B and C exist (checked above).
            unsafe { columns::<COLUMNS>(&block, p, j, c) };
            j += COLUMNS;
        }
        while j < p.n {
            unsafe { columns::<1>(&block, p, j, c) };
            j += 1;
        }
        k0 += KC;
    }
}

/// One block of k's: `A`'s columns and `B`'s rows `k0..k0+kc`.
struct Block {
    kc: usize,
    a: *const f32,
    lda: usize,
    b: *const f32,
    rsb: usize,
    /// The first block writes `C`; later ones add to it.
    first: bool,
}

/// Columns `j..j+NC` of `C`, in tiles of up to [`MAX_VECTORS`] vectors of rows; the last
/// vector of a tile is masked to the rows that exist.
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn columns<const NC: usize>(block: &Block, p: &Product<'_, f32>, j: usize, c: *mut f32) {
    let b = block.b.wrapping_add(j * p.csb);
    let c = c.wrapping_add(j * p.m);
    let mut i = 0;
    while i < p.m {
        let rows = (p.m - i).min(MAX_VECTORS * LANES);
        let vectors = rows.div_ceil(LANES);
        let in_last = rows - (vectors - 1) * LANES;
        let mask = if in_last == LANES {
            u16::MAX
        } else {
            (1u16 << in_last) - 1
        };
        let at = Tile {
            b,
            csb: p.csb,
            c: c.wrapping_add(i),
            ldc: p.m,
            i,
            mask,
        };
        // SAFETY: rows i..i+rows and columns j..j+NC of C, A and B exist (or are masked off).
        unsafe {
            match vectors {
                1 => tile::<NC, 1>(block, &at),
                2 => tile::<NC, 2>(block, &at),
                3 => tile::<NC, 3>(block, &at),
                4 => tile::<NC, 4>(block, &at),
                _ => tile::<NC, 5>(block, &at),
            }
        }
        i += rows;
    }
}

/// Where a tile is: its columns of `B`, its corner of `C`, its first row, and the mask of
/// its last vector's rows.
struct Tile {
    b: *const f32,
    csb: usize,
    c: *mut f32,
    ldc: usize,
    i: usize,
    mask: u16,
}

/// `NV` vectors of rows by `NC` columns: the sums over the block's k's, in order, one fused
/// multiply-add each, from +0.
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn tile<const NC: usize, const NV: usize>(block: &Block, at: &Tile) {
    let mask = |v: usize| if v + 1 == NV { at.mask } else { u16::MAX };
    let mut acc = [[_mm512_setzero_ps(); NV]; NC];
    for kk in 0..block.kc {
        let column = block.a.wrapping_add(at.i + kk * block.lda);
        let mut av = [_mm512_setzero_ps(); NV];
        for (v, a) in av.iter_mut().enumerate() {
            // SAFETY: these rows of this column exist (or are masked off).
            *a = unsafe { _mm512_maskz_loadu_ps(mask(v), column.wrapping_add(v * LANES)) };
        }
        let row = at.b.wrapping_add(kk * block.rsb);
        for (jj, acc) in acc.iter_mut().enumerate() {
            // SAFETY: column j + jj of B exists.
            let bv = _mm512_set1_ps(unsafe { *row.add(jj * at.csb) });
            for (sum, &a) in acc.iter_mut().zip(&av) {
                *sum = _mm512_fmadd_ps(a, bv, *sum);
            }
        }
    }
    for (jj, acc) in acc.iter().enumerate() {
        for (v, &sum) in acc.iter().enumerate() {
            let out = at.c.wrapping_add(jj * at.ldc + v * LANES);
            // SAFETY: these rows and columns of C exist (or are masked off).
            unsafe {
                let total = if block.first {
                    sum
                } else {
                    _mm512_add_ps(_mm512_maskz_loadu_ps(mask(v), out), sum)
                };
                _mm512_mask_storeu_ps(out, mask(v), total);
            }
        }
    }
}
