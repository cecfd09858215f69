//! The forcing columns of a worst-phase run and the case's orders sorted
//! for them (docs/model.md eq. (52)): shared by the friction-hoist
//! catenary's envelope and the transverse span's.

use crate::error::{Error, Result};
use crate::model::drive::Case;
use crate::model::excitation::{Excitation, Order};
use std::f64::consts::FRAC_PI_2;

/// The unit amplitude of each forcing column [m].
pub(super) const UNIT: f64 = 1e-3;

/// The largest order count the stack buffers take (validation allows 50).
pub(super) const MAX_ORDERS: usize = 64;

/// The forcing columns of `orders`: sin(m θ) and cos(m θ) at 1 mm each, in
/// that order, as `excitation` makes them.
pub(super) fn unit_columns(orders: &[Order], excitation: impl Fn(Vec<Order>) -> Excitation) -> Vec<Excitation> {
    orders
        .iter()
        .flat_map(|o| {
            [0.0, FRAC_PI_2].map(|phase| {
                excitation(vec![Order {
                    m: o.m,
                    amplitude: UNIT,
                    phase,
                }])
            })
        })
        .collect()
}

/// The case's orders with an amplitude (`given`) and in ascending order
/// (`orders`, `given[perm[i]]`: the recurrence of the forcing runs up the
/// orders), and the phase sets in that order.
pub(super) struct Sorted {
    /// The case's orders with an amplitude, as given.
    pub(super) given: Vec<Order>,
    /// `orders[i] = given[perm[i]]`.
    pub(super) perm: Vec<usize>,
    /// The orders ascending.
    pub(super) orders: Vec<Order>,
    /// The phase sets, in the ascending order.
    pub(super) sets: Vec<Vec<f64>>,
}

pub(super) fn sorted(case: &Case, sets: &[Vec<f64>]) -> Result<Sorted> {
    let given: Vec<Order> = case.orders.iter().copied().filter(|o| o.amplitude > 0.0).collect();
    // The columns run in ascending order (the recurrence of the forcing);
    // results come back in the order given.
    let mut perm: Vec<usize> = (0..given.len()).collect();
    perm.sort_by_key(|&i| given[i].m);
    let orders: Vec<Order> = perm.iter().map(|&i| given[i]).collect();
    let sets: Vec<Vec<f64>> = sets
        .iter()
        .map(|p| {
            if p.len() == given.len() {
                perm.iter().map(|&i| p[i]).collect()
            } else {
                p.clone()
            }
        })
        .collect();
    if sets.iter().any(|p| p.len() != orders.len()) {
        return Err(Error::Simulation {
            time_s: None,
            reason: "a phase set needs one phase per order".into(),
        });
    }
    if orders.is_empty() {
        return Err(Error::Simulation {
            time_s: None,
            reason: "the worst-phase envelope needs at least one order with an amplitude".into(),
        });
    }
    if orders.len() > MAX_ORDERS {
        return Err(Error::Simulation {
            time_s: None,
            reason: format!("at most {MAX_ORDERS} orders in the worst-phase envelope"),
        });
    }
    if orders.windows(2).any(|w| w[0].m == w[1].m) {
        return Err(Error::Simulation {
            time_s: None,
            reason: "the worst-phase envelope needs distinct orders".into(),
        });
    }
    Ok(Sorted {
        given,
        perm,
        orders,
        sets,
    })
}
