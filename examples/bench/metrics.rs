//! The one scoring implementation: every detector (optcorner and the peers of
//! `bench/peers.py`) is scored here from its detections.
//!
//! - A detection matches the nearest still unmatched true corner within
//!   `TOLERANCE` px (Euclidean), detections taken greedily in response order,
//!   so one detection per true corner and every prefix of the ranked list is
//!   matched as a shorter list would be.
//! - Detections closer than `BORDER_EXCLUSION` px to the image border are
//!   dropped for every detector alike (no true corner is within 10 px).
//! - The ranked lists of all images in a group are pooled and sorted by
//!   response: precision–recall curve, average precision (area under the
//!   precision envelope, all points), best F1 over the ranked list.
//! - "Default" lists (each detector's usual parameters) give P, R, F1.

use serde::Serialize;

pub const TOLERANCE: f64 = 2.0;
pub const BORDER_EXCLUSION: f64 = 4.0;
pub const BUCKETS: [&str; 5] = ["30–60", "60–90", "90–120", "120–150", "reflex"];

#[derive(Clone, Copy, Debug)]
pub struct Detection {
    pub x: f64,
    pub y: f64,
    pub score: f64,
}

pub fn bucket(angle: f64) -> usize {
    if angle > 180.0 {
        4
    } else if angle < 60.0 {
        0
    } else if angle < 90.0 {
        1
    } else if angle < 120.0 {
        2
    } else {
        3
    }
}

/// Greedy matching in the given order (strongest first). For each detection:
/// the index of the true corner it matched and the distance, or None.
pub fn match_detections(
    truth: &[(f64, f64)],
    dets: &[Detection],
    tolerance: f64,
) -> Vec<Option<(usize, f64)>> {
    let mut taken = vec![false; truth.len()];
    dets.iter()
        .map(|d| {
            let mut best: Option<(usize, f64)> = None;
            for (i, &(tx, ty)) in truth.iter().enumerate() {
                if taken[i] {
                    continue;
                }
                let dist = (d.x - tx).hypot(d.y - ty);
                if dist <= tolerance && best.is_none_or(|(_, b)| dist < b) {
                    best = Some((i, dist));
                }
            }
            if let Some((i, _)) = best {
                taken[i] = true;
            }
            best
        })
        .collect()
}

/// Drops detections too close to the border, keeps the order.
pub fn inside(dets: &[Detection], width: u32, height: u32) -> Vec<Detection> {
    let m = BORDER_EXCLUSION;
    dets.iter()
        .copied()
        .filter(|d| {
            d.x >= m && d.y >= m && d.x <= width as f64 - 1.0 - m && d.y <= height as f64 - 1.0 - m
        })
        .collect()
}

/// The matches of a group of images.
#[derive(Default)]
pub struct Accumulator {
    /// Match tolerance, pixels (0 means `TOLERANCE`).
    pub tolerance: f64,
    pub n_truth: usize,
    pub n_truth_bucket: [usize; 5],
    pub n_images: usize,
    /// Ranked lists: (score, Some((bucket, error)) if a true positive).
    ranked: Vec<(f64, Option<(usize, f64)>)>,
    default_tp: usize,
    default_fp: usize,
    default_err: f64,
    default_bucket_tp: [usize; 5],
}

impl Accumulator {
    pub fn with_tolerance(tolerance: f64) -> Accumulator {
        Accumulator {
            tolerance,
            ..Accumulator::default()
        }
    }

    /// Adds one image: its true corners (x, y, angle) and both lists.
    pub fn add(
        &mut self,
        truth: &[(f64, f64, f64)],
        ranked: &[Detection],
        default: &[Detection],
        width: u32,
        height: u32,
    ) {
        self.n_images += 1;
        self.n_truth += truth.len();
        for t in truth {
            self.n_truth_bucket[bucket(t.2)] += 1;
        }
        let pts: Vec<(f64, f64)> = truth.iter().map(|t| (t.0, t.1)).collect();
        let tolerance = if self.tolerance > 0.0 {
            self.tolerance
        } else {
            TOLERANCE
        };
        let mut ranked = inside(ranked, width, height);
        ranked.sort_by(|a, b| b.score.total_cmp(&a.score));
        for (d, m) in ranked
            .iter()
            .zip(match_detections(&pts, &ranked, tolerance))
        {
            self.ranked
                .push((d.score, m.map(|(i, e)| (bucket(truth[i].2), e))));
        }
        let mut default = inside(default, width, height);
        default.sort_by(|a, b| b.score.total_cmp(&a.score));
        for m in match_detections(&pts, &default, tolerance) {
            match m {
                Some((i, e)) => {
                    self.default_tp += 1;
                    self.default_err += e;
                    self.default_bucket_tp[bucket(truth[i].2)] += 1;
                }
                None => self.default_fp += 1,
            }
        }
    }

