//! Every GPU stage against its f64 twin, fed the GPU's own inputs so that
//! each stage is judged alone. All intermediate buffers are poisoned with NaN
//! (0xFFFFFFFF) before the run, so an element a shader failed to write fails.

mod common;

use optcorner::gpu::{Geometry, GpuDetector, GpuStages, Stage};
use optcorner::plane::Plane;
use optcorner::reference::{
    self, candidates, canny_nms, edge_thresholds, evidence, gate, gradient_histogram, hysteresis,
    reduce_max, refine, select, sobel, strongest, structure_tensor, submask,
};
use optcorner::submask::{CombineTable, SubMaskProfiles};
use optcorner::{AsGrayInput, DetectorConfig, EdgeThresholds, GrayInput, Roi};

/// f32 arithmetic against f64: errors relative to the plane's magnitude.
const RELATIVE_TOLERANCE: f64 = 2e-6;

fn f64_plane<const N: usize>(p: &Plane<[f32; N]>) -> Plane<[f64; N]> {
    p.map(|v| v.map(|x| x as f64))
}

fn assert_close<const N: usize>(
    name: &str,
    gpu: &Plane<[f32; N]>,
    cpu: &Plane<[f64; N]>,
    size: (u32, u32),
) {
    assert_close_scaled(name, gpu, cpu, size, 0.0);
}

/// `magnitude`: the size of the terms summed into each value, when they can
/// cancel (0: judge by the values themselves).
fn assert_close_scaled<const N: usize>(
    name: &str,
    gpu: &Plane<[f32; N]>,
    cpu: &Plane<[f64; N]>,
    size: (u32, u32),
    magnitude: f64,
) {
    assert_eq!(
        (gpu.origin_column, gpu.origin_row),
        (cpu.origin_column, cpu.origin_row)
    );
    for k in 0..N {
        let scale = common::max_abs(cpu.data.iter().map(|v| v[k]))
            .max(magnitude)
            .max(1.0);
        let error = common::max_error(
            gpu.data.iter().map(|v| v[k] as f64),
            cpu.data.iter().map(|v| v[k]),
        );
        assert!(
            error <= RELATIVE_TOLERANCE * scale,
            "{name} channel {k} at {size:?}: error {error} > {RELATIVE_TOLERANCE} × {scale}"
        );
    }
}

fn scalar<T: Copy>(p: &Plane<T>) -> Plane<[T; 1]> {
    p.map(|v| [v])
}

fn check_stages(detector: &GpuDetector, input: &GrayInput, size: (u32, u32)) -> GpuStages {
    check_stages_within(detector, input, None, size)
}

