//! The reference backend: every GPU stage again in plain f64 on the CPU, with
//! the same conventions (clamped borders, correlation, type numbering). It is
//! the oracle for the GPU tests and the fallback where there is no Vulkan.
//!
//! Each GPU stage's twin lives in the module of the stage's name (the GPU
//! stage's `src/gpu/stages/<name>.rs`, its `shaders/<name>.wgsl`). Three
//! modules are helpers of a twin, each the part of that stage's shader it
//! names: [`angle`] of [`refine`], [`structure_tensor`] of [`evidence`] and
//! [`gaussian`] of [`sobel`].

pub mod angle;
pub mod candidates;
pub mod canny_nms;
pub mod decode;
pub mod edge_thresholds;
pub mod evidence;
pub mod gate;
pub mod gaussian;
pub mod gradient_histogram;
pub mod hysteresis;
pub mod list_dispatch;
pub mod reduce_max;
pub mod refine;
pub mod select;
pub mod sobel;
pub mod strongest;
pub mod structure_tensor;
pub mod submask;

use crate::config::{DetectorConfig, EdgeThresholdsUsed};
use crate::corner::{merge_and_sort, Corner, ListCounts};
use crate::error::Error;
use crate::input::GrayInput;
use crate::plane::Plane;
use crate::request::{Detection, Request, RunStats};
use crate::roi::Roi;
use crate::shared::submask::{CombineTable, SubMaskProfiles};

/// The detector on the CPU in f64.
pub struct ReferenceDetector {
    config: DetectorConfig,
    profiles: SubMaskProfiles,
    table: CombineTable,
}

impl ReferenceDetector {
    pub fn new(config: DetectorConfig) -> Result<ReferenceDetector, Error> {
        config.validate()?;
        Ok(ReferenceDetector {
            profiles: SubMaskProfiles::new(config.half_size, config.z),
            table: CombineTable::new(
                config.half_size,
                config.z,
                config.cone_reference,
                config.zero_mean,
            ),
            config,
        })
    }

    pub fn config(&self) -> &DetectorConfig {
        &self.config
    }

    /// Corners of `input`, strongest first, at most `max_corners`.
    pub fn detect(&self, input: &GrayInput) -> Result<Vec<Corner>, Error> {
        Ok(self.detect_request(&Request::new(*input))?.corners)
    }

    /// [`detect`](Self::detect), and the edge thresholds the image was run with.
    pub fn detect_with_thresholds(
        &self,
        input: &GrayInput,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed), Error> {
        let d = self.detect_request(&Request::new(*input))?;
        Ok((d.corners, d.thresholds))
    }

    /// [`detect`](Self::detect) within a region of interest of the image's
    /// size (see [`Request::within`]): no corner where it is 0.
    pub fn detect_masked(&self, input: &GrayInput, roi: &Roi) -> Result<Vec<Corner>, Error> {
        Ok(self
            .detect_request(&Request::new(*input).within(roi))?
            .corners)
    }

    /// [`detect_with_thresholds`](Self::detect_with_thresholds) within a
    /// region of interest.
    pub fn detect_masked_with_thresholds(
        &self,
        input: &GrayInput,
        roi: &Roi,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed), Error> {
        let d = self.detect_request(&Request::new(*input).within(roi))?;
        Ok((d.corners, d.thresholds))
    }

    /// [`detect_with_thresholds`](Self::detect_with_thresholds) within a
    /// region of interest if given, and how many corners each of the
    /// list's last cuts kept.
    pub fn detect_counted(
        &self,
        input: &GrayInput,
        roi: Option<&Roi>,
    ) -> Result<(Vec<Corner>, EdgeThresholdsUsed, ListCounts), Error> {
        let d = self.detect_request(&Request::new(*input).within_if(roi))?;
        Ok((d.corners, d.thresholds, d.counts))
    }

