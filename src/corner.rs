//! What the detector returns.

use crate::config::DetectorConfig;
use crate::masks::CornerType;

/// A detected corner. Coordinates are pixel centres: `x` is the column, `y`
/// the row (rows grow downward), both from 0 at the top-left pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    pub x: f32,
    pub y: f32,
    /// The score at the corner: the cornerness `C = max_T R_T`, in response
    /// units, or with `evidence_weight` > 0 the score `S` of
    /// [`crate::reference::evidence`].
    pub response: f32,
    pub corner_type: CornerType,
    /// The corner's opening angle and bisector, where the refinement window
    /// holds two distinct edges (`None` otherwise, or with refinement off).
    pub angle: Option<CornerAngle>,
}

/// A corner's shape, from the gradients of its two edges. Degrees,
/// counter-clockwise from +x with y up (as the masks).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerAngle {
    /// The angle between the two edges, through the bright side: under 180°
    /// for a bright object's corner, over 180° for a dark object's.
    pub opening_degrees: f32,
    /// The direction from the apex into the bright side, halfway between
    /// the edges, in [0, 360).
    pub bisector_degrees: f32,
}

/// Corners of one type closer than this (pixels) are one corner, found by
/// several pixels. Suppression keeps pixels whose responses tie (any rule
/// that picked one would depend on the scan's direction), and the tied
/// pixels of one corner refine to one point: at an X-junction four of them
/// do, two of each type.
pub(crate) const COINCIDENT_PX: f32 = 0.01;

/// The list every backend returns: coincident corners of one type merged
/// into one, then strongest first, top to bottom, left to right (and by
/// type and angle where all of those are equal), so equal inputs give equal
/// lists whatever order the corners were found in.
pub(crate) fn merge_and_sort(corners: &mut Vec<Corner>) {
    let groups = coincident_groups(corners);
    let mut merged: Vec<Corner> = groups
        .into_iter()
        .map(|mut group| {
            // In one order whatever order the corners came in, so the sums
            // in `mean_of` round alike.
            group.sort_by(in_total_order);
            mean_of(&group)
        })
        .collect();
    merged.sort_by(|a, b| {
        b.response
            .total_cmp(&a.response)
            .then(a.y.total_cmp(&b.y))
            .then(a.x.total_cmp(&b.x))
            .then(a.corner_type.cmp(&b.corner_type))
            .then(angle_key(a).0.total_cmp(&angle_key(b).0))
            .then(angle_key(a).1.total_cmp(&angle_key(b).1))
    });
    *corners = merged;
}

/// The last cut of every backend, on a list sorted strongest first: the
/// spread over the grid of [`DetectorConfig::cell_size`], then
/// [`DetectorConfig::max_corners`]. A corner's cell is the one holding its
/// pixel (pixel `i` spans `[i − ½, i + ½)`).
pub(crate) fn keep_strongest(corners: &mut Vec<Corner>, config: &DetectorConfig) {
    if let Some(size) = config.cell_size {
        let cell = |v: f32| ((f64::from(v) + 0.5) / f64::from(size)).floor() as i64;
        let mut kept = std::collections::HashMap::<(i64, i64), u32>::new();
        corners.retain(|c| {
            let n = kept.entry((cell(c.x), cell(c.y))).or_default();
            *n += 1;
            *n <= config.max_per_cell
        });
    }
    if let Some(k) = config.max_corners {
        corners.truncate(k);
    }
}

/// The corners in groups of one type whose members lie within
/// `COINCIDENT_PX` of another member (connected components, so no member's
/// place in the list decides a group), found through a grid of cells that
/// wide.
fn coincident_groups(corners: &[Corner]) -> Vec<Vec<Corner>> {
    use std::collections::HashMap;
    let cell = |c: &Corner| {
        (
            c.corner_type,
            (c.x / COINCIDENT_PX).floor() as i64,
            (c.y / COINCIDENT_PX).floor() as i64,
        )
    };
    let mut cells: HashMap<_, Vec<usize>> = HashMap::new();
    for (i, c) in corners.iter().enumerate() {
        cells.entry(cell(c)).or_default().push(i);
    }
    let mut parent: Vec<usize> = (0..corners.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for (i, c) in corners.iter().enumerate() {
        let (t, cx, cy) = cell(c);
        for (dx, dy) in (-1..=1).flat_map(|dx| (-1..=1).map(move |dy| (dx, dy))) {
            for &j in cells.get(&(t, cx + dx, cy + dy)).into_iter().flatten() {
                let d = corners[j];
                if j > i && (d.x - c.x).abs() <= COINCIDENT_PX && (d.y - c.y).abs() <= COINCIDENT_PX
                {
                    let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                    parent[a.max(b)] = a.min(b);
                }
            }
        }
    }
    let mut groups: HashMap<usize, Vec<Corner>> = HashMap::new();
    for (i, c) in corners.iter().enumerate() {
        groups.entry(root(&mut parent, i)).or_default().push(*c);
    }
    groups.into_values().collect()
}

fn in_total_order(a: &Corner, b: &Corner) -> std::cmp::Ordering {
    a.x.total_cmp(&b.x)
        .then(a.y.total_cmp(&b.y))
        .then(a.response.total_cmp(&b.response))
        .then(a.corner_type.cmp(&b.corner_type))
        .then(angle_key(a).0.total_cmp(&angle_key(b).0))
        .then(angle_key(a).1.total_cmp(&angle_key(b).1))
}

fn angle_key(c: &Corner) -> (f32, f32) {
    c.angle
        .map_or((-1.0, -1.0), |a| (a.opening_degrees, a.bisector_degrees))
}

/// One corner for a group of coincident ones: the mean position, the
/// largest response, the mean angle (a mean of the set, so no member's
/// place in a scan decides).
fn mean_of(group: &[Corner]) -> Corner {
    if group.len() == 1 {
        return group[0];
    }
    let n = group.len() as f64;
    let mean = |f: &dyn Fn(&Corner) -> f64| group.iter().map(f).sum::<f64>() / n;
    let angles: Vec<CornerAngle> = group.iter().filter_map(|c| c.angle).collect();
    let angle = (angles.len() == group.len()).then(|| {
        let (x, y) = angles.iter().fold((0.0, 0.0), |(x, y), a| {
            let b = (a.bisector_degrees as f64).to_radians();
            (x + b.cos(), y + b.sin())
        });
        let opening = angles.iter().map(|a| a.opening_degrees as f64).sum::<f64>() / n;
        CornerAngle {
            opening_degrees: opening as f32,
            bisector_degrees: y.atan2(x).to_degrees().rem_euclid(360.0) as f32,
        }
    });
    Corner {
        x: mean(&|c| c.x as f64) as f32,
        y: mean(&|c| c.y as f64) as f32,
        response: group.iter().map(|c| c.response).fold(f32::MIN, f32::max),
        corner_type: group[0].corner_type,
        angle,
    }
}
