//! The drum winder as one system (P19 §3, with the corrections of
//! docs/model.md §13.2; equations in §8, eq. (32)):
//! the catenary and the vertical rope (transverse, `model::span`) and the
//! longitudinal motion of the whole rope, drum → catenary → head sheave →
//! vertical rope → conveyance, coupled through the Green strain in both
//! spans.
//!
//! **Longitudinal chain.** No slip over the sheave (assumption (3) of P19;
//! docs/model.md §13.2 item 5: the rope's displacement along its path is continuous, so the
//! e^{c_s l_s} transfer of P19's eq. (13) is not used). Along-path displacement at
//! the sheave u_s carries the sheave's rim inertia J_s/R_s²; the conveyance
//! end u_e carries the end mass m. In each span's own coordinate (x from
//! the sheave, `model::span`):
//!
//! * catenary (drum at ψ = 1): u_c = −u_s (1 − ψ) + Σ √2 sin(iπψ) p_ci
//!   (u_c is measured along +x_c, towards the drum, i.e. against the path);
//! * vertical rope: u_v = u_s (1 − ψ) + u_e ψ + Σ √2 sin(iπψ) p_vi.
//!
//! Each span contributes its weak form (ρ D²u − (EA ε)_x, the convective
//! terms with its own V and l̇) times its length; J_s/R_s² and m enter the
//! mass matrix at u_s and u_e. The sheave's bearing friction is left out
//! (P19's c_s = 0.5 is a friction coefficient used as a viscous one, §13.2 item 6).
//!
//! State layout: [X_c, X_v, P, Ẋ_c, Ẋ_v, Ṗ] with P = [p_c, p_v, u_s, u_e].

// The assembly loops index several arrays in step.
#![allow(clippy::needless_range_loop)]

use super::green_strain::GreenStrain;
use super::quadrature::gauss_legendre;
use super::span::{Moments, Span, SpanOp};
use std::f64::consts::{PI, SQRT_2};

/// Most local chain coordinates of one span (sines + 2); the study
/// validation allows at most 50 longitudinal modes.
const MAX_LOCAL: usize = 64;

/// One span's share of the longitudinal chain.
#[derive(Debug, Clone)]
struct ChainPart {
    mom: Moments,
    /// Global chain index of each local coordinate.
    map: Vec<usize>,
    /// The Green-strain coupling of the span's lateral slopes Φ_i' and
    /// chain slopes B_i' at the quadrature nodes.
    green: GreenStrain,
    /// Chain slopes at the sheave B_i'(0).
    slope0: Vec<f64>,
}

/// A trial function: ψ ↦ (value, slope, curvature).
type Trial = fn(f64) -> (f64, f64, f64);

/// The local chain basis: sines, then the extra functions.
fn chain_basis(i: usize, sines: usize, extra: &[Trial], psi: f64) -> (f64, f64, f64) {
    if i < sines {
        let k = (i + 1) as f64 * PI;
        let (s, c) = (k * psi).sin_cos();
        (SQRT_2 * s, SQRT_2 * k * c, -SQRT_2 * k * k * s)
    } else {
        extra[i - sines](psi)
    }
}

fn minus_ramp_down(psi: f64) -> (f64, f64, f64) {
    (-(1.0 - psi), 1.0, 0.0)
}
fn ramp_down(psi: f64) -> (f64, f64, f64) {
    (1.0 - psi, -1.0, 0.0)
}
fn ramp_up(psi: f64) -> (f64, f64, f64) {
    (psi, 1.0, 0.0)
}

impl ChainPart {
    fn new(lateral: &Span, sines: usize, extra: &[Trial], map: Vec<usize>) -> Self {
        let n = sines + extra.len();
        let b = |i: usize, psi: f64| chain_basis(i, sines, extra, psi);
        let mom = Moments::new(n, sines, 3 * sines + 48, b);
        // The cubic coupling holds wavenumbers up to ~4Nπ (see model::vertical).
        let quad = gauss_legendre(5 * lateral.modes.max(sines) + 64);
        let green = GreenStrain::new(
            &quad,
            lateral.dofs(),
            |psi, out| lateral.slopes(psi, out),
            n,
            |psi, out| {
                for (i, o) in out.iter_mut().enumerate() {
                    *o = b(i, psi).1;
                }
            },
        );
        ChainPart {
            mom,
            map,
            green,
            slope0: (0..n).map(|i| b(i, 0.0).1).collect(),
        }
    }

