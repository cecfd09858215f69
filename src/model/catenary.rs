//! The hoisting catenary: an axially moving string of constant length L_c
//! between the friction pulley (x = 0, fixed) and the head sheave
//! (x = L_c, axial wobble e(t)), docs/model.md §6.
//!
//! PDE (13): ρ(y_tt + 2V y_xt + A_x y_x + V² y_xx) − T_c y_xx = 0 with
//! y(0) = 0, y(L_c) = e(t). Expansion (15):
//! y = Σ_n q_n sin(nπx/L_c) + (x/L_c) e(t). Galerkin ODEs (16)–(18):
//!
//! q̈_m + Σ_n G_mn (2V q̇_n + A_x q_n) + (c² − V²)(mπ/L_c)² q_m + 2ζ ω_m q̇_m
//!   = −c_m ë − d_m (2V ė + A_x e)/L_c
//!
//! with c² = T_c/ρ, c_m = 2(−1)^{m+1}/(mπ), d_m = 2(1 − (−1)^m)/(mπ), and an
//! optional modal damping ratio ζ applied at the moving-string frequency
//! ω_m = mπ(c² − V²)/(c L_c) (eq. (20); ζ = 0 reproduces the papers).
//! Optionally ([`HighOrderTerms`], docs/model.md §12d) the rope's bending
//! stiffness adds (EI/ρ)(mπ/L_c)⁴ q_m (eq. (64)) and a stiffness-proportional
//! damping adds β K_m q̇_m (eq. (65)); both are off by default.
//!
//! State layout: y = [q_1 … q_N, q̇_1 … q̇_N] (q [m], q̇ [m/s]).

use super::excitation::EndMotion;
use super::modal;
use std::f64::consts::PI;

/// Everything the right-hand side needs at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OperatingPoint {
    /// Squared transverse wave speed c² = T_c/ρ [m²/s²].
    pub c2: f64,
    /// Axial rope speed V [m/s], positive from pulley to sheave.
    pub v: f64,
    /// Axial rope acceleration A_x = V̇ [m/s²].
    pub ax: f64,
    /// Sheave-end motion e, ė, ë.
    pub end: EndMotion,
}

/// What the string of eq. (16) leaves out and the high orders feel
/// (docs/model.md §12d): the rope's bending stiffness and a damping that
/// rises with frequency. Both zero (the default) is eq. (16) as it stands.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HighOrderTerms {
    /// Bending stiffness per unit mass b = EI/ρ [m⁴/s²] (eq. (64)).
    pub bending: f64,
    /// Stiffness-proportional damping coefficient β [s] (eq. (65)): mode m
    /// of the rope at rest gets the damping ratio β ω_m / 2.
    pub rayleigh: f64,
}

/// Galerkin model of one catenary with precomputed mode integrals.
#[derive(Debug, Clone)]
pub struct Catenary {
    /// Number of modes N.
    pub modes: usize,
    /// Span length L_c [m].
    pub length: f64,
    /// Modal damping ratio ζ [-].
    pub damping_ratio: f64,
    /// Bending stiffness and stiffness-proportional damping (zero: off).
    pub high_orders: HighOrderTerms,
    /// b κ_m² = (EI/ρ)(mπ/L_c)⁴ [1/s²] per mode (eq. (64)).
    bending: Vec<f64>,
    g: Parity,
    kappa: Vec<f64>,
    ramp: Vec<f64>,
    constant: Vec<f64>,
    midspan: Vec<f64>,
    /// The midspan functional s_m = sin(mπ/2) through the coupling:
    /// (G s)_n = Σ_m G_nm s_m, for [`Catenary::midspan_jerk`].
    coupled_midspan: Vec<f64>,
}

