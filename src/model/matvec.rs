//! Dense matrix–vector products y = W z, the hot loop of the span model's
//! right-hand side (`model::sine_field`). On x86-64 processors with AVX2
//! and FMA (detected once, at run time) four rows and eight columns go
//! through 256-bit registers at a time; elsewhere a portable loop does the
//! same sums. The two differ only by rounding (the fused multiply–add
//! rounds once).

/// Columns of a [`RowMajor`] matrix are padded to a multiple of this.
pub(crate) const LANES: usize = 8;

/// A row-major matrix whose row length is a multiple of [`LANES`]
/// (the padding holds zeros).
#[derive(Debug, Clone)]
pub(crate) struct RowMajor {
    pub rows: usize,
    pub cols: usize,
    pub data: Vec<f64>,
}

impl RowMajor {
    /// A zero matrix of `rows` rows and at least `cols` columns.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        let cols = cols.div_ceil(LANES) * LANES;
        RowMajor {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// Row r, mutable.
    pub fn row_mut(&mut self, r: usize) -> &mut [f64] {
        &mut self.data[r * self.cols..(r + 1) * self.cols]
    }

    /// out = W z (`z` holds at least `cols` entries; `out` has `rows`), by
    /// the AVX2/FMA kernel where the processor has it.
    pub fn mul_vec(&self, z: &[f64], out: &mut [f64]) {
        self.mul_vec_with(z, out, true)
    }

    /// [`RowMajor::mul_vec`]; `simd` false forces the portable loop (tests).
    pub fn mul_vec_with(&self, z: &[f64], out: &mut [f64], simd: bool) {
        assert!(
            self.cols.is_multiple_of(LANES)
                && z.len() >= self.cols
                && out.len() == self.rows
                && self.data.len() == self.rows * self.cols
        );
        #[cfg(target_arch = "x86_64")]
        if simd && simd_available() {
            // SAFETY: the processor has AVX2 and FMA (checked on the line
            // above), and the lengths and the column padding are asserted.
            unsafe { avx2::mul_vec(&self.data, self.cols, z, out) };
            return;
        }
        let _ = simd;
        portable(&self.data, self.cols, z, out);
    }
}

/// The environment variable that forces the portable path of every kernel
/// (set to anything but empty or `0`), read once per process: the AVX2
/// copies are then never run, as on a processor without AVX2 and FMA.
pub const PORTABLE_ENV: &str = "HOIST_PORTABLE";

/// Whether the AVX2/FMA kernels run: the processor has AVX2 and FMA and
/// [`PORTABLE_ENV`] does not force the portable path (decided once).
pub(crate) fn simd_available() -> bool {
    static SIMD: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *SIMD.get_or_init(|| {
        let forced = std::env::var_os(PORTABLE_ENV).is_some_and(|v| !v.is_empty() && v != "0");
        !forced && processor_has_avx2_fma()
    })
}

fn processor_has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Calls `f` with this thread's scratch buffer of at least `len` entries
/// (no allocation once it has grown; its contents are left from the last
/// use, so `f` must write what it reads).
pub(crate) fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    thread_local! {
        static SCRATCH: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    SCRATCH.with_borrow_mut(|buf| {
        if buf.len() < len {
            buf.resize(len, 0.0);
        }
        f(&mut buf[..len])
    })
}

/// Row by row, four partial sums per row so that consecutive adds do not
/// wait on each other.
fn portable(w: &[f64], cols: usize, z: &[f64], out: &mut [f64]) {
    for (o, row) in out.iter_mut().zip(w.chunks_exact(cols.max(1))) {
        let mut acc = [0.0f64; 4];
        for (wc, zc) in row.chunks_exact(4).zip(z.chunks_exact(4)) {
            for k in 0..4 {
                acc[k] += wc[k] * zc[k];
            }
        }
        *o = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;

    /// out = W z, W row-major with `cols` (a multiple of 8) columns.
    ///
    /// # Safety
    /// The processor must have AVX2 and FMA; `w.len() == out.len() * cols`,
    /// `z.len() >= cols` and `cols % 8 == 0`.
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn mul_vec(w: &[f64], cols: usize, z: &[f64], out: &mut [f64]) {
        debug_assert!(cols.is_multiple_of(8) && w.len() == out.len() * cols && z.len() >= cols);
        let rows = out.len();
        let zp = z.as_ptr();
        let sum = |v: __m256d| {
            let mut t = [0.0; 4];
            // SAFETY: `t` holds four f64.
            unsafe { _mm256_storeu_pd(t.as_mut_ptr(), v) };
            (t[0] + t[1]) + (t[2] + t[3])
        };
        let mut r = 0;
        // Four rows at a time, two accumulators per row (eight chains of
        // fused multiply–adds in flight); every z chunk is loaded once per
        // four rows.
        while r + 4 <= rows {
            // SAFETY (all loads, and the store): rows r..r+4 and columns
            // c..c+8 lie inside `w` and `z`, and r..r+4 inside `out`, by the
            // lengths checked by the caller.
            unsafe {
                let p0 = w.as_ptr().add(r * cols);
                let (p1, p2, p3) = (p0.add(cols), p0.add(2 * cols), p0.add(3 * cols));
                let mut a = [_mm256_setzero_pd(); 8];
                let mut c = 0;
                while c < cols {
                    let z0 = _mm256_loadu_pd(zp.add(c));
                    let z1 = _mm256_loadu_pd(zp.add(c + 4));
                    a[0] = _mm256_fmadd_pd(_mm256_loadu_pd(p0.add(c)), z0, a[0]);
                    a[1] = _mm256_fmadd_pd(_mm256_loadu_pd(p1.add(c)), z0, a[1]);
                    a[2] = _mm256_fmadd_pd(_mm256_loadu_pd(p2.add(c)), z0, a[2]);
                    a[3] = _mm256_fmadd_pd(_mm256_loadu_pd(p3.add(c)), z0, a[3]);
                    a[4] = _mm256_fmadd_pd(_mm256_loadu_pd(p0.add(c + 4)), z1, a[4]);
                    a[5] = _mm256_fmadd_pd(_mm256_loadu_pd(p1.add(c + 4)), z1, a[5]);
                    a[6] = _mm256_fmadd_pd(_mm256_loadu_pd(p2.add(c + 4)), z1, a[6]);
                    a[7] = _mm256_fmadd_pd(_mm256_loadu_pd(p3.add(c + 4)), z1, a[7]);
                    c += 8;
                }
                // The four row sums at once, each (t₀ + t₁) + (t₂ + t₃) of
                // its lanes as in `sum`: hadd pairs the lanes of two rows,
                // the lane swap and one add finish all four.
                let v = [0, 1, 2, 3].map(|q| _mm256_add_pd(a[q], a[q + 4]));
                let h01 = _mm256_hadd_pd(v[0], v[1]);
                let h23 = _mm256_hadd_pd(v[2], v[3]);
                let lo = _mm256_permute2f128_pd::<0x20>(h01, h23);
                let hi = _mm256_permute2f128_pd::<0x31>(h01, h23);
                _mm256_storeu_pd(out.as_mut_ptr().add(r), _mm256_add_pd(lo, hi));
            }
            r += 4;
        }
        // The remaining rows one at a time.
        while r < rows {
            // SAFETY: as above, for row r.
            unsafe {
                let p = w.as_ptr().add(r * cols);
                let (mut a0, mut a1) = (_mm256_setzero_pd(), _mm256_setzero_pd());
                let mut c = 0;
                while c < cols {
                    a0 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(c)), _mm256_loadu_pd(zp.add(c)), a0);
                    a1 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(c + 4)), _mm256_loadu_pd(zp.add(c + 4)), a1);
                    c += 8;
                }
                out[r] = sum(_mm256_add_pd(a0, a1));
            }
            r += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The four-row block and the one-row tail of the AVX2 kernel add the
    /// same products in the same order: a row gives the same bits in
    /// either (rows 0 and 4 of a five-row matrix are equal).
    #[test]
    fn the_row_block_and_the_row_tail_agree_bit_for_bit() {
        if !simd_available() {
            return;
        }
        let cols = 72;
        let mut w = RowMajor::zeros(5, cols);
        for r in 0..5 {
            for (c, v) in w.row_mut(r).iter_mut().enumerate() {
                *v = (((r % 4) * 7 + c * 13) as f64 * 0.731).sin() * 10f64.powi((c % 5) as i32 - 2);
            }
        }
        let z: Vec<f64> = (0..cols).map(|c| (c as f64 * 1.37).cos()).collect();
        let mut out = vec![0.0; 5];
        w.mul_vec(&z, &mut out);
        assert_eq!(out[0].to_bits(), out[4].to_bits(), "{} vs {}", out[0], out[4]);
    }

    /// Both kernels equal the plain sum, for row counts that are and are
    /// not multiples of four.
    #[test]
    fn kernels_equal_the_plain_product() {
        for (rows, cols) in [(1, 3), (4, 8), (7, 61), (30, 122), (61, 122)] {
            let mut w = RowMajor::zeros(rows, cols);
            for r in 0..rows {
                for (c, v) in w.row_mut(r)[..cols].iter_mut().enumerate() {
                    *v = ((r * 31 + c * 17) % 23) as f64 - 11.0 + 0.1 * c as f64;
                }
            }
            let z: Vec<f64> = (0..w.cols)
                .map(|c| if c < cols { (c as f64 * 0.37).sin() } else { 0.0 })
                .collect();
            let expected: Vec<f64> = (0..rows)
                .map(|r| (0..cols).map(|c| w.data[r * w.cols + c] * z[c]).sum())
                .collect();
            for simd in [false, simd_available()] {
                let mut out = vec![0.0; rows];
                w.mul_vec_with(&z, &mut out, simd);
                for (a, b) in out.iter().zip(&expected) {
                    assert!(
                        (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                        "{rows}×{cols}, simd {simd}: {a} vs {b}"
                    );
                }
            }
        }
    }
}
