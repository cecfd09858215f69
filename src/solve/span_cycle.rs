//! One hoisting cycle of a [`Span`]: the vertical rope of either hoist, or
//! the catenary of a drum winder (docs/model.md §7–§8), driven by the
//! study's kinematics, tension law and sheave wobble through the one cycle
//! driver ([`super::driver`]).
//!
//! Conventions (x from the head sheave, see `model::span`):
//! * vertical rope: l = l_v(t), V = l̇ = −v_h lifting, +v_h lowering;
//!   T(ψ) = [m + ρ l (1 − ψ)] g' with g' = g (static law, P19 eq. (6)) or
//!   g + a_c (docs/model.md eq. (5));
//! * catenary: l = l_c, l̇ = 0, V = +v_h lifting (the rope runs from the sheave
//!   towards the drum or friction pulley), −v_h lowering; T(ψ) = T_top −
//!   ρ g l_c sin θ · ψ (eq. (9), with the drum at ψ = 1).
//!
//! The maximum |w(l/2, t)| is taken at the moving midpoint ψ = ½.

use super::cycle::Case;
use super::dop853::{Stats, Tolerances};
use super::driver::{self, CycleModel, Midpoint};
use crate::error::Result;
use crate::model::excitation::{EndMotion, Excitation};
use crate::model::motion::Kinematics;
use crate::model::span::{FarEnd, Span, SpanOp};
use crate::model::vertical::CoupledVertical;
use crate::model::winder::{Part, Winder};
use crate::study::HoistKind;
use crate::study::Study;
use std::f64::consts::PI;

/// Which span of the hoist is simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum SpanKind {
    /// The catenary between the head sheave and the drum or friction pulley.
    Catenary,
    /// The vertical rope between the head sheave and the conveyance.
    Vertical,
}

impl SpanKind {
    /// Both spans, in report order.
    pub const ALL: [SpanKind; 2] = [SpanKind::Catenary, SpanKind::Vertical];

    /// 0 for the catenary, 1 for the vertical rope.
    fn index(self) -> usize {
        usize::from(self == SpanKind::Vertical)
    }

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            SpanKind::Catenary => "catenary",
            SpanKind::Vertical => "vertical",
        }
    }
}

/// One row of a span's time history.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpanSample {
    /// Time [s].
    pub t: f64,
    /// Midpoint displacement w(l/2) [m].
    pub midspan: f64,
    /// Sheave-end excitation e [m].
    pub excitation: f64,
    /// Span length l [m].
    pub length: f64,
    /// Tension at the sheave end T₀ [N].
    pub sheave_tension: f64,
    /// Lateral displacement of the conveyance [m] (0 when clamped).
    pub conveyance: f64,
    /// Transverse strain at the sheave end ε_T = ½ w_x(0)² [-].
    pub sheave_transverse_strain: f64,
    /// Longitudinal strain at the sheave end ε_L = u_x(0) [-] (0 unless the
    /// longitudinal field is coupled in).
    pub sheave_longitudinal_strain: f64,
    /// Vibratory axial force at the sheave EA(ε_L + ε_T) [N] (0 unless coupled).
    pub vibratory_axial_force: f64,
}

/// The model of a span: transverse only, or the vertical rope with its
/// longitudinal field coupled in.
// One model per simulated cycle: the variants' sizes do not matter.
#[allow(clippy::large_enum_variant)]
pub enum Model {
    /// Transverse only.
    Plain(Span),
    /// Vertical rope, longitudinal and transverse (P16 §2).
    Coupled(CoupledVertical),
    /// The whole drum winder (both spans and the longitudinal chain); the
    /// part is the span whose values are reported.
    Winder(Winder, Part),
}

impl Model {
    /// The lateral span.
    pub fn lateral(&self) -> &Span {
        match self {
            Model::Plain(s) => s,
            Model::Coupled(c) => &c.lateral,
            Model::Winder(w, part) => w.span(*part),
        }
    }

    /// Offset of the reported span's lateral coordinates in each state half.
    fn offset(&self) -> usize {
        match self {
            Model::Winder(w, part) => w.offset(*part),
            _ => 0,
        }
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        match self {
            Model::Plain(s) => s.dim(),
            Model::Coupled(c) => c.dim(),
            Model::Winder(w, _) => w.dim(),
        }
    }

    /// Offset of the velocities in the state.
    fn half(&self) -> usize {
        self.dim() / 2
    }