impl Catenary {
    /// Build the model; `modes` ≥ 1 and `length` > 0 are checked by the
    /// study validation.
    pub fn new(modes: usize, length: f64, damping_ratio: f64) -> Self {
        let g = modal::gyroscopic_matrix(modes, length);
        let midspan: Vec<f64> = (1..=modes).map(modal::midspan_value).collect();
        let coupled_midspan = g
            .chunks_exact(modes)
            .map(|row| row.iter().zip(&midspan).map(|(a, b)| a * b).sum())
            .collect();
        Catenary {
            modes,
            length,
            damping_ratio,
            high_orders: HighOrderTerms::default(),
            bending: vec![0.0; modes],
            g: Parity::new(&g, modes),
            kappa: (1..=modes).map(|m| (m as f64 * PI / length).powi(2)).collect(),
            ramp: (1..=modes).map(modal::ramp_projection).collect(),
            constant: (1..=modes).map(modal::constant_projection).collect(),
            midspan,
            coupled_midspan,
        }
    }

    /// The same catenary with the bending stiffness and the
    /// stiffness-proportional damping `terms` (docs/model.md eqs. (64), (65)).
    pub fn with_high_orders(mut self, terms: HighOrderTerms) -> Self {
        self.high_orders = terms;
        self.bending = self.kappa.iter().map(|k| terms.bending * k * k).collect();
        self
    }

    /// Everything that sets this catenary's equations: two catenaries with
    /// equal keys have the same right-hand side.
    pub fn key(&self) -> (usize, f64, f64, HighOrderTerms) {
        (self.modes, self.length, self.damping_ratio, self.high_orders)
    }

    /// State dimension 2N.
    pub fn dim(&self) -> usize {
        2 * self.modes
    }

    /// Right-hand side dy/dt of docs/model.md eqs. (16)–(18); no allocation.
    pub fn derivative(&self, op: &OperatingPoint, y: &[f64], dy: &mut [f64]) {
        self.derivative_inline(op, y, dy)
    }

    /// [`Catenary::derivative`], always inlined (so that a caller compiled
    /// for wider registers compiles it so too).
    #[inline(always)]
    pub(crate) fn derivative_inline(&self, op: &OperatingPoint, y: &[f64], dy: &mut [f64]) {
        let n = 2 * self.modes;
        self.derivative_columns(
            op,
            std::slice::from_ref(&op.end),
            &y[..n],
            &mut dy[..n],
            |_, _, _, _| {},
        )
    }

    /// Eqs. (16)–(18) for several forcing columns at one operating point
    /// `op` (its end motion ignored): column j has the end motion `ends[j]`
    /// and the state block `y[2Nj..2N(j+1)]`. The factors of the operating
    /// point are formed once; each column gets the same operations as
    /// [`Catenary::derivative`]. `after(j, op_j, y_j, dy_j)` runs once each
    /// column's derivative is in place. No allocation.
    #[inline(always)]
    pub(crate) fn derivative_columns(
        &self,
        op: &OperatingPoint,
        ends: &[EndMotion],
        y: &[f64],
        dy: &mut [f64],
        after: impl FnMut(usize, &OperatingPoint, &[f64], &[f64]),
    ) {
        // The bundled studies' mode counts get a fixed-size copy the
        // compiler unrolls (the same operations in the same order).
        match self.modes {
            10 => self.columns_fixed::<10>(op, ends, y, dy, after),
            8 => self.columns_fixed::<8>(op, ends, y, dy, after),
            12 => self.columns_fixed::<12>(op, ends, y, dy, after),
            20 => self.columns_fixed::<20>(op, ends, y, dy, after),
            _ => self.columns_general(op, ends, y, dy, after),
        }
    }

    /// [`Catenary::derivative_columns`] for N = `N` modes: the same body on
    /// slices whose length the compiler knows.
    #[inline(always)]
    fn columns_fixed<const N: usize>(
        &self,
        op: &OperatingPoint,
        ends: &[EndMotion],
        y: &[f64],
        dy: &mut [f64],
        after: impl FnMut(usize, &OperatingPoint, &[f64], &[f64]),
    ) {
        let integrals = (&self.kappa[..N], &self.ramp[..N], &self.constant[..N]);
        self.columns_with(integrals, op, ends, y, dy, after)
    }

