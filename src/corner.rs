//! What the detector returns.

use crate::config::DetectorConfig;
use crate::masks::CornerType;
use crate::shared::tie::beats;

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
    /// The angle between the two edges, through the bright side (the side
    /// the corner's type faces, see `reference::angle`): under 180° for a
    /// bright object's corner, over 180° for a dark object's.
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
            let mut corner = mean_of(&group);
            withhold_angle_against_type(&mut corner);
            corner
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

/// Whether an opening angle can be the corner of its type's wedge: under
/// 180° for one bright quadrant (types 1–4), over 180° for three (9–12),
/// any for two. The angle is measured through the side the type's bright
/// quadrants face, from the two edges the window's gradients split into;
/// where it still contradicts the type, the window held more than those
/// two edges (a junction, clutter), and the two kept are not this corner's
/// wedge, so no angle is given.
pub fn angle_fits_type(angle: CornerAngle, corner_type: CornerType) -> bool {
    match corner_type.quadrant_count() {
        1 => angle.opening_degrees < 180.0,
        3 => angle.opening_degrees > 180.0,
        _ => true,
    }
}

/// Drops `corner`'s angle where it contradicts the type
/// ([`angle_fits_type`]): the list step both backends share.
pub fn withhold_angle_against_type(corner: &mut Corner) {
    if corner
        .angle
        .is_some_and(|a| !angle_fits_type(a, corner.corner_type))
    {
        corner.angle = None;
    }
}

/// How long one image's list was before each of its last cuts, and what
/// ended it: the JSON's `"counts"`, Python's `Detector.detect_with_info`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct ListCounts {
    /// Corners that passed every test of the detector (the thresholds, the
    /// evidence floor, the gates, the suppression), refined and merged.
    /// Where the GPU backend looked only at the strongest candidates
    /// (`max_corners` on texture: [`crate::shared::strongest`]), of those,
    /// and `limit` is `"max_corners"`; `spaced` and `spread` alike.
    pub passed: usize,
    /// Of those, the ones the list's spacing (`min_distance`, else
    /// `nms_radius`) kept.
    pub spaced: usize,
    /// Of those, the ones the spread over `cell_size` cells kept (all of
    /// them without a grid).
    pub spread: usize,
    /// The ones listed: at most `max_corners` of those.
    pub listed: usize,
    /// What ended the list: `"max_corners"` where it cut the list, else
    /// `"passed"` (every corner that passed the detector's tests, spaced and
    /// spread, is listed: a longer list needs lower thresholds).
    pub limit: &'static str,
}

/// The last cut of every backend, on a list sorted strongest first: the
/// spacing of [`space_out`] at [`DetectorConfig::list_spacing`], then the
/// spread over the grid of [`DetectorConfig::cell_size`], then
/// [`DetectorConfig::max_corners`]. A corner's cell is the one holding its
/// pixel (pixel `i` spans `[i − ½, i + ½)`). Returns how many each cut kept.
pub(crate) fn keep_strongest(corners: &mut Vec<Corner>, config: &DetectorConfig) -> ListCounts {
    let passed = corners.len();
    space_out(corners, config.list_spacing());
    let spaced = corners.len();
    if let Some(size) = config.cell_size {
        let cell = |v: f32| ((f64::from(v) + 0.5) / f64::from(size)).floor() as i64;
        let mut kept = std::collections::HashMap::<(i64, i64), u32>::new();
        corners.retain(|c| {
            let n = kept.entry((cell(c.x), cell(c.y))).or_default();
            *n += 1;
            *n <= config.max_per_cell
        });
    }
    let spread = corners.len();
    if let Some(k) = config.max_corners {
        corners.truncate(k);
    }
    ListCounts {
        passed,
        spaced,
        spread,
        listed: corners.len(),
        limit: if corners.len() < spread {
            "max_corners"
        } else {
            "passed"
        },
    }
}