    /// Right-hand side at (k, t).
    pub fn derivative(&self, drive: &SpanDrive, k: usize, t: f64, y: &[f64], dy: &mut [f64]) {
        match self {
            Model::Plain(s) => s.derivative(&drive.op(k, t), y, dy),
            Model::Coupled(c) => c.derivative(&drive.op(k, t), y, dy),
            Model::Winder(w, _) => w.derivative(
                &drive.op_for(SpanKind::Catenary, k, t),
                &drive.op_for(SpanKind::Vertical, k, t),
                y,
                dy,
            ),
        }
    }

    /// Midpoint displacement w(½) [m].
    pub fn midspan(&self, y: &[f64], e: f64) -> f64 {
        self.lateral().midspan(&y[self.offset()..], e)
    }

    /// ∂w(½)/∂t [m/s].
    pub fn midspan_rate(&self, y: &[f64], ed: f64) -> f64 {
        self.lateral().midspan_rate_of(&y[self.half() + self.offset()..], ed)
    }

    /// Keep ẇ continuous across a jump of ė (in every excited span).
    pub fn apply_end_velocity_jump(&self, y: &mut [f64], jump: f64) {
        let h = self.half();
        match self {
            Model::Winder(w, _) => {
                for part in [Part::Catenary, Part::Vertical] {
                    w.span(part)
                        .apply_jump_to_velocities(&mut y[h + w.offset(part)..], jump);
                }
            }
            _ => self.lateral().apply_jump_to_velocities(&mut y[h..], jump),
        }
    }

    /// (conveyance lateral displacement, ε_T, ε_L) at the sheave end.
    fn sheave_values(&self, y: &[f64], op: &SpanOp) -> (f64, f64, f64) {
        let lat = self.lateral();
        let x = &y[self.offset()..];
        let wx = lat.slope_at_sheave(x, op.end.e) / op.length;
        let eps_l = match self {
            Model::Plain(_) => 0.0,
            Model::Coupled(c) => c.longitudinal_strain_at_sheave(y, op.length),
            Model::Winder(w, part) => w.strain_at_sheave(*part, y, op.length),
        };
        (lat.far_end_displacement(x), 0.5 * wx * wx, eps_l)
    }

    fn axial_stiffness(&self) -> f64 {
        match self {
            Model::Plain(_) => 0.0,
            Model::Coupled(c) => c.ea,
            Model::Winder(w, _) => w.ea,
        }
    }
}

/// What one span cycle produced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpanResult {
    /// max_t |w(l/2, t)| [m].
    pub max_abs_midspan: f64,
    /// Time of that maximum [s].
    pub time_of_max: f64,
    /// Range of the sheave-end tension over the cycle [N].
    pub tension_range: (f64, f64),
    /// Range of the frozen-span f₁ (uniform mean tension, moving-string
    /// correction) over the cycle [Hz].
    pub f1_range: (f64, f64),
    /// Integrator statistics summed over the stages.
    pub stats: Stats,
    /// Time history at the study's output interval (empty unless asked for).
    pub history: Vec<SpanSample>,
}

/// The hoist as seen by one span.
pub struct SpanDrive<'a> {
    study: &'a Study,
    payload: f64,
    kind: SpanKind,
    /// The sheave wobble of the case.
    pub excitation: Excitation,
}

impl<'a> SpanDrive<'a> {
    /// The drive of one case.
    pub fn new(study: &'a Study, case: &Case, kind: SpanKind) -> Self {
        SpanDrive {
            study,
            payload: case.payload,
            kind,
            excitation: study.excitation(case.orders.clone()),
        }
    }

    /// The motion of the cycle at (k, t).
    pub(super) fn kinematics(&self, k: usize, t: f64) -> Kinematics {
        self.study.profile.in_stage(k, t)
    }

    /// Sheave-end motion at (k, t).
    pub fn end(&self, k: usize, t: f64) -> EndMotion {
        self.excitation.at(t, &self.kinematics(k, t))
    }

    /// Operating point of the span ODE at (k, t).
    pub fn op(&self, k: usize, t: f64) -> SpanOp {
        self.op_for(self.kind, k, t)
    }