    pub fn finish(mut self) -> Scores {
        self.ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
        let n = self.n_truth.max(1) as f64;
        let mut tp = 0usize;
        let mut curve = Vec::with_capacity(self.ranked.len());
        let (mut best_f1, mut best_k) = (0.0, 0usize);
        for (k, (_, m)) in self.ranked.iter().enumerate() {
            if m.is_some() {
                tp += 1;
            }
            let p = tp as f64 / (k + 1) as f64;
            let r = tp as f64 / n;
            curve.push((r, p));
            let f1 = 2.0 * tp as f64 / ((k + 1) as f64 + n);
            if f1 > best_f1 {
                best_f1 = f1;
                best_k = k + 1;
            }
        }
        // Average precision: area under the precision envelope.
        let mut envelope: Vec<f64> = curve.iter().map(|c| c.1).collect();
        for i in (0..envelope.len().saturating_sub(1)).rev() {
            envelope[i] = envelope[i].max(envelope[i + 1]);
        }
        let mut ap = 0.0;
        let mut prev_r = 0.0;
        for (i, c) in curve.iter().enumerate() {
            ap += (c.0 - prev_r) * envelope[i];
            prev_r = c.0;
        }
        let at_best = &self.ranked[..best_k];
        let best_tp = at_best.iter().filter(|m| m.1.is_some()).count();
        let mut best_bucket_tp = [0usize; 5];
        let mut best_err = 0.0;
        for (_, m) in at_best {
            if let Some((b, e)) = m {
                best_bucket_tp[*b] += 1;
                best_err += e;
            }
        }
        let ratio = |a: usize, b: usize| {
            if b == 0 {
                f64::NAN
            } else {
                a as f64 / b as f64
            }
        };
        let bucket_recall = |tp: &[usize; 5]| -> [f64; 5] {
            std::array::from_fn(|i| ratio(tp[i], self.n_truth_bucket[i]))
        };
        let dp = ratio(self.default_tp, self.default_tp + self.default_fp);
        let dr = ratio(self.default_tp, self.n_truth);
        // Curve for plots: at most ~300 points, always the last.
        let step = (curve.len() / 300).max(1);
        let mut pr_curve: Vec<[f64; 2]> = curve
            .iter()
            .step_by(step)
            .map(|&(r, p)| [round4(r), round4(p)])
            .collect();
        if let Some(&(r, p)) = curve.last() {
            pr_curve.push([round4(r), round4(p)]);
        }
        Scores {
            n_images: self.n_images,
            n_truth: self.n_truth,
            n_truth_bucket: self.n_truth_bucket,
            n_ranked: self.ranked.len(),
            ap,
            best_f1,
            best_precision: ratio(best_tp, best_k),
            best_recall: ratio(best_tp, self.n_truth),
            best_error: if best_tp == 0 {
                f64::NAN
            } else {
                best_err / best_tp as f64
            },
            best_bucket_recall: bucket_recall(&best_bucket_tp),
            default_count: self.default_tp + self.default_fp,
            default_precision: dp,
            default_recall: dr,
            default_f1: if self.default_tp == 0 {
                0.0
            } else {
                2.0 * dp * dr / (dp + dr)
            },
            default_error: if self.default_tp == 0 {
                f64::NAN
            } else {
                self.default_err / self.default_tp as f64
            },
            default_bucket_recall: bucket_recall(&self.default_bucket_tp),
            pr_curve,
        }
    }
}

fn round4(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

#[derive(Clone, Debug, Serialize)]
pub struct Scores {
    pub n_images: usize,
    pub n_truth: usize,
    pub n_truth_bucket: [usize; 5],
    pub n_ranked: usize,
    pub ap: f64,
    pub best_f1: f64,
    pub best_precision: f64,
    pub best_recall: f64,
    /// Mean distance of the matches at the best-F1 cut, pixels.
    pub best_error: f64,
    pub best_bucket_recall: [f64; 5],
    pub default_count: usize,
    pub default_precision: f64,
    pub default_recall: f64,
    pub default_f1: f64,
    /// Mean distance of the matches of the default list, pixels.
    pub default_error: f64,
    pub default_bucket_recall: [f64; 5],
    /// (recall, precision) along the pooled ranked list.
    pub pr_curve: Vec<[f64; 2]>,
}