    /// The reference's one detect, in the stages' order. A timed request
    /// gets no timings here (they time the GPU's stages).
    pub fn detect_request(&self, request: &Request) -> Result<Detection, Error> {
        request.check()?;
        let (input, roi) = (request.image(), request.roi());
        let image = decode::decode(input);
        let (cornerness, types) = self.cornerness(&image);
        let (gradient, used) = self.gradient(&image);
        // The edge classes only where a gate reads them, as on the GPU.
        let edges = if self.config.gates_read_edges() {
            self.edge_classes(&gradient, &used)
        } else {
            gradient.map(|_| 0)
        };
        let cornerness = if self.config.evidence_weight > 0.0 {
            let rule = evidence::ScoreRule {
                weight: self.config.evidence_weight,
                floor: self.config.evidence_noise_multiple
                    * self.noise_level(&image, &gradient, &used),
                min_ratio: self.config.evidence_min_ratio,
            };
            evidence::evidence(&cornerness, &gradient, self.config.evidence_sigma, &rule)
        } else {
            cornerness
        };
        let max = reduce_max::max_response_within(&cornerness, roi);
        let params = gate::GateParams::new(&self.config);
        let survivors = gate::gate_within(&cornerness, max, &gradient, &edges, &params, roi);
        let mut corners = select::select(&survivors, &types, params.nms_radius);
        refine::refine(&mut corners, &gradient, self.config.refine_radius);
        merge_and_sort(&mut corners);
        if let Some(roi) = roi {
            roi.retain_allowed(&mut corners);
        }
        let counts = crate::corner::keep_strongest(&mut corners, &self.config);
        Ok(Detection {
            corners,
            stats: RunStats::WHOLE,
            thresholds: used,
            counts,
            timings: Vec::new(),
        })
    }

    /// The gradient's noise level for the evidence floor, as the adaptive
    /// Canny rule estimates it (whatever rule Canny ran with): the rule's own
    /// where it ran, else from the histograms; 0 with no floor to set.
    fn noise_level(
        &self,
        image: &Plane<f64>,
        gradient: &Plane<[f64; 2]>,
        used: &EdgeThresholdsUsed,
    ) -> f64 {
        if self.config.evidence_noise_multiple <= 0.0 {
            return 0.0;
        }
        used.noise_level.unwrap_or_else(|| {
            edge_thresholds::noise_level(
                &gradient_histogram::histogram(gradient, image),
                self.config.gradient_noise_gain(),
            )
        })
    }

    /// Paper §6: cornerness and type at every pixel, by the separable passes.
    pub fn cornerness(&self, image: &Plane<f64>) -> (Plane<f64>, Plane<u32>) {
        submask::submask(image, &self.profiles, &self.table)
    }

    /// Canny: the gradient, the edge classes after hysteresis, and the
    /// thresholds used.
    pub fn edges(&self, image: &Plane<f64>) -> (Plane<[f64; 2]>, Plane<u32>, EdgeThresholdsUsed) {
        let (gradient, used) = self.gradient(image);
        let classes = self.edge_classes(&gradient, &used);
        (gradient, classes, used)
    }

    /// Canny's smoothed gradient and the thresholds its rule gives.
    fn gradient(&self, image: &Plane<f64>) -> (Plane<[f64; 2]>, EdgeThresholdsUsed) {
        let gradient = sobel::smoothed_gradient(image, &self.config.gaussian_kernel());
        let used = edge_thresholds::edge_thresholds(
            &gradient_histogram::histogram(&gradient, image),
            &self.config.canny.thresholds,
            self.config.gradient_noise_gain(),
        );
        (gradient, used)
    }

    /// Canny's edge classes: suppression, then hysteresis.
    fn edge_classes(&self, gradient: &Plane<[f64; 2]>, used: &EdgeThresholdsUsed) -> Plane<u32> {
        let classes = canny_nms::non_maximum_suppression(gradient, used.low, used.high);
        hysteresis::hysteresis(&classes)
    }
}
