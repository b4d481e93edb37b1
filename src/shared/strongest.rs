//! How many of the strongest candidates a run with `max_corners` lists
//! for the gates, suppression and refinement (`shaders/strongest.wgsl`
//! with `candidates.wgsl`; twin `reference::strongest`).
//!
//! The list's last cut (`corner::keep_strongest`) keeps the `N` strongest
//! corners that its spacing and grid leave. The gates, suppression and
//! refinement cost in proportion to the candidates they walk, which on
//! texture are millions; the `N` the list keeps come from the strongest
//! few. Whether a candidate survives the gates does not depend on the
//! other candidates, and a survivor is suppressed only by one that beats
//! it, so the strongest corners come out alike whether the weaker
//! candidates are listed or not: a run lists those at or above a cut that
//! leaves at least [`wanted`] of them, and where the list's cut then
//! leaves fewer than `N` (the gates or the grid took more than their
//! share) it lists, gates, selects and refines them all (`gpu::detector`,
//! after the list's cut, where `keep_strongest` runs).

use crate::config::DetectorConfig;

/// Candidates kept above the cut per corner asked for and per pixel of the
/// disc the list's spacing clears around each corner. The cut counts
/// candidates, before the gates and suppression: around each corner listed,
/// every pixel of that disc may be a candidate (on texture most are), and
/// the spacing clears the disc of any other corner.
pub const PER_CORNER_PIXEL: u64 = 2;

/// The candidates at or above the cut a run with this configuration lists,
/// at least: `0` (no cut) without `max_corners`.
pub fn wanted(config: &DetectorConfig) -> u32 {
    let Some(n) = config.max_corners else {
        return 0;
    };
    let spacing = config.list_spacing().max(f64::from(config.nms_radius));
    let disc = (std::f64::consts::PI * (spacing + 0.5).powi(2)).ceil();
    let wanted = (n as u64)
        .saturating_mul(PER_CORNER_PIXEL)
        .saturating_mul(disc.min(u32::MAX as f64) as u64);
    wanted.clamp(1, u32::MAX as u64) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_cut_without_max_corners_and_more_where_the_spacing_is_wider() {
        let base = DetectorConfig::default();
        assert_eq!(wanted(&base), 0);
        let asked = DetectorConfig {
            max_corners: Some(300),
            ..base
        };
        // The default spacing is the suppression's radius, 3: a disc of
        // π 3.5² = 38.5 pixels, up to 39.
        assert_eq!(wanted(&asked), 300 * 2 * 39);
        let spaced = DetectorConfig {
            min_distance: Some(10.0),
            ..asked
        };
        // π 10.5² = 346.4, up to 347.
        assert_eq!(wanted(&spaced), 300 * 2 * 347);
        let huge = DetectorConfig {
            max_corners: Some(usize::MAX),
            ..asked
        };
        assert_eq!(wanted(&huge), u32::MAX);
    }
}
