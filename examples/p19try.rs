use hoist::model::excitation::Order;
use hoist::model::tension::Direction;
use hoist::solve::Case;
use hoist::solve::span_cycle::{SpanKind, simulate_span};
fn main() {
    let study = hoist::study::load(std::path::Path::new("studies/p19-winding-hoist.toml")).unwrap();
    let args: Vec<String> = std::env::args().collect();
    let kind = if args[1] == "v" {
        SpanKind::Vertical
    } else {
        SpanKind::Catenary
    };
    let dir = if args[2] == "lift" {
        Direction::Lifting
    } else {
        Direction::Lowering
    };
    let modes: usize = args[3].parse().unwrap();
    let mut s = study.in_direction(dir);
    if let Ok(r) = std::env::var("RTOL") {
        s.solver.rtol = r.parse().unwrap();
    }
    let orders: Vec<u32> = std::env::var("ORDERS")
        .map(|o| o.split(',').map(|x| x.parse().unwrap()).collect())
        .unwrap_or(vec![1, 2, 3]);
    for m in orders {
        let case = Case {
            payload: 0.0,
            orders: vec![Order { m, amplitude: 0.003 }],
        };
        let t = std::time::Instant::now();
        let r = simulate_span(&s, &case, kind, Some(modes), false).unwrap();
        println!(
            "order {m}: max {:.4} mm at {:.2} s, steps {}, {:.2} s wall, f1 {:?}",
            r.max_abs_midspan * 1e3,
            r.time_of_max,
            r.stats.steps,
            t.elapsed().as_secs_f64(),
            r.f1_range
        );
    }
}