    #[inline(always)]
    fn columns_general(
        &self,
        op: &OperatingPoint,
        ends: &[EndMotion],
        y: &[f64],
        dy: &mut [f64],
        after: impl FnMut(usize, &OperatingPoint, &[f64], &[f64]),
    ) {
        let integrals = (&self.kappa[..], &self.ramp[..], &self.constant[..]);
        self.columns_with(integrals, op, ends, y, dy, after)
    }

    /// The columns' loop with the mode integrals given (their length N).
    #[inline(always)]
    fn columns_with(
        &self,
        integrals: (&[f64], &[f64], &[f64]),
        op: &OperatingPoint,
        ends: &[EndMotion],
        y: &[f64],
        dy: &mut [f64],
        mut after: impl FnMut(usize, &OperatingPoint, &[f64], &[f64]),
    ) {
        let n = 2 * integrals.0.len();
        let factors = self.factors(op);
        for (j, ((end, yb), dyb)) in ends
            .iter()
            .zip(y.chunks_exact(n))
            .zip(dy.chunks_exact_mut(n))
            .enumerate()
        {
            let op = OperatingPoint { end: *end, ..*op };
            let (yb, dyb) = (&yb[..n], &mut dyb[..n]);
            self.derivative_body(&op, factors, integrals, yb, dyb);
            after(j, &op, yb, dyb);
        }
    }

    /// The factors of eq. (16) set by the operating point alone: the
    /// moving-string stiffness c² − V² [m²/s²] and the damping factor
    /// 2ζπ(c² − V²)/(c L_c) [1/s] (times m for mode m).
    #[inline(always)]
    fn factors(&self, op: &OperatingPoint) -> Factors {
        let stiff = op.c2 - op.v * op.v;
        let damp = if self.damping_ratio > 0.0 {
            2.0 * self.damping_ratio * PI * stiff / (op.c2.sqrt() * self.length)
        } else {
            0.0
        };
        Factors { stiff, damp }
    }

    /// Eqs. (16)–(18) with the operating point's factors and the mode
    /// integrals κ_m, c_m and d_m given.
    #[inline(always)]
    fn derivative_body(
        &self,
        op: &OperatingPoint,
        Factors { stiff, damp }: Factors,
        (kappa, ramp, constant): (&[f64], &[f64], &[f64]),
        y: &[f64],
        dy: &mut [f64],
    ) {
        let n = kappa.len();
        let (q, qd) = y.split_at(n);
        let (dq, dqd) = dy.split_at_mut(n);
        // 1. coupling argument w = 2V q̇ + A_x q, kept in dq until the end
        for ((w, &qi), &qdi) in dq.iter_mut().zip(q).zip(qd) {
            *w = 2.0 * op.v * qdi + op.ax * qi;
        }
        // 2. forcing by the sheave-end motion
        let e = &op.end;
        let f_const = (2.0 * op.v * e.ed + op.ax * e.e) / self.length;
        // 3. modal accelerations q̈_m: diagonal terms and forcing …
        for m in 0..n {
            dqd[m] = -stiff * kappa[m] * q[m] - ramp[m] * e.edd - constant[m] * f_const;
        }
        if damp != 0.0 {
            for (m, (a, &v)) in dqd.iter_mut().zip(qd.iter()).enumerate() {
                *a -= damp * (m + 1) as f64 * v;
            }
        }
        // … bending (eq. (64)) and the stiffness-proportional damping
        // β K_m q̇_m, K_m = (c² − V²)κ_m + bκ_m² (eq. (65)), where asked …
        let HighOrderTerms { bending, rayleigh } = self.high_orders;
        if bending != 0.0 || rayleigh != 0.0 {
            let bend = &self.bending[..n];
            for m in 0..n {
                dqd[m] -= bend[m] * q[m] + rayleigh * (stiff * kappa[m] + bend[m]) * qd[m];
            }
        }
        // … and the gyroscopic coupling −Σ_n G_mn w_n = Σ_n G_nm w_n (G is skew).
        add_coupling(&self.g, dq, dqd);
        // 4. dq/dt = q̇
        dq.copy_from_slice(qd);
    }