/// `check_stages` within a region of interest, when given: the maximum over
/// its allowed pixels, no survivor where it is 0, no corner refined onto a
/// pixel where it is 0.
fn check_stages_within(
    detector: &GpuDetector,
    input: &GrayInput,
    roi: Option<&Roi>,
    size: (u32, u32),
) -> GpuStages {
    let config = *detector.config();
    let gpu = match roi {
        Some(r) => detector.run_stages_masked(input, r),
        None => detector.run_stages(input),
    }
    .expect("GPU run");

    // Every stage this configuration runs is checked below, in order.
    let mut checked = Vec::new();
    // Decode: exact for u8 (integers), within rounding for the scaled types.
    let decoded = reference::decode::decode(input);
    assert_close("decode", &scalar(&gpu.image), &scalar(&decoded), size);
    checked.push(Stage::Decode);

    // The sub-mask stage (§6–7), both passes and the combination, against
    // its twin's steps (`reference::submask::submask` is these three): the
    // cornerness closely; the type wherever the best two responses are
    // further apart than f32 rounding.
    let image = gpu.image.map(|v| v as f64);
    let profiles = SubMaskProfiles::new(config.half_size, config.z);
    let table = CombineTable::new(
        config.half_size,
        config.z,
        config.cone_reference,
        config.zero_mean,
    );
    let horizontal = submask::horizontal_pass(&image, &profiles);
    let (a, b) = submask::vertical_pass(&horizontal, &image, &profiles);
    let responses = submask::type_responses(&a, &b, &table, image.width, image.height);
    let (cornerness, types) = submask::combine(&responses);
    // Zero-mean responses cancel large terms: judge them by the terms' size.
    let largest_value = common::max_abs(a.data.iter().chain(&b.data).flatten().copied());
    let largest_weight = table
        .weights
        .iter()
        .map(|w| w.iter().map(|c| c.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let scale = largest_value * largest_weight;
    assert_close_scaled(
        "cornerness",
        &scalar(&gpu.cornerness),
        &scalar(&cornerness),
        size,
        scale,
    );
    for (i, rs) in responses.data.iter().enumerate() {
        let mut sorted = *rs;
        sorted.sort_by(|x, y| y.total_cmp(x));
        if sorted[0] - sorted[1] > 1e-5 * scale.max(1.0) {
            assert_eq!(
                gpu.types.data[i], types.data[i],
                "type at pixel {i}, size {size:?}"
            );
        }
        assert!(
            (1..=12).contains(&gpu.types.data[i]),
            "type {} at pixel {i}",
            gpu.types.data[i]
        );
    }
    checked.push(Stage::Submask);

    // Canny: the smoothing and the gradient, judged by the image's size,
    // since the gradient's differences cancel the smoothed pixels.
    let gradient = sobel::smoothed_gradient(&image, &config.gaussian_kernel());
    let largest_pixel = common::max_abs(image.data.iter().copied());
    assert_close_scaled("sobel", &gpu.gradient, &gradient, size, largest_pixel);
    checked.push(Stage::Sobel);

    let gpu_gradient = f64_plane(&gpu.gradient);
    // The histograms (adaptive thresholds, or the evidence floor): of the
    // GPU's gradient and of Immerkær's mask over the GPU's image, exactly
    // (the mask's sums of whole multiples are exact in f32 in the twin's
    // order); the rule's thresholds and noise level from them within f32
    // rounding (absolute thresholds keep the given ones).
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-5 * a.abs().max(b.abs()) + 1e-12;
    let noise_level = if Stage::GradientHistogram.runs_with(&config) {
        assert_eq!(
            gpu.histogram,
            gradient_histogram::histogram(&gpu_gradient, &image),
            "gradient histogram at {size:?}"
        );
        checked.push(Stage::GradientHistogram);
        let gain = config.gradient_noise_gain();
        let rule = edge_thresholds::edge_thresholds(&gpu.histogram, &config.canny.thresholds, gain);
        let noise = edge_thresholds::noise_level(&gpu.histogram, gain);
        let (g, r) = (gpu.edge_thresholds, rule);
        assert!(
            close(g.low, r.low) && close(g.high, r.high),
            "edge thresholds at {size:?}: GPU {g:?}, f64 {r:?}"
        );
        if let Some(gpu_noise) = g.noise_level {
            assert!(
                close(gpu_noise, noise),
                "noise level at {size:?}: GPU {g:?}"
            );
        }
        checked.push(Stage::EdgeThresholds);
        noise
    } else {
        0.0
    };
    let used = gpu.edge_thresholds;
    if let EdgeThresholds::Absolute { low, high } = config.canny.thresholds {
        assert_eq!(
            (used.low, used.high),
            (low as f32 as f64, high as f32 as f64)
        );
    }

    // Corner evidence: the score within the f32 rounding of the tensor's
    // sums and of the smaller eigenvalue, which cancels: each pixel's score
    // must lie between those of λ₂ ∓ 1e-5 of the tensor's trace.
    if Stage::Evidence.runs_with(&config) {
        let tensor = structure_tensor::structure_tensor(&gpu_gradient, config.evidence_sigma);
        let rule = evidence::ScoreRule {
            weight: config.evidence_weight,
            floor: config.evidence_noise_multiple * noise_level,
            min_ratio: config.evidence_min_ratio,
        };
        for (i, m) in tensor.data.iter().enumerate() {
            let response = gpu.cornerness.data[i] as f64;
            let slack = 1e-5 * (m[0] + m[2]) + 1e-12;
            let (large, small) = evidence::eigenvalues(*m);
            // The score grows with λ₂ and the cornerness, and can only
            // fall as λ₁ grows.
            let bound = |small: f64, large: f64, response: f64| {
                evidence::pixel_score(response, (large, small.max(0.0)), &rule)
            };
            let (low, high) = (
                bound(small - slack, large + slack, response * (1.0 - 1e-6)),
                bound(
                    small + slack,
                    (large - slack).max(0.0),
                    response * (1.0 + 1e-6),
                ),
            );
            let got = gpu.score.data[i] as f64;
            assert!(
                got >= low.min(high) * (1.0 - 1e-5) && got <= low.max(high) * (1.0 + 1e-5),
                "evidence at pixel {i}, size {size:?}: GPU {got}, f64 in [{low}, {high}]"
            );
        }
        checked.push(Stage::Evidence);
    } else {
        assert_eq!(gpu.score, gpu.cornerness, "the score is the cornerness");
    }
    let score = gpu.score.map(|v| v as f64);

    // Maximum: exact (max is exact in any precision), taken by the evidence
    // stage where it runs, else by reduce max.
    let max = reduce_max::max_response_within(&score, roi);
    assert_eq!(
        gpu.maximum.map(|m| m as f64),
        Some(max),
        "maximum at {size:?}"
    );
    if Stage::ReduceMax.runs_with(&config) {
        checked.push(Stage::ReduceMax);
    }

    // Canny's classes where a gate reads them; else nothing lists weak
    // pixels, and the gates pass every candidate.
    let edges_read = Stage::CannyNms.runs_with(&config);
    if edges_read {
        let classes = canny_nms::non_maximum_suppression(&gpu_gradient, used.low, used.high);
        assert_eq!(gpu.nms_classes, classes, "canny nms at {size:?}");
        checked.push(Stage::CannyNms);
        assert_eq!(
            gpu.edges,
            hysteresis::hysteresis(&gpu.nms_classes),
            "hysteresis at {size:?}"
        );
        checked.push(Stage::Hysteresis);
    }

    // Gating and compaction (§7): the cheap gates' list as a set, then the
    // edge and angle gates over it.
    let params = gate::GateParams::new(&config);
    let mut listed = gpu.candidates.clone();
    listed.sort_unstable();
    let mut candidates: Vec<u32> =
        candidates::candidates(&score, gpu.maximum.unwrap() as f64, &params, roi)
            .into_iter()
            .map(|(c, r)| (r * size.0 as i64 + c) as u32)
            .collect();
    // With max_corners, the cut from the candidates' responses, and only
    // those at or above it listed.
    let response = |i: u32| score.data[i as usize] as f32;
    if Stage::Strongest.runs_with(&config) {
        let wanted = optcorner::shared::strongest::wanted(&config);
        let cut = strongest::cut(candidates.iter().map(|&i| response(i)), wanted);
        assert_eq!(
            gpu.strongest_cut.to_bits(),
            cut.to_bits(),
            "strongest at {size:?}: GPU {}, f64 {cut}",
            gpu.strongest_cut
        );
        checked.push(Stage::Strongest);
    }
    candidates.retain(|&i| response(i) >= gpu.strongest_cut);
    assert_eq!(listed, candidates, "candidates at {size:?}");
    checked.push(Stage::Candidates);
    let survivors = gate::gate_within(
        &score,
        gpu.maximum.unwrap() as f64,
        &gpu_gradient,
        &gpu.edges,
        &params,
        roi,
    )
    .map(|v| {
        if (v as f32) < gpu.strongest_cut {
            0.0
        } else {
            v
        }
    });
    assert_eq!(
        gpu.survivors.map(|v| v as f64),
        survivors,
        "gate at {size:?}"
    );
    checked.push(Stage::Gate);
    let gpu_survivors = gpu.survivors.map(|v| v as f64);
    // Selection is exact on the GPU's survivors (those at or above the
    // strongest cut); refinement (sub-pixel positions) agrees within f32
    // rounding of its window sums.
    let mut corners = select::select(&gpu_survivors, &gpu.types, params.nms_radius);
    refine::refine(&mut corners, &gpu_gradient, config.refine_radius);
    // The list step both backends share then withholds an angle that
    // contradicts its type.
    corners
        .iter_mut()
        .for_each(optcorner::corner::withhold_angle_against_type);
    if let Some(r) = roi {
        corners.retain(|c| r.allows_position(c.x, c.y));
    }
    corners.sort_by(|p, q| {
        q.response
            .total_cmp(&p.response)
            .then(p.y.total_cmp(&q.y))
            .then(p.x.total_cmp(&q.x))
    });
    assert_eq!(gpu.corners.len(), corners.len(), "select at {size:?}");
    checked.push(Stage::Select);
    // The workgroups of the stages over lists, from the lists' lengths.
    let weak = gpu.nms_classes.data.iter().filter(|&&c| c == 1).count() as u32;
    let max_groups = detector
        .context()
        .summary
        .max_compute_workgroups_per_dimension;
    let [weak_list, candidate_list, corner_list] = gpu.list_dispatches;
    if edges_read {
        assert_eq!(weak_list.0, weak, "weak pixels listed at {size:?}");
    }
    assert_eq!(candidate_list.0, candidates.len() as u32);
    if roi.is_none() {
        assert_eq!(corner_list.0, corners.len() as u32);
    }
    let lists = if edges_read { 0 } else { 1 };
    for &(count, workgroups) in &gpu.list_dispatches[lists..] {
        assert_eq!(
            workgroups,
            reference::list_dispatch::list_dispatch(count, max_groups),
            "list dispatch for {count} at {size:?}"
        );
    }
    for (g, c) in gpu.corners.iter().zip(&corners) {
        assert_eq!(
            (g.response, g.corner_type),
            (c.response, c.corner_type),
            "select at {size:?}"
        );
        let error = (g.x - c.x).abs().max((g.y - c.y).abs());
        assert!(error <= 1e-3, "refine at {size:?}: GPU {g:?}, f64 {c:?}");
        match (g.angle, c.angle) {
            (Some(ga), Some(ca)) => {
                let opening = (ga.opening_degrees - ca.opening_degrees).abs();
                let turn = (ga.bisector_degrees - ca.bisector_degrees).abs();
                let bisector = turn.min(360.0 - turn);
                assert!(
                    opening <= 0.01 && bisector <= 0.01,
                    "angle at {size:?}: GPU {g:?}, f64 {c:?}"
                );
            }
            (None, None) => {}
            _ => panic!("angle at {size:?}: GPU {:?}, f64 {:?}", g.angle, c.angle),
        }
    }
    if config.refine_radius > 0 {
        checked.push(Stage::Refine);
    }
    let runs: Vec<Stage> = Stage::ORDER
        .into_iter()
        .filter(|s| s.runs_with(&config))
        .collect();
    assert_eq!(checked, runs, "the stages checked against their twins");
    gpu
}

/// The `i`-th test image at an awkward size: flat blocks and pure noise in
/// turn (low-contrast images put Sobel's f32 rounding near its tolerance,
/// which judges by the output's size).
/// Adds up the pixels each type (1–12, which `check_stages` asserts) wins.
fn count_wins(wins: &mut [usize; 13], stages: &GpuStages) {
    for &t in &stages.types.data {
        wins[t as usize] += 1;
    }
}

fn awkward_image(i: usize, w: u32, h: u32) -> image::GrayImage {
    if i.is_multiple_of(2) {
        common::random_blocks(w, h, 7 + i as u64)
    } else {
        common::random_u8(w, h, 7 + i as u64)
    }
}

/// At both dispatch geometries (see `optcorner::gpu::Geometry`), whatever
/// this adapter's type picks.
#[test]
fn every_stage_matches_its_f64_twin_on_awkward_sizes() {
    for geometry in Geometry::ALL {
        let Some(detector) = common::gpu_detector_in(DetectorConfig::default(), geometry) else {
            return;
        };
        every_stage_matches_its_twin(&detector, geometry);
    }
}

fn every_stage_matches_its_twin(detector: &GpuDetector, geometry: Geometry) {
    let mut corners_seen = 0;
    let mut wins = [0usize; 13];
    for (i, &(w, h)) in common::AWKWARD_SIZES.iter().enumerate() {
        let image = awkward_image(i, w, h);
        let stages = check_stages(detector, &image.as_gray_input(), (w, h));
        corners_seen += stages.corners.len();
        count_wins(&mut wins, &stages);
    }
    eprintln!("{geometry:?}: corners {corners_seen}, wins by type {wins:?}");
    // The sub-mask stage is compared through the winning type and its
    // response: each type must win somewhere for its sub-mask sums to be
    // checked at all (measured: each wins at 19 800 to 45 100 pixels).
    for (t, &n) in wins.iter().enumerate().skip(1) {
        assert!(
            n >= 1000,
            "{geometry:?}: type {t} wins at only {n} pixels: {wins:?}"
        );
    }
    // The gating comparisons mean something only if something got through.
    assert!(
        corners_seen > 10,
        "{geometry:?}: only {corners_seen} corners in all sizes"
    );
}

/// The masked reduce and gate against their twins: random blob regions on
/// awkward sizes (1×1, primes, wider than tall, not multiples of 16), and a
/// region with nothing allowed (the maximum is then −∞ and nothing passes).
#[test]
fn masked_stages_match_their_f64_twins_on_awkward_sizes() {
    let Some(detector) = common::gpu_detector(DetectorConfig::default()) else {
        return;
    };
    let sizes = common::AWKWARD_SIZES.iter().chain(&[(97, 61), (61, 97)]);
    let (mut kept, mut dropped) = (0, 0);
    for (i, &(w, h)) in sizes.enumerate() {
        let image = awkward_image(i, w, h);
        let input = image.as_gray_input();
        let mask = common::random_blob_mask(w, h, 40 + i as u64);
        let roi = Roi::from(&mask);
        let masked = check_stages_within(&detector, &input, Some(&roi), (w, h));
        let unmasked = detector.run_stages(&input).unwrap();
        kept += masked.corners.len();
        dropped += unmasked
            .corners
            .iter()
            .filter(|c| !roi.allows_position(c.x, c.y))
            .count();
        for (j, &s) in masked.survivors.data.iter().enumerate() {
            assert!(
                s == 0.0 || mask.as_raw()[j] != 0,
                "a masked pixel survived at {j}, {w}×{h}"
            );
        }
        let none = image::GrayImage::new(w, h);
        let nothing = check_stages_within(&detector, &input, Some(&Roi::from(&none)), (w, h));
        assert_eq!(nothing.maximum, Some(f32::NEG_INFINITY), "{w}×{h}");
        assert!(nothing.corners.is_empty(), "{w}×{h}");
    }
    eprintln!("masked: {kept} corners kept, {dropped} unmasked ones on masked pixels");
    // Only meaningful if the regions both kept and removed corners.
    assert!(kept > 5 && dropped > 5, "kept {kept}, dropped {dropped}");
}

/// The other configurations of the evidence stages and the gates against
/// their twins, at both geometries, on the awkward sizes (the default, the evidence score with
/// both gates off, is the test above): the cornerness with both gates (no
/// evidence stages), and the score with the edge gate alone under absolute
/// Canny thresholds, where the histogram runs for the noise floor alone.
#[test]
fn gated_and_absolute_stages_match_their_f64_twins_on_awkward_sizes() {
    let gated = common::gated_cornerness();
    let absolute = DetectorConfig {
        evidence_weight: 0.6,
        evidence_sigma: 1.0,
        evidence_min_ratio: 0.2,
        edge_gate: true,
        canny: optcorner::CannyConfig {
            thresholds: EdgeThresholds::Absolute {
                low: 5.0,
                high: 12.0,
            },
            ..DetectorConfig::default().canny
        },
        ..DetectorConfig::default()
    };
    for (config, geometry) in [gated, absolute]
        .into_iter()
        .flat_map(|c| Geometry::ALL.map(|g| (c, g)))
    {
        let Some(detector) = common::gpu_detector_in(config, geometry) else {
            return;
        };
        let mut corners_seen = 0;
        let mut edges_seen = 0;
        for (i, &(w, h)) in common::AWKWARD_SIZES.iter().enumerate() {
            let image = awkward_image(i, w, h);
            let stages = check_stages(&detector, &image.as_gray_input(), (w, h));
            corners_seen += stages.corners.len();
            edges_seen += stages.edges.data.iter().filter(|&&e| e == 2).count();
        }
        assert!(
            corners_seen > 10,
            "{geometry:?}: only {corners_seen} corners, {config:?}"
        );
        // Canny's comparisons mean something only if it found edges.
        assert!(
            edges_seen > 1000,
            "{geometry:?}: only {edges_seen} edge pixels, {config:?}"
        );
    }
}

/// With `max_corners`, the strongest cut against its twin, and the later
/// stages over the candidates at or above it only, on flat blocks of
/// awkward sizes: for one corner asked, with suppression over a disc of
/// radius 1, the cut keeps the 16 strongest candidates or more
/// (`shared::strongest::wanted`).
#[test]
fn the_strongest_cut_matches_its_f64_twin_on_awkward_sizes() {
    let config = DetectorConfig {
        max_corners: Some(1),
        nms_radius: 1,
        ..DetectorConfig::default()
    };
    let Some(detector) = common::gpu_detector(config) else {
        return;
    };
    let sizes = [(1, 1), (31, 7), (97, 61), (130, 77), (257, 129), (333, 201)];
    let mut cuts = 0;
    for (i, &(w, h)) in sizes.iter().enumerate() {
        let image = common::random_blocks(w, h, 40 + i as u64);
        let stages = check_stages(&detector, &image.as_gray_input(), (w, h));
        if stages.strongest_cut > 0.0 {
            cuts += 1;
            let survivors = stages.survivors.data.iter().filter(|&&v| v > 0.0).count();
            let wanted = optcorner::shared::strongest::wanted(&config) as usize;
            assert!(
                survivors >= wanted && stages.candidates.len() >= wanted,
                "{w}×{h}: {survivors} survivors, {} listed",
                stages.candidates.len()
            );
        }
    }
    // The comparison means something only where the cut cut.
    assert!(cuts >= 3, "the cut cut at only {cuts} sizes");
}

#[test]
fn stages_match_for_u16_and_f32_inputs_and_other_mask_sizes() {
    let config = DetectorConfig {
        half_size: 2,
        z: 0.3,
        zero_mean: false,
        nms_radius: 1,
        edge_radius: 0,
        ..DetectorConfig::default()
    };
    let Some(detector) = common::gpu_detector(config) else {
        return;
    };
    let blocks = common::random_blocks(97, 61, 3);
    let wide = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(97, 61, |x, y| {
        image::Luma([blocks.get_pixel(x, y).0[0] as u16 * 257 + (x * 7 + y) as u16 % 200])
    });
    check_stages(&detector, &wide.as_gray_input(), (97, 61));
    let float = image::ImageBuffer::<image::Luma<f32>, Vec<f32>>::from_fn(61, 97, |x, y| {
        image::Luma([blocks.get_pixel(y, x).0[0] as f32 / 255.0])
    });
    check_stages(&detector, &float.as_gray_input(), (61, 97));
    // The sub-mask stage's rings are sized by n: 1, the paper's 4, and the
    // largest.
    for half_size in [1, 4, optcorner::config::MAX_HALF_SIZE] {
        let Some(detector) = common::gpu_detector(DetectorConfig {
            half_size,
            ..DetectorConfig::default()
        }) else {
            return;
        };
        let mut wins = [0usize; 13];
        let wide = check_stages(&detector, &blocks.as_gray_input(), (97, 61));
        let tall = common::random_blocks(13, 150, 4);
        let tall = check_stages(&detector, &tall.as_gray_input(), (13, 150));
        count_wins(&mut wins, &wide);
        count_wins(&mut wins, &tall);
        eprintln!("n = {half_size}: wins by type {wins:?}");
        // Each type's sums are compared only where it wins (measured: each
        // wins at 316 pixels or more).
        for (t, &n) in wins.iter().enumerate().skip(1) {
            assert!(
                n >= 50,
                "n = {half_size}: type {t} wins at only {n} pixels: {wins:?}"
            );
        }
    }
}

#[test]
fn gpu_cornerness_is_the_maximum_of_twelve_direct_correlations() {
    use optcorner::masks::{CornerType, TypeMask};
    let config = DetectorConfig::default();
    let Some(detector) = common::gpu_detector(config) else {
        return;
    };
    for (w, h, seed) in [(31, 7, 1), (23, 41, 2), (1, 17, 3)] {
        let input = common::random_blocks(w, h, seed);
        let gpu = detector
            .run_stages(&input.as_gray_input())
            .expect("GPU run");
        let image = reference::decode::decode(&input.as_gray_input());
        let direct: Vec<Plane<f64>> = CornerType::ALL
            .iter()
            .map(|&t| {
                let mut mask =
                    TypeMask::with_reference(t, config.half_size, config.z, config.cone_reference)
                        .mask;
                let mean = mask.sum() / mask.values.len() as f64;
                mask.values.iter_mut().for_each(|v| *v -= mean);
                submask::correlate(&image, &mask)
            })
            .collect();
        let best: Vec<f64> = (0..image.data.len())
            .map(|i| {
                direct
                    .iter()
                    .map(|p| p.data[i])
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        // The terms are as large as 255 × the masks' absolute sum.
        let scale = 255.0 * 81.0 * 2.0;
        let error = common::max_error(
            gpu.cornerness.data.iter().map(|&v| v as f64),
            best.into_iter(),
        );
        assert!(
            error <= RELATIVE_TOLERANCE * scale,
            "{w}×{h}: error {error}"
        );
    }
}
