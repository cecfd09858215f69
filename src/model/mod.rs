//! The physics: hoisting kinematics, rope tensions, sheave excitation and
//! the Galerkin models of the catenary, of a general rope span (vertical
//! rope, drum-winder catenary) and of the coupled vertical rope. Nothing
//! here prints, reads files or spawns threads.
//!
//! | symbol | code | unit | meaning |
//! |---|---|---|---|
//! | v_h, a_h, s | `v`, `a`, `s` | m/s, m/s², m | hoisting speed, its rate, travel |
//! | ρ, ρ_t | `rho`, `rho_tail` | kg/m | head / tail rope linear density |
//! | EA | `ea` | N | axial stiffness of a head rope |
//! | l, l_t | `lv`, `lt` | m | vertical / tail rope length |
//! | m(t) | `m_end` | kg | end mass per head rope, eq. (4) |
//! | T_c, c | `tc`, `c2` = c² | N, m²/s² | catenary tension, squared wave speed |
//! | L_c | `length` | m | catenary length |
//! | V, A_x | `v`, `ax` | m/s, m/s² | axial rope speed and acceleration in the catenary |
//! | e, R, A_m | `e`, `radius`, `amplitude` | m | sheave wobble, sheave radius, order amplitude |
//! | q_n | `q` | m | Galerkin coordinate of mode n |
//! | ζ | `damping_ratio` | – | modal damping ratio |
//! | l, l̇, l̈ | `length`, `length_rate`, `length_acc` | m, m/s, m/s² | span length and its rates (`span`) |
//! | ψ = x/l | `psi` | – | fixed-domain coordinate from the head sheave |
//! | T₀, T₁ | `t0`, `t1` | N | tension at the sheave and its slope in ψ |
//! | k, c | `guide_stiffness`, `guide_damping` | N/m, N·s/m | roller guides of the conveyance |
//! | θ | `catenary_angle` | rad | catenary slope to the horizontal (P19) |

pub mod catenary;
pub mod columns;
pub mod drive;
pub mod excitation;
pub(crate) mod green_strain;
pub mod headframe;
pub(crate) mod matvec;
pub mod modal;
pub mod motion;
pub mod motion_trace;
pub mod quadrature;
pub mod runout;
pub mod scurve;
pub(crate) mod sine_field;
pub mod smoothing;
pub mod span;
pub mod stage;
pub mod tension;
pub mod vertical;
pub mod winder;