    /// Midspan displacement y(L_c/2) = Σ q_n sin(nπ/2) + e/2 [m].
    pub fn midspan(&self, y: &[f64], e: f64) -> f64 {
        let q = &y[..self.modes];
        q.iter().zip(&self.midspan).map(|(a, b)| a * b).sum::<f64>() + 0.5 * e
    }

    /// Rate of the midspan displacement ẏ(L_c/2) = Σ q̇_n sin(nπ/2) + ė/2 [m/s].
    pub fn midspan_rate(&self, y: &[f64], ed: f64) -> f64 {
        let qd = &y[self.modes..];
        qd.iter().zip(&self.midspan).map(|(a, b)| a * b).sum::<f64>() + 0.5 * ed
    }

    /// Third time derivative of the midspan displacement, y⃛(L_c/2) [m/s³],
    /// where A_x is constant (so V̇ = A_x) and c² changes at the rate
    /// `c2_rate` [m²/s³] (within any stage; docs/model.md eqs. (33d), (33e)):
    /// the midspan functional of the time derivative of eq. (16),
    ///
    ///   q⃛_m = −(ċ² − 2V A_x) κ_m q_m − (c² − V²) κ_m q̇_m − c_m e⃛ − d_m (2V ë + 3A_x ė)/L_c
    ///          − 2ζ(ω̇_m q̇_m + ω_m q̈_m) + Σ_n G_nm (2V q̈_n + 3A_x q̇_n),
    ///
    /// from the state y, its derivative f = ẏ (so q̈ = f's velocity half),
    /// the end motion at `op` and its third derivative `eddd` [m/s³].
    #[inline(always)]
    pub fn midspan_jerk(&self, op: &OperatingPoint, c2_rate: f64, y: &[f64], f: &[f64], eddd: f64) -> f64 {
        let n = self.modes;
        let (q, qd) = y.split_at(n);
        let qdd = &f[n..];
        let e = &op.end;
        let stiff = op.c2 - op.v * op.v;
        // The rates of the moving-string stiffness c² − V², of the forcing
        // argument 2V ė + A_x e and of the coupling argument 2V q̇ + A_x q
        // (the constant-speed stage's A_x = 0 keeps its own arithmetic).
        let accelerating = op.ax != 0.0;
        let stiff_rate = if accelerating {
            c2_rate - 2.0 * op.v * op.ax
        } else {
            c2_rate
        };
        let forcing_rate = if accelerating {
            2.0 * op.v * e.edd + 3.0 * op.ax * e.ed
        } else {
            2.0 * op.v * e.edd + op.ax * e.ed
        };
        let coupling_ax = if accelerating { 3.0 * op.ax } else { op.ax };
        let mut sum = 0.0;
        for m in 0..n {
            let s = self.midspan[m];
            if s != 0.0 {
                sum += s
                    * (-stiff_rate * self.kappa[m] * q[m]
                        - stiff * self.kappa[m] * qd[m]
                        - self.ramp[m] * eddd
                        - self.constant[m] * forcing_rate / self.length);
            }
            sum += self.coupled_midspan[m] * (2.0 * op.v * qdd[m] + coupling_ax * qd[m]);
        }
        let HighOrderTerms { bending, rayleigh } = self.high_orders;
        if bending != 0.0 || rayleigh != 0.0 {
            // d/dt of −b κ_m² q_m − β((c² − V²)κ_m + bκ_m²) q̇_m (eqs. (64), (65)).
            for m in 0..n {
                let s = self.midspan[m];
                if s != 0.0 {
                    let k = stiff * self.kappa[m] + self.bending[m];
                    sum -= s * (self.bending[m] * qd[m] + rayleigh * (stiff_rate * self.kappa[m] * qd[m] + k * qdd[m]));
                }
            }
        }
        if self.damping_ratio > 0.0 {
            // 2ζω_m = 2ζ mπ (c² − V²)/(c L_c); its rate is 2ζ mπ/L_c times
            // (ċ² − 2V A_x)/c − (c² − V²) ċ²/(2c³), which is
            // ċ² (c² + V²)/(2c³) where A_x = 0.
            let c = op.c2.sqrt();
            let k = 2.0 * self.damping_ratio * PI / self.length;
            let damp = k * stiff / c;
            let damp_rate = if accelerating {
                k * (stiff_rate / c - stiff * c2_rate / (2.0 * c * op.c2))
            } else {
                k * c2_rate * (op.c2 + op.v * op.v) / (2.0 * c * op.c2)
            };
            for m in 0..n {
                let s = self.midspan[m] * (m + 1) as f64;
                sum -= s * (damp_rate * qd[m] + damp * qdd[m]);
            }
        }
        sum + 0.5 * eddd
    }

