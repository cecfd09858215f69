//! Golden-section search for the maximum of a function on a bracket: one
//! definition for the envelope's instant of maximum (docs/model.md §11) and
//! the uncertainty bands' peak load (§12b).

/// The maximum of `f` on [a, b], assumed unimodal there: the bracket
/// shrinks by the golden ratio per evaluation until it is narrower than
/// `width`; returns (x, f(x)) of the better interior point.
pub fn maximise(mut a: f64, mut b: f64, width: f64, mut f: impl FnMut(f64) -> f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > width {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    if fc > fd { (c, fc) } else { (d, fd) }
}

#[cfg(test)]
mod tests {
    #[test]
    fn finds_the_top_of_a_parabola() {
        let (x, v) = super::maximise(0.0, 4.0, 1e-9, |x| 3.0 - (x - 1.3) * (x - 1.3));
        // Near the top f is flat to within f64 resolution: x to about √ε.
        assert!((x - 1.3).abs() < 1e-7 && (v - 3.0).abs() < 1e-15, "{x} {v}");
    }
}