    /// Operating point of either span at (k, t).
    pub fn op_for(&self, kind: SpanKind, k: usize, t: f64) -> SpanOp {
        let s = self.study;
        let r = &s.ropes;
        // 1. kinematics at t; +1 lifting, −1 lowering
        let kin = self.kinematics(k, t);
        let sign = r.direction.sign();
        let lv = r.vertical_length(kin.s);
        let heads = f64::from(r.head_ropes);
        let guides = (s.vertical.conveyance_end == FarEnd::Guided).then_some(());
        // 2. geometry and tension of the span
        let mut op = match kind {
            SpanKind::Vertical => {
                let m_end = r.end_mass(self.payload, kin.s);
                let (t0, t1) = r.vertical_tension(s.tension_law, m_end, lv, &kin);
                SpanOp {
                    length: lv,
                    length_rate: -sign * kin.v,
                    length_acc: -sign * kin.a,
                    v: -sign * kin.v,
                    v_rate: -sign * kin.a,
                    rho: r.rho,
                    t0,
                    t1,
                    end_mass: guides.map_or(0.0, |_| r.suspended_mass_per_rope(self.payload)),
                    guide_stiffness: guides.map_or(0.0, |_| s.vertical.guide_stiffness / heads),
                    guide_damping: guides.map_or(0.0, |_| s.vertical.guide_damping / heads),
                    axial_end_mass: m_end,
                    end: EndMotion::default(),
                }
            }
            SpanKind::Catenary => SpanOp {
                length: s.catenary_length,
                v: sign * kin.v,
                v_rate: sign * kin.a,
                rho: r.rho,
                t0: r.catenary_tension(s.tension_law, self.payload, &kin),
                t1: -r.rho * r.g * s.catenary_length * s.catenary_angle.sin(),
                ..SpanOp::default()
            },
        };
        // 3. sheave-end forcing
        op.end = self.excitation.at(t, &kin);
        op
    }

    /// f₁ of the span at (k, t) from its mean tension, with the
    /// moving-string factor (c² − V²)/c² [Hz].
    pub fn f1(&self, k: usize, t: f64) -> f64 {
        self.f1_of(self.kind, k, t)
    }

    /// f₁ of either span at (k, t) [Hz].
    pub fn f1_of(&self, kind: SpanKind, k: usize, t: f64) -> f64 {
        let op = self.op_for(kind, k, t);
        crate::model::catenary::moving_string_frequency(1, (op.t0 + 0.5 * op.t1) / op.rho, op.v, op.length)
    }

    fn sample(&self, model: &Model, k: usize, t: f64, y: Option<&[f64]>, midspan: f64) -> SpanSample {
        let op = self.op(k, t);
        let (conveyance, eps_t, eps_l) = y.map_or((0.0, 0.0, 0.0), |y| model.sheave_values(y, &op));
        let coupled = !matches!(model, Model::Plain(_));
        SpanSample {
            t,
            midspan,
            excitation: op.end.e,
            length: op.length,
            sheave_tension: op.t0,
            conveyance,
            sheave_transverse_strain: eps_t,
            sheave_longitudinal_strain: eps_l,
            vibratory_axial_force: if coupled {
                model.axial_stiffness() * (eps_l + eps_t)
            } else {
                0.0
            },
        }
    }
}

/// A span model with the hoist that drives it, as a [`CycleModel`].
struct SpanCycle<'a> {
    model: Model,
    drive: SpanDrive<'a>,
    scales: ErrorScales,
}

impl CycleModel for SpanCycle<'_> {
    fn dim(&self) -> usize {
        self.model.dim()
    }

    fn derivative(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64]) {
        self.model.derivative(&self.drive, k, t, y, dy);
    }

    fn error_weights(&self, k: usize, t: f64, w: &mut [f64]) {
        self.scales.weights(&self.drive, k, t, w);
    }

    fn stage_jump(&self, k: usize, t: f64, y: &mut [f64]) {
        driver::midpoint_stage_jump(self, k, t, y);
    }
}

impl Midpoint for SpanCycle<'_> {
    type Sample = SpanSample;

    fn end(&self, k: usize, t: f64) -> EndMotion {
        self.drive.end(k, t)
    }

    fn midspan(&self, y: &[f64], e: f64) -> f64 {
        self.model.midspan(y, e)
    }

    fn midspan_rate(&self, y: &[f64], ed: f64) -> f64 {
        self.model.midspan_rate(y, ed)
    }

    fn apply_end_velocity_jump(&self, y: &mut [f64], jump: f64) {
        self.model.apply_end_velocity_jump(y, jump);
    }

    fn sample(&self, k: usize, t: f64, y: &[f64], midspan: f64) -> SpanSample {
        self.drive.sample(&self.model, k, t, Some(y), midspan)
    }
}