    /// Displacement y(x) at any point of the span [m].
    pub fn displacement(&self, y: &[f64], e: f64, x: f64) -> f64 {
        let q = &y[..self.modes];
        q.iter()
            .enumerate()
            .map(|(i, qi)| qi * ((i + 1) as f64 * PI * x / self.length).sin())
            .sum::<f64>()
            + x / self.length * e
    }

    /// Keep the interior velocity ẏ continuous when ė jumps by `jump`
    /// (docs/model.md eq. (22)): q̇_m ← q̇_m − Δė · c_m.
    pub fn apply_end_velocity_jump(&self, y: &mut [f64], jump: f64) {
        let n = self.modes;
        for (qd, c) in y[n..].iter_mut().zip(&self.ramp) {
            *qd -= jump * c;
        }
    }

    /// Wickert–Mote functional per unit ρ for constant V (docs/model.md eq. (38)):
    /// H/ρ = (L/4)[Σ q̇_n² + (c² − V²) Σ (nπ/L)² q_n²] [m³/s²], with the
    /// bending energy (L/4) Σ b (nπ/L)⁴ q_n² added where b = EI/ρ > 0 (eq. (64)).
    pub fn wickert_mote(&self, y: &[f64], c2: f64, v: f64) -> f64 {
        let n = self.modes;
        let (q, qd) = y.split_at(n);
        let kin: f64 = qd.iter().map(|x| x * x).sum();
        let pot: f64 = q.iter().zip(&self.kappa).map(|(x, k)| k * x * x).sum();
        let bend: f64 = q.iter().zip(&self.bending).map(|(x, b)| b * x * x).sum();
        0.25 * self.length * (kin + (c2 - v * v) * pot + bend)
    }

    /// The linear state matrix S (2N × 2N, row-major) of ẏ = S y + b(t) at
    /// the operating point `op` (its end motion is ignored), assembled
    /// column by column from [`Catenary::derivative`] so it is the same
    /// physics as the right-hand side, damping and A_x included.
    pub fn state_matrix(&self, op: &OperatingPoint) -> Vec<f64> {
        let op = OperatingPoint {
            end: EndMotion::default(),
            ..*op
        };
        modal::probe_state_matrix(self.dim(), |y, dy| self.derivative(&op, y, dy))
    }

    /// The forcing b(t) = dy/dt at zero state for the end motion `end`.
    pub fn end_forcing(&self, op: &OperatingPoint, end: EndMotion, out: &mut [f64]) {
        let zero = vec![0.0; self.dim()];
        self.derivative(&OperatingPoint { end, ..*op }, &zero, out);
    }
}

/// The factors of eq. (16) shared by every forcing column at one instant.
#[derive(Debug, Clone, Copy)]
struct Factors {
    stiff: f64,
    damp: f64,
}

/// The gyroscopic matrix by parity: G_nm ≠ 0 only for n + m odd (eq. (17)),
/// so the rows of even index (0-based) reach only the odd columns and the
/// rows of odd index only the even ones. Kept as the two dense blocks, the
/// coupling skips the zeros (half the products of the full matrix).
#[derive(Debug, Clone)]
struct Parity {
    n: usize,
    /// Rows n = 0, 2, … at columns m = 1, 3, …: ⌈N/2⌉ × ⌊N/2⌋, row-major.
    from_even: Vec<f64>,
    /// Rows n = 1, 3, … at columns m = 0, 2, …: ⌊N/2⌋ × ⌈N/2⌉, row-major.
    from_odd: Vec<f64>,
}