    /// Add this span's terms: its chain residual (× l) into `rp`, the
    /// Green-strain coupling into the lateral residual `rx`, and its mass
    /// (× l) into `mass`.
    #[allow(clippy::too_many_arguments)]
    fn add(
        &self,
        op: &SpanOp,
        ea: f64,
        x: &[f64],
        p: &[f64],
        pd: &[f64],
        rx: &mut [f64],
        rp: &mut [f64],
        mass: &mut [f64],
    ) {
        let n = self.map.len();
        let np = rp.len();
        let l = op.length;
        // Local coordinates on the stack (n ≤ MAX_LOCAL, checked in `Winder::new`).
        let (mut u, mut ud, mut r) = ([0.0; MAX_LOCAL], [0.0; MAX_LOCAL], [0.0; MAX_LOCAL]);
        let (u, ud, r) = (&mut u[..n], &mut ud[..n], &mut r[..n]);
        for (i, &g) in self.map.iter().enumerate() {
            u[i] = p[g];
            ud[i] = pd[g];
        }
        self.mom.subtract_field_terms(op, ea, 0.0, u, ud, r);
        // Green strain at the quadrature points.
        self.green.subtract(x, op.end.e, u, l, ea, rx, r);
        for (j, &gj) in self.map.iter().enumerate() {
            rp[gj] += l * r[j];
            for (i, &gi) in self.map.iter().enumerate() {
                mass[gj * np + gi] += l * op.rho * self.mom.m0[j * n + i];
            }
        }
    }

    /// Longitudinal strain at the sheave u_x(0) [-].
    fn strain_at_sheave(&self, p: &[f64], length: f64) -> f64 {
        self.map.iter().zip(&self.slope0).map(|(&g, s)| s * p[g]).sum::<f64>() / length
    }
}

/// Which span's values an output refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// The catenary.
    Catenary,
    /// The vertical rope.
    Vertical,
}

/// The drum winder: both spans and the longitudinal chain.
#[derive(Debug, Clone)]
pub struct Winder {
    /// The catenary (transverse, clamped at the drum).
    pub catenary: Span,
    /// The vertical rope (transverse).
    pub vertical: Span,
    /// Longitudinal sine modes per span n_a.
    pub axial_modes: usize,
    /// Axial stiffness EA [N].
    pub ea: f64,
    /// Sheave rim inertia J_s/R_s² [kg].
    pub sheave_mass: f64,
    cat: ChainPart,
    vert: ChainPart,
    /// Scratch for the chain mass matrix (assembled at every right-hand side).
    mass: std::cell::RefCell<Vec<f64>>,
}

impl Winder {
    /// Couple the two lateral spans with `axial_modes` longitudinal sines per span.
    pub fn new(catenary: Span, vertical: Span, axial_modes: usize, ea: f64, sheave_mass: f64) -> Self {
        let na = axial_modes;
        assert!(na + 2 <= MAX_LOCAL, "at most {} longitudinal modes", MAX_LOCAL - 2);
        let (s, e) = (2 * na, 2 * na + 1);
        let cat_map: Vec<usize> = (0..na).chain([s]).collect();
        let vert_map: Vec<usize> = (na..2 * na).chain([s, e]).collect();
        let cat = ChainPart::new(&catenary, na, &[minus_ramp_down], cat_map);
        let vert = ChainPart::new(&vertical, na, &[ramp_down, ramp_up], vert_map);
        Winder {
            catenary,
            vertical,
            axial_modes,
            ea,
            sheave_mass,
            cat,
            vert,
            mass: std::cell::RefCell::new(vec![0.0; (2 * na + 2) * (2 * na + 2)]),
        }
    }

    /// Chain coordinates 2n_a + 2.
    pub fn chain_dofs(&self) -> usize {
        2 * self.axial_modes + 2
    }

    /// Positions per state half.
    pub fn dofs(&self) -> usize {
        self.catenary.dofs() + self.vertical.dofs() + self.chain_dofs()
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        2 * self.dofs()
    }