/// One part of a span model's state: the positions at `range`, their
/// rates `half` further on.
#[derive(Debug, Clone)]
enum Block {
    /// The sine coordinates (and a guided end) of one span.
    Lateral(SpanKind, std::ops::Range<usize>),
    /// The longitudinal chain; `follows_vertical` when its frequencies
    /// scale with 1/l_v(t) (the vertical rope's chain alone, not the drum
    /// winder's, whose catenary part has a fixed length).
    Axial {
        range: std::ops::Range<usize>,
        follows_vertical: bool,
    },
}

/// The blocks of `model`'s state; `kind` is the span of a plain model.
fn blocks(model: &Model, kind: SpanKind) -> Vec<Block> {
    match model {
        Model::Plain(s) => vec![Block::Lateral(kind, 0..s.dofs())],
        Model::Coupled(c) => {
            let n = c.lateral.dofs();
            vec![
                Block::Lateral(SpanKind::Vertical, 0..n),
                Block::Axial {
                    range: n..model.dim() / 2,
                    follows_vertical: true,
                },
            ]
        }
        Model::Winder(w, _) => {
            let (nc, nv) = (w.catenary.dofs(), w.vertical.dofs());
            vec![
                Block::Lateral(SpanKind::Catenary, 0..nc),
                Block::Lateral(SpanKind::Vertical, nc..nc + nv),
                Block::Axial {
                    range: nc + nv..model.dim() / 2,
                    follows_vertical: false,
                },
            ]
        }
    }
}

/// The scales of the error norm of a span cycle (docs/model.md §9).
#[derive(Debug, Clone)]
pub(super) struct ErrorScales {
    /// The blocks of the state.
    blocks: Vec<Block>,
    /// Lowest f₁ over the cycle of the catenary and of the vertical rope
    /// (what the base tolerances of the rates use) [Hz].
    lowest_f1: [f64; 2],
    /// The longest vertical rope l_max [m] (what the base tolerances of the
    /// longitudinal rates use).
    longest: f64,
}

impl ErrorScales {
    pub(super) fn new(study: &Study, drive: &SpanDrive, model: &Model) -> Self {
        let stages = study.profile.stages();
        let blocks = blocks(model, drive.kind);
        let lowest_f1 = SpanKind::ALL.map(|kind| {
            let present = blocks.iter().any(|b| matches!(b, Block::Lateral(k, _) if *k == kind));
            if !present {
                return 1.0;
            }
            (0..stages.len())
                .flat_map(|k| [stages[k].start, stages[k].end].map(|t| drive.f1_of(kind, k, t)))
                .fold(f64::INFINITY, f64::min)
        });
        ErrorScales {
            blocks,
            lowest_f1,
            longest: study.longest_vertical_length(),
        }
    }

    /// Absolute tolerances in the energy norm: lateral coordinates to atol
    /// [m] and their rates to atol·iω₁ with ω₁ the span's lowest f₁ over the
    /// cycle; longitudinal coordinates to the strain scale of the wobble,
    /// rtol·(Σ|A|)²/l_max, and their rates at the longitudinal frequencies
    /// (2i + 1)πc_l/(2 l_max). [`ErrorScales::weights`] raises the rates'
    /// tolerances to the frequencies at each instant.
    pub(super) fn tolerances(&self, study: &Study, model: &Model, amp: f64) -> Tolerances {
        let atol_q = study.solver.atol.unwrap_or(study.solver.rtol * amp);
        let u_scale = study.solver.rtol * amp * amp / self.longest;
        let c_l = (study.axial_stiffness / study.ropes.rho).sqrt();
        let dim = model.dim();
        let half = dim / 2;
        let mut atol = vec![0.0; dim];
        for block in &self.blocks {
            match block {
                Block::Lateral(kind, r) => {
                    let w1 = 2.0 * PI * self.lowest_f1[kind.index()];
                    let modes = match (model, kind) {
                        (Model::Plain(s), _) => s.modes,
                        (Model::Coupled(c), _) => c.lateral.modes,
                        (Model::Winder(w, _), SpanKind::Catenary) => w.catenary.modes,
                        (Model::Winder(w, _), SpanKind::Vertical) => w.vertical.modes,
                    };
                    for (i, j) in r.clone().enumerate() {
                        atol[j] = atol_q;
                        atol[half + j] = atol_q * w1 * (i + 1).min(modes) as f64;
                    }
                }
                Block::Axial { range, .. } => {
                    for (i, j) in range.clone().enumerate() {
                        atol[j] = u_scale;
                        atol[half + j] = u_scale * (2 * i + 1) as f64 * PI * c_l / (2.0 * self.longest);
                    }
                }
            }
        }
        Tolerances {
            rtol: study.solver.rtol,
            atol,
        }
    }