impl Parity {
    /// The blocks of the row-major N × N matrix `g`.
    fn new(g: &[f64], n: usize) -> Self {
        let pick = |row0: usize, col0: usize| -> Vec<f64> {
            (row0..n)
                .step_by(2)
                .flat_map(|r| (col0..n).step_by(2).map(move |c| g[r * n + c]))
                .collect()
        };
        Parity {
            n,
            from_even: pick(0, 1),
            from_odd: pick(1, 0),
        }
    }
}

/// out[m] += Σ_n G[n][m] w_n (rows of G weighted by w), over the nonzero
/// entries only, in ascending n for every m: the same sums, in the same
/// order, as over the full matrix (the skipped products are zeros).
/// Common mode counts get a fixed-size version the compiler unrolls and
/// vectorises.
#[inline(always)]
fn add_coupling(g: &Parity, w: &[f64], out: &mut [f64]) {
    /// acc[j] = Σ_i block[i][j] src[i] for a rows × cols block; out[2j + shift] += acc[j].
    #[inline(always)]
    fn half<const R: usize, const C: usize>(block: &[f64], w: &[f64], src0: usize, out: &mut [f64], dst0: usize) {
        let (rows, _) = block.as_chunks::<C>();
        let mut acc = [0.0; C];
        for (i, row) in rows.iter().take(R).enumerate() {
            let wn = w[src0 + 2 * i];
            for j in 0..C {
                acc[j] += row[j] * wn;
            }
        }
        for (j, a) in acc.into_iter().enumerate() {
            out[dst0 + 2 * j] += a;
        }
    }
    #[inline(always)]
    fn fixed<const H: usize>(g: &Parity, w: &[f64], out: &mut [f64]) {
        half::<H, H>(&g.from_even, w, 0, out, 1);
        half::<H, H>(&g.from_odd, w, 1, out, 0);
    }
    fn general(block: &[f64], rows: usize, cols: usize, w: &[f64], src0: usize, out: &mut [f64], dst0: usize) {
        if cols == 0 {
            return;
        }
        // Stack scratch up to the 200 modes a study may ask for.
        let mut stack = [0.0; 100];
        let mut heap = Vec::new();
        let acc: &mut [f64] = if cols <= stack.len() {
            &mut stack[..cols]
        } else {
            heap.resize(cols, 0.0);
            &mut heap
        };
        for (i, row) in block.chunks_exact(cols).take(rows).enumerate() {
            let wn = w[src0 + 2 * i];
            for (a, &gm) in acc.iter_mut().zip(row) {
                *a += gm * wn;
            }
        }
        for (j, a) in acc.iter().enumerate() {
            out[dst0 + 2 * j] += a;
        }
    }
    match g.n {
        4 => fixed::<2>(g, w, out),
        6 => fixed::<3>(g, w, out),
        8 => fixed::<4>(g, w, out),
        10 => fixed::<5>(g, w, out),
        12 => fixed::<6>(g, w, out),
        16 => fixed::<8>(g, w, out),
        20 => fixed::<10>(g, w, out),
        n => {
            let (even, odd) = (n.div_ceil(2), n / 2);
            general(&g.from_even, even, odd, w, 0, out, 1);
            general(&g.from_odd, odd, even, w, 1, out, 0);
        }
    }
}

/// Natural frequencies of the axially moving string (docs/model.md eq. (21)):
/// f_n = n (c² − V²)/(2 c L) [Hz].
pub fn moving_string_frequency(n: u32, c2: f64, v: f64, length: f64) -> f64 {
    f64::from(n) * (c2 - v * v) / (2.0 * c2.sqrt() * length)
}