    /// Offset of a span's lateral coordinates in each state half.
    pub fn offset(&self, part: Part) -> usize {
        match part {
            Part::Catenary => 0,
            Part::Vertical => self.catenary.dofs(),
        }
    }

    /// The lateral span of a part.
    pub fn span(&self, part: Part) -> &Span {
        match part {
            Part::Catenary => &self.catenary,
            Part::Vertical => &self.vertical,
        }
    }

    /// Right-hand side for the catenary and vertical operating points (the
    /// vertical op carries the end mass m in `axial_end_mass`).
    pub fn derivative(&self, op_c: &SpanOp, op_v: &SpanOp, y: &[f64], dy: &mut [f64]) {
        let (nc, nv, np) = (self.catenary.dofs(), self.vertical.dofs(), self.chain_dofs());
        let half = nc + nv + np;
        let (pos, vel) = y.split_at(half);
        let (dpos, dvel) = dy.split_at_mut(half);
        let (xc, rest) = pos.split_at(nc);
        let (xv, p) = rest.split_at(nv);
        let (xcd, rest) = vel.split_at(nc);
        let (xvd, pd) = rest.split_at(nv);
        let (rc, rest) = dvel.split_at_mut(nc);
        let (rv, rp) = rest.split_at_mut(nv);
        // 1. lateral residuals
        self.catenary.residual(op_c, xc, xcd, rc);
        self.vertical.residual(op_v, xv, xvd, rv);
        // 2. chain residual and mass, Green-strain coupling
        rp.fill(0.0);
        let mut mass = self.mass.borrow_mut();
        mass.fill(0.0);
        self.cat.add(op_c, self.ea, xc, p, pd, rc, rp, &mut mass);
        self.vert.add(op_v, self.ea, xv, p, pd, rv, rp, &mut mass);
        let (s, e) = (np - 2, np - 1);
        mass[s * np + s] += self.sheave_mass;
        mass[e * np + e] += op_v.axial_end_mass;
        // 3. accelerations
        self.catenary.apply_inverse_mass(op_c, xc, xcd, rc);
        self.vertical.apply_inverse_mass(op_v, xv, xvd, rv);
        cholesky_solve(&mut mass, rp, np);
        dpos.copy_from_slice(vel);
    }

    /// Longitudinal strain at the sheave end of a part [-].
    pub fn strain_at_sheave(&self, part: Part, y: &[f64], length: f64) -> f64 {
        let p = &y[self.catenary.dofs() + self.vertical.dofs()..self.dofs()];
        match part {
            Part::Catenary => self.cat.strain_at_sheave(p, length),
            Part::Vertical => self.vert.strain_at_sheave(p, length),
        }
    }

    /// Frozen longitudinal frequencies of the chain [Hz] (no rope motion, no
    /// lateral displacement), ascending.
    pub fn chain_frequencies(&self, op_c: &SpanOp, op_v: &SpanOp) -> Vec<f64> {
        let frozen = |op: &SpanOp| SpanOp {
            length_rate: 0.0,
            length_acc: 0.0,
            v: 0.0,
            v_rate: 0.0,
            end: Default::default(),
            ..*op
        };
        let (fc, fv) = (frozen(op_c), frozen(op_v));
        let np = self.chain_dofs();
        let half = self.dofs();
        let lat = half - np;
        let dim = 2 * np;
        let s = super::modal::probe_state_matrix(dim, |z, dz| {
            let mut y = vec![0.0; 2 * half];
            y[lat..half].copy_from_slice(&z[..np]);
            y[half + lat..].copy_from_slice(&z[np..]);
            let mut dy = vec![0.0; 2 * half];
            self.derivative(&fc, &fv, &y, &mut dy);
            dz[..np].copy_from_slice(&dy[lat..half]);
            dz[np..].copy_from_slice(&dy[half + lat..]);
        });
        super::modal::oscillation_frequencies(&s, dim)
    }
}

/// Solve A x = b in place (A symmetric positive definite, row-major n × n;
/// A is overwritten by its Cholesky factor, b by x).
fn cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize) {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        let d = d.max(f64::MIN_POSITIVE).sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
}
