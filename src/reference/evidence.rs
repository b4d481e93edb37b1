//! f64 twin of `shaders/evidence.wgsl`: corner evidence for the score
//! (issue 9): the smaller eigenvalue `λ₂` of the structure tensor of the
//! Canny gradient ([`super::structure_tensor`]), `M = Σ w(d) g gᵀ` under a
//! Gaussian window `w` of σ
//! [`evidence_sigma`](crate::DetectorConfig::evidence_sigma) (truncated at
//! `ceil(2.5 σ)`, clamped borders), and the score
//! `S = C₊^(1−w) · √λ₂^w` with `w` =
//! [`evidence_weight`](crate::DetectorConfig::evidence_weight).
//!
//! `√λ₂` is in grey levels per pixel, like the gradient: it is large only
//! where the window holds two gradient directions of strong contrast (a
//! corner, a junction), small on a straight edge (`λ₂ ≈ 0`) and in flat or
//! noisy regions. Unlike the twelve axis-aligned masks it does not depend
//! on the corner's orientation (the window is round), which is what a
//! ranking needs under rotation; the cornerness keeps its say through the
//! factor `C₊^(1−w)`. Both factors are scaled by a contrast factor `k`
//! when the image is, so `S` scales by `k` and the ranking does not change.

use crate::plane::Plane;

use super::structure_tensor::structure_tensor;

/// The eigenvalues `(λ₁, λ₂)`, `λ₁ ≥ λ₂ ≥ 0`, of the symmetric 2×2 matrix
/// `(xx, xy, yy)`.
pub fn eigenvalues(m: [f64; 3]) -> (f64, f64) {
    let half_trace = 0.5 * (m[0] + m[2]);
    let spread = (0.25 * (m[0] - m[2]).powi(2) + m[1] * m[1]).sqrt();
    (half_trace + spread, (half_trace - spread).max(0.0))
}

/// The smaller eigenvalue of the symmetric 2×2 matrix `(xx, xy, yy)`, ≥ 0.
pub fn smaller_eigenvalue(m: [f64; 3]) -> f64 {
    eigenvalues(m).1
}

/// What the score needs besides the cornerness and the eigenvalues.
#[derive(Clone, Copy, Debug)]
pub struct ScoreRule {
    /// `w`.
    pub weight: f64,
    /// `√λ₂` must exceed it (grey levels per pixel).
    pub floor: f64,
    /// `√(λ₂/λ₁)` must reach it.
    pub min_ratio: f64,
}

/// The score of one pixel from its cornerness and the tensor's eigenvalues
/// `λ₁ ≥ λ₂`: 0 where `C ≤ 0`, `√λ₂ ≤ floor` or `λ₂ < R² λ₁`.
pub fn pixel_score(response: f64, (large, small): (f64, f64), rule: &ScoreRule) -> f64 {
    let evidence = small.sqrt();
    let both_directions = small >= rule.min_ratio * rule.min_ratio * large;
    if response > 0.0 && evidence > 0.0 && evidence > rule.floor && both_directions {
        response.powf(1.0 - rule.weight) * evidence.powf(rule.weight)
    } else {
        0.0
    }
}

/// Twin of `shaders/evidence.wgsl`: the score `S = C₊^(1−w) · √λ₂^w` at
/// every pixel, in place of the cornerness; 0 where `C ≤ 0`, `√λ₂ ≤ floor`
/// or `√(λ₂/λ₁) < R`.
pub fn evidence(
    cornerness: &Plane<f64>,
    gradient: &Plane<[f64; 2]>,
    sigma: f64,
    rule: &ScoreRule,
) -> Plane<f64> {
    let tensor = structure_tensor(gradient, sigma);
    let mut out = cornerness.clone();
    for (c, r) in cornerness.coordinates().collect::<Vec<_>>() {
        let score = pixel_score(cornerness.get(c, r), eigenvalues(tensor.get(c, r)), rule);
        out.set(c, r, score);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A gradient image of a bright quadrant `x ≥ 0, y ≥ 0` (a right-angle
    /// corner at the origin), drawn at `(c0, r0)` in a 41×41 plane, with
    /// the gradients of a one-pixel-wide step.
    fn corner_gradient(c0: i64, r0: i64) -> Plane<[f64; 2]> {
        let mut g = Plane::new(41, 41, vec![[0.0, 0.0]; 41 * 41]);
        for (c, r) in g.coordinates().collect::<Vec<_>>() {
            let (x, y) = (c - c0, r - r0);
            let mut v = [0.0, 0.0];
            if x == 0 && y >= 0 {
                v[0] = 10.0;
            }
            if y == 0 && x >= 0 {
                v[1] = 10.0;
            }
            g.set(c, r, v);
        }
        g
    }

    #[test]
    fn a_straight_edge_has_no_evidence_and_a_corner_has() {
        let g = corner_gradient(20, 20);
        let t = structure_tensor(&g, 1.5);
        // Far along one edge only one direction: λ₂ vanishes.
        assert!(smaller_eigenvalue(t.get(20, 35)) < 1e-9);
        // At the apex both directions weigh alike.
        let at_apex = smaller_eigenvalue(t.get(20, 20));
        assert!(at_apex > 1.0, "λ₂ at the apex {at_apex}");
        // And the apex is the tensor's strongest point.
        let best = t
            .coordinates()
            .max_by(|&a, &b| {
                smaller_eigenvalue(t.get(a.0, a.1)).total_cmp(&smaller_eigenvalue(t.get(b.0, b.1)))
            })
            .unwrap();
        assert!(
            (best.0 - 20).abs() <= 1 && (best.1 - 20).abs() <= 1,
            "peak at {best:?}"
        );
    }

    #[test]
    fn the_score_scales_with_contrast_and_weight_zero_is_the_cornerness() {
        let g = corner_gradient(20, 20);
        let cornerness = Plane::new(41, 41, (0..41 * 41).map(|i| (i % 7) as f64).collect());
        let rule = |weight| ScoreRule {
            weight,
            floor: 0.0,
            min_ratio: 0.0,
        };
        let plain = evidence(&cornerness, &g, 1.5, &rule(0.0));
        for (c, r) in cornerness.coordinates() {
            let (want, got) = (cornerness.get(c, r), plain.get(c, r));
            let small = smaller_eigenvalue(structure_tensor(&g, 1.5).get(c, r));
            if small > 0.0 {
                assert_eq!(got, want);
            }
        }
        let doubled_g = g.map(|v| [2.0 * v[0], 2.0 * v[1]]);
        let doubled_c = cornerness.map(|v| 2.0 * v);
        let (a, b) = (
            evidence(&cornerness, &g, 1.5, &rule(0.7)),
            evidence(&doubled_c, &doubled_g, 1.5, &rule(0.7)),
        );
        for (c, r) in a.coordinates() {
            assert!((b.get(c, r) - 2.0 * a.get(c, r)).abs() <= 1e-9 * (1.0 + b.get(c, r)));
        }
    }
}