/// Natural frequencies of the moving rope with the bending stiffness
/// b = EI/ρ [m⁴/s²] (docs/model.md eq. (66)) [Hz]: a mode of order n is a
/// wave running with the rope and one running against it, of wavenumbers
/// k₁ + k₂ = 2nπ/L, at one frequency
/// ω = k₁(√(c² + b k₁²) − V) = k₂(√(c² + b k₂²) + V); f_n = ω/2π. Exact at
/// rest (V = 0: ω = (nπ/L)√(c² + b(nπ/L)²), the pinned stiff string) and for
/// b = 0 (eq. (21), the same arithmetic); otherwise it leaves out the short
/// bending boundary layers at the ends (against the converged 120-mode
/// Galerkin model within 5e-5 up to n = 20 at EI = 80 kN·m²,
/// `tests/high_orders.rs`).
/// Below the critical speed (c² > V²) only; at or above it eq. (21).
pub fn stiff_string_frequency(n: u32, c2: f64, v: f64, length: f64, bending: f64) -> f64 {
    if bending == 0.0 || c2 <= v * v {
        return moving_string_frequency(n, c2, v, length);
    }
    let sum = 2.0 * f64::from(n) * PI / length;
    // ω(k) of the wave of wavenumber k running at the speed s·V relative to
    // the frame, and its slope dω/dk.
    let wave = |k: f64, s: f64| {
        let ck = (c2 + bending * k * k).sqrt();
        (k * (ck + s * v), ck + s * v + bending * k * k / ck)
    };
    // h(k₁) = ω₂(K − k₁) − ω₁(k₁) falls from K(c_K + V) > 0 at k₁ = 0 to
    // −K(c_K − V) < 0 at k₁ = K: Newton from the string's root
    // k₁ = K(c + V)/(2c), kept inside the bracket by bisection.
    let (mut lo, mut hi) = (0.0, sum);
    let mut k1 = sum * (1.0 + v / c2.sqrt()) / 2.0;
    for _ in 0..100 {
        let ((w1, d1), (w2, d2)) = (wave(k1, -1.0), wave(sum - k1, 1.0));
        let h = w2 - w1;
        if h == 0.0 {
            break; // on the root (at V = 0 the first guess is)
        }
        if h > 0.0 {
            lo = k1;
        } else {
            hi = k1;
        }
        let next = k1 + h / (d1 + d2);
        let next = if next > lo && next < hi { next } else { 0.5 * (lo + hi) };
        let done = (next - k1).abs() <= 1e-15 * sum;
        k1 = next;
        if done {
            break;
        }
    }
    wave(k1, -1.0).0 / (2.0 * PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The midspan jerk is the time derivative of the midspan acceleration
    /// s·q̈ + ë/2 along a solution: with ẏ = S(c²) y + b(e, ė, ë), the
    /// derivative is Ṡ y + S ẏ + b(ė, ë, e⃛), built here from
    /// [`Catenary::derivative`] alone (the rate at fixed state by a central
    /// difference in time), with and without damping, at V ≠ 0, with
    /// A_x = 0 (the constant-speed stage) and A_x ≠ 0 (V̇ = A_x).
    #[test]
    fn midspan_jerk_is_the_rate_of_the_midspan_acceleration() {
        let none = HighOrderTerms::default();
        let bent = HighOrderTerms {
            bending: 900.0,
            rayleigh: 0.0,
        };
        let both = HighOrderTerms {
            bending: 900.0,
            rayleigh: 4e-4,
        };
        let beta = HighOrderTerms {
            bending: 0.0,
            rayleigh: 4e-4,
        };
        for (modes, zeta, ax, terms) in [
            (7, 0.0, 0.0, none),
            (10, 0.0, 0.0, none),
            (10, 0.02, 0.0, none),
            (7, 0.0, 0.3, none),
            (10, 0.02, -0.7, none),
            (10, 0.0, 0.0, bent),
            (9, 0.0, 0.3, beta),
            (10, 0.02, -0.7, both),
        ] {
            let cat = Catenary::new(modes, 43.88, zeta).with_high_orders(terms);
            let n = cat.dim();
            let y: Vec<f64> = (0..n).map(|i| 1e-3 * ((i as f64 * 0.73 + 0.2).sin())).collect();
            let end = EndMotion {
                e: 4e-4,
                ed: -3e-3,
                edd: 2e-2,
            };
            let eddd = -0.11;
            let op = OperatingPoint {
                c2: 2.2e4,
                v: -9.31,
                ax,
                end,
            };
            let c2_rate = -1.7;
            let mut f = vec![0.0; n];
            cat.derivative(&op, &y, &mut f);
            // S ẏ by the right-hand side at zero end motion; the rest of
            // the rate, at fixed y, by a central difference in time of the
            // right-hand side with c², V (V̇ = A_x) and the end motion moving.
            let mut s_f = vec![0.0; n];
            cat.derivative(
                &OperatingPoint {
                    end: EndMotion::default(),
                    ..op
                },
                &f,
                &mut s_f,
            );
            let moved = |d: f64| {
                let mut out = vec![0.0; n];
                let op = OperatingPoint {
                    c2: op.c2 + c2_rate * d,
                    v: op.v + ax * d,
                    ax,
                    end: EndMotion {
                        e: end.e + end.ed * d,
                        ed: end.ed + end.edd * d,
                        edd: end.edd + eddd * d,
                    },
                };
                cat.derivative(&op, &y, &mut out);
                out
            };
            let dt = 1e-3;
            let (up, down) = (moved(dt), moved(-dt));
            let rate: Vec<f64> = (0..n).map(|i| s_f[i] + (up[i] - down[i]) / (2.0 * dt)).collect();
            let want = cat.midspan_rate(&rate, eddd);
            let got = cat.midspan_jerk(&op, c2_rate, &y, &f, eddd);
            assert!(
                (got - want).abs() < 1e-9 * want.abs(),
                "N = {modes}, ζ = {zeta}, A_x = {ax}, {terms:?}: {got} vs {want}"
            );
        }
    }

    /// The velocity-jump correction keeps the interior ẏ continuous: the
    /// sine series of the ramp x/L converges to it, so the residual at an
    /// interior point falls with N.
    #[test]
    fn end_velocity_jump_keeps_interior_velocity_continuous() {
        let l = 43.88;
        let x = l / 3.0;
        let jump = 0.01;
        let mut residuals = Vec::new();
        for n in [10, 50, 250] {
            let cat = Catenary::new(n, l, 0.0);
            let mut y = vec![0.0; 2 * n];
            cat.apply_end_velocity_jump(&mut y, jump);
            // ẏ(x) after = Σ q̇_n sin(nπx/L) + (x/L)(ė + Δė); before = 0.
            let v: f64 = (0..n)
                .map(|i| y[n + i] * ((i + 1) as f64 * PI * x / l).sin())
                .sum::<f64>()
                + x / l * jump;
            residuals.push((v / jump).abs());
        }
        assert!(residuals[2] < 0.01, "{residuals:?}");
        assert!(
            residuals[0] > residuals[1] && residuals[1] > residuals[2],
            "{residuals:?}"
        );
    }

    /// The coupling over the parity blocks equals the sums over the full
    /// matrix, bit for bit, at fixed-size and general mode counts.
    #[test]
    fn coupling_kernels_agree() {
        for n in [1usize, 2, 4, 5, 6, 8, 10, 12, 16, 20, 23] {
            let full = modal::gyroscopic_matrix(n, 43.88);
            let g = Parity::new(&full, n);
            let w: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37 + 0.1).sin()).collect();
            let mut fast = vec![0.5; n];
            add_coupling(&g, &w, &mut fast);
            let mut slow = vec![0.5; n];
            let mut acc = vec![0.0; n];
            for k in 0..n {
                for m in 0..n {
                    acc[m] += full[k * n + m] * w[k];
                }
            }
            for m in 0..n {
                slow[m] += acc[m];
            }
            assert_eq!(fast, slow, "N = {n}");
        }
    }

    /// The model's y(x) meets the boundary conditions y(0) = 0, y(L) = e.
    #[test]
    fn boundary_values() {
        let cat = Catenary::new(6, 80.0, 0.0);
        let y: Vec<f64> = (0..12).map(|i| 0.01 * (i as f64 + 1.0)).collect();
        assert!(cat.displacement(&y, 0.003, 0.0).abs() < 1e-15);
        assert!((cat.displacement(&y, 0.003, 80.0) - 0.003).abs() < 1e-12);
        assert!((cat.displacement(&y, 0.003, 40.0) - cat.midspan(&y, 0.003)).abs() < 1e-12);
    }
}
