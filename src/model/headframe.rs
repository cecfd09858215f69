//! Drum-winder head-sheave geometry (docs/model.md eqs. (58)–(59)).
//!
//! The catenary is taken on the line from the drum axis to the head-sheave
//! axis: with the sheave at height H [m] above the drum axis and at the
//! horizontal distance D [m] from it, l_c = √(H² + D²) and θ = atan(H/D)
//! (eq. (58)). The tangent points on the drum and the sheave shorten the
//! free rope by less than the two radii; the study's catenary length and
//! slope are read the same way. The fleet angle of a rope wound across a
//! drum face of width W [m], with the sheave on the drum's centre line, is
//! α = atan(W / (2 l_c)) (eq. (59)).

/// (l_c [m], θ [rad]) of a head sheave at height `height` [m] and
/// horizontal distance `distance` [m] from the drum axis (eq. (58)).
pub fn catenary_of(height: f64, distance: f64) -> (f64, f64) {
    (height.hypot(distance), height.atan2(distance))
}

/// (H [m], D [m]) of the head sheave for a catenary of length `length` [m]
/// at slope `angle` [rad] (eq. (58) inverted).
pub fn position_of(length: f64, angle: f64) -> (f64, f64) {
    (length * angle.sin(), length * angle.cos())
}

/// Fleet angle α [rad] of a rope wound across `width` [m] of drum face
/// with a catenary of `length` [m] (eq. (59)).
pub fn fleet_angle(width: f64, length: f64) -> f64 {
    (0.5 * width / length).atan()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_p19_catenary_is_a_sheave_56_57_m_up_and_across() {
        // 80 m at 45°: H = D = 80/√2 = 56.5685 m.
        let (h, d) = position_of(80.0, std::f64::consts::FRAC_PI_4);
        assert!((h - 56.568_542).abs() < 1e-6 && (d - 56.568_542).abs() < 1e-6);
        let (l, th) = catenary_of(h, d);
        assert!((l - 80.0).abs() < 1e-12 && (th.to_degrees() - 45.0).abs() < 1e-12);
        // A 3-4-5 triangle.
        let (l, th) = catenary_of(30.0, 40.0);
        assert!((l - 50.0).abs() < 1e-12 && (th - (0.75f64).atan()).abs() < 1e-15);
    }

    #[test]
    fn fleet_angle_of_a_two_metre_drum_face() {
        // W = 2 m, l_c = 80 m: atan(1/80) = 0.7162°; 1.5° needs l_c ≥ 1/tan 1.5° = 38.19 m.
        assert!((fleet_angle(2.0, 80.0).to_degrees() - 0.716_159).abs() < 1e-6);
        assert!((fleet_angle(2.0, 1.0 / 1.5f64.to_radians().tan()).to_degrees() - 1.5).abs() < 1e-12);
    }
}