    /// The factors of the rates' tolerances at (k, t), at least 1:
    /// f₁(t)/f₁,min for the lateral rates of each span (the guided end's
    /// rate with them), l_max/l_v(t) for the vertical rope's longitudinal
    /// chain, 1 for the drum winder's chain (it spans the catenary, of fixed
    /// length, and the vertical rope), so that the modes' rates are measured
    /// at their frequencies at t.
    pub(super) fn weights(&self, drive: &SpanDrive, k: usize, t: f64, w: &mut [f64]) {
        let half = w.len() / 2;
        for block in &self.blocks {
            let (factor, range) = match block {
                Block::Lateral(kind, r) => (drive.f1_of(*kind, k, t) / self.lowest_f1[kind.index()], r),
                Block::Axial {
                    range,
                    follows_vertical: true,
                } => (self.longest / drive.op_for(SpanKind::Vertical, k, t).length, range),
                Block::Axial { range, .. } => (1.0, range),
            };
            w[half + range.start..half + range.end].fill(factor.max(1.0));
        }
    }
}

/// The span's f₁ range [Hz] and sheave-end tension range [N] over the
/// cycle, at each stage's ends and middle.
pub(super) fn ranges_of(study: &Study, drive: &SpanDrive) -> ((f64, f64), (f64, f64)) {
    let mut f1_range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut tension_range = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, s) in study.profile.stages().iter().enumerate() {
        for t in [s.start, 0.5 * (s.start + s.end), s.end] {
            let f1 = drive.f1(k, t);
            f1_range = (f1_range.0.min(f1), f1_range.1.max(f1));
            let t0 = drive.op(k, t).t0;
            tension_range = (tension_range.0.min(t0), tension_range.1.max(t0));
        }
    }
    (f1_range, tension_range)
}

/// Run one hoisting cycle of `case` on `kind` from rest with `modes` sine
/// modes (None: the study's count for that span).
pub fn simulate_span(
    study: &Study,
    case: &Case,
    kind: SpanKind,
    modes: Option<usize>,
    record_history: bool,
) -> Result<SpanResult> {
    let drive = SpanDrive::new(study, case, kind);
    let (cat_modes, vert_modes) = match kind {
        SpanKind::Vertical => (study.modes, modes.unwrap_or(study.vertical.modes)),
        SpanKind::Catenary => (modes.unwrap_or(study.modes), study.vertical.modes),
    };
    let catenary = || Span::new(cat_modes, FarEnd::Clamped, study.damping_ratio);
    let vertical = || Span::new(vert_modes, study.vertical.conveyance_end, study.damping_ratio);
    let axial = study.vertical.longitudinal_modes;
    let span = match kind {
        _ if study.kind == HoistKind::DrumWinder && axial > 0 => {
            let part = match kind {
                SpanKind::Catenary => Part::Catenary,
                SpanKind::Vertical => Part::Vertical,
            };
            let j = study.sheave_inertia.unwrap_or(0.0);
            let sheave_mass = j / (study.sheave_radius * study.sheave_radius);
            Model::Winder(
                Winder::new(catenary(), vertical(), axial, study.axial_stiffness, sheave_mass),
                part,
            )
        }
        SpanKind::Vertical if axial > 0 => {
            Model::Coupled(CoupledVertical::new(vertical(), axial, study.axial_stiffness))
        }
        SpanKind::Vertical => Model::Plain(vertical()),
        SpanKind::Catenary => Model::Plain(catenary()),
    };
    let (f1_range, tension_range) = ranges_of(study, &drive);
    let amp = drive.excitation.total_amplitude().max(1e-6);
    let scales = ErrorScales::new(study, &drive, &span);
    let tol = scales.tolerances(study, &span, amp);
    let hmax = super::step_limit(drive.excitation.fastest_frequency_hz(&study.profile).max(f1_range.0));

    let cycle = SpanCycle {
        model: span,
        drive,
        scales,
    };
    let run = driver::track(&cycle, study, &tol, hmax, record_history)?;
    Ok(SpanResult {
        max_abs_midspan: run.max_abs_midspan,
        time_of_max: run.time_of_max,
        tension_range,
        f1_range,
        stats: run.stats,
        history: run.history,
    })
}