/// Drops every corner of a list sorted strongest first that a stronger
/// corner still listed ([`beats`]) lies within `radius` of, at the refined
/// positions. Suppression keeps each pixel that no stronger one within the
/// radius beats, but refinement moves them: at a junction the several
/// maxima of the evidence's ridges, a little over the radius apart, move to
/// the one apex and would all be listed (issue 9: `junctions` AP at σ = 0
/// 0.985 → 0.999). A corner is judged only by corners that beat it, which
/// come before it in the list, so the result does not depend on how ties
/// are ordered.
fn space_out(corners: &mut Vec<Corner>, radius: f64) {
    use std::collections::HashMap;
    if radius <= 0.0 || radius.is_nan() {
        return;
    }
    let r = radius;
    let cell = |c: &Corner| {
        (
            (f64::from(c.x) / r).floor() as i64,
            (f64::from(c.y) / r).floor() as i64,
        )
    };
    let mut listed: HashMap<(i64, i64), Vec<Corner>> = HashMap::new();
    corners.retain(|c| {
        let (cx, cy) = cell(c);
        let crowded = (-1..=1).any(|dy| {
            (-1..=1).any(|dx| {
                listed.get(&(cx + dx, cy + dy)).is_some_and(|near| {
                    near.iter().any(|k| {
                        let d2 = (f64::from(k.x) - f64::from(c.x)).powi(2)
                            + (f64::from(k.y) - f64::from(c.y)).powi(2);
                        d2 <= r * r && beats(f64::from(k.response), f64::from(c.response))
                    })
                })
            })
        });
        if !crowded {
            listed.entry((cx, cy)).or_default().push(*c);
        }
        !crowded
    });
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

#[cfg(test)]
mod tests {
    use super::*;

    fn corner(x: f32, y: f32, response: f32) -> Corner {
        Corner {
            x,
            y,
            response,
            corner_type: CornerType::QuadrantI,
            angle: None,
        }
    }

    fn spaced(list: &[Corner]) -> Vec<(f32, f32)> {
        let mut list = list.to_vec();
        space_out(&mut list, 3.0);
        list.iter().map(|c| (c.x, c.y)).collect()
    }

    /// `min_distance` spaces the list where set, at any distance, and the
    /// suppression radius is then not the spacing; unset, `nms_radius` is.
    #[test]
    fn the_list_is_spaced_at_min_distance_where_set() {
        // A row 6 px apart, weaker to the right.
        let row: Vec<Corner> = (0..6)
            .map(|i| corner(6.0 * i as f32, 0.0, 10.0 - i as f32))
            .collect();
        let xs = |config: &DetectorConfig| {
            let mut list = row.clone();
            keep_strongest(&mut list, config);
            list.iter().map(|c| c.x).collect::<Vec<_>>()
        };
        let nms = DetectorConfig {
            nms_radius: 3,
            ..DetectorConfig::default()
        };
        assert_eq!(xs(&nms), [0.0, 6.0, 12.0, 18.0, 24.0, 30.0]);
        // 10 px: each corner 6 px from a listed one goes, the next one,
        // 6 px from a dropped one and 12 from a listed one, stays.
        let ten = DetectorConfig {
            min_distance: Some(10.0),
            ..nms
        };
        assert_eq!(xs(&ten), [0.0, 12.0, 24.0]);
        // Fractional, and exactly the distance counts as within.
        let six = DetectorConfig {
            min_distance: Some(6.0),
            ..nms
        };
        assert_eq!(xs(&six), [0.0, 12.0, 24.0]);
        let under = DetectorConfig {
            min_distance: Some(5.9),
            ..nms
        };
        assert_eq!(xs(&under), [0.0, 6.0, 12.0, 18.0, 24.0, 30.0]);
        let off = DetectorConfig {
            min_distance: Some(0.0),
            nms_radius: 16,
            ..nms
        };
        assert_eq!(xs(&off).len(), 6);
    }

    #[test]
    fn spacing_drops_what_a_stronger_listed_corner_crowds() {
        let list = [
            corner(0.0, 0.0, 10.0),
            corner(10.0, 10.0, 9.0),
            // Ties the one before within the tolerance, 2 px from it: both
            // stay.
            corner(12.0, 10.0, 9.0 * (1.0 - 5e-5)),
            // 2.9 px from the strongest, across a cell boundary.
            corner(2.05, -2.05, 8.0),
            // 2.9 px from the one just dropped, 4.1 from the strongest: a
            // dropped corner crowds nothing.
            corner(4.1, 0.0, 7.0),
            // Exactly the radius from the strongest: within it.
            corner(0.0, 3.0, 6.0),
        ];
        assert_eq!(
            spaced(&list),
            vec![(0.0, 0.0), (10.0, 10.0), (12.0, 10.0), (4.1, 0.0)]
        );
        // The order of tied corners decides nothing.
        let mut swapped = list;
        swapped.swap(1, 2);
        let mut got = spaced(&swapped);
        got.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(
            got,
            vec![(0.0, 0.0), (4.1, 0.0), (10.0, 10.0), (12.0, 10.0)]
        );
    }
}
