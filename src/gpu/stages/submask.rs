//! Paper §6–7 in one pass: both separable sub-mask passes and their
//! combination into the twelve type responses, the cornerness and its type,
//! with the passes' sums kept in registers (see `shaders/submask.wgsl`).
//! Twin: `reference::submask::submask`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{self, shader, Shader};
use super::{Bindings, GpuStage, Run, StripGeometry, StripShape};
use crate::config::DetectorConfig;
use crate::shared::submask::{CombineTable, SubMaskProfiles};

/// Its strip walk: one column pair an invocation (see `record`).
const STRIPS: StripGeometry = StripGeometry::columns(1, 1);

pub(in crate::gpu) struct Submask {
    pipeline: wgpu::ComputePipeline,
    half_size: u32,
    strip: StripShape,
}

impl GpuStage for Submask {
    const NAME: &'static str = "submask";
    const SHADER: Shader = shader!("submask.wgsl");
    type Groups = wgpu::BindGroup;

    fn new(c: &GpuContext, config: &DetectorConfig) -> Submask {
        let table = CombineTable::new(
            config.half_size,
            config.z,
            config.cone_reference,
            config.zero_mean,
        );
        let source = with_profiles(&Self::SHADER.source(), config);
        let source = shaders::with_const_u32(&source, "HALF_SIZE", config.half_size as u32);
        let strip = STRIPS.on(c.summary.geometry);
        let source = strip.written_into(&source, false);
        let source = shaders::with_function(&source, "responses", &responses_function(&table));
        Submask {
            pipeline: c.compute_pipeline_loop_bounded("submask", &source, &[]),
            half_size: config.half_size as u32,
            strip,
        }
    }

    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let p = b.buffers;
        let planes = [&p.params, &p.image, &p.cornerness, &p.types];
        b.context.bind_group(&self.pipeline, &planes)
    }

    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, run: &Run) {
        let at = run.at;
        // Two columns W apart an invocation (W = n + 1): W invocations for
        // each 2W columns.
        let w = self.half_size + 1;
        let walks = w * at.width.div_ceil(2 * w);
        let (columns, strips) = self.strip.workgroups(walks, at);
        e.dispatch(&self.pipeline, group, columns, strips);
    }
}

/// The source with the configuration's profiles written in.
fn with_profiles(source: &str, config: &DetectorConfig) -> String {
    let profiles = SubMaskProfiles::new(config.half_size, config.z);
    let floats =
        |v: &[f64]| -> Vec<String> { v.iter().map(|&x| shaders::float(x as f32)).collect() };
    let s = shaders::with_const_array(source, "SINE", "f32", &floats(&profiles.sine));
    let s = shaders::with_const_array(&s, "CONE", "f32", &floats(&profiles.cone));
    shaders::with_const_array(&s, "CONE_REVERSED", "f32", &floats(&profiles.cone_reversed))
}

/// `fn responses` of `shaders/submask.wgsl` for `table`: each type's response
/// as the sum of its non-zero weights times their features, in feature order
/// (the order the reference adds them in), with weights of ±1 as additions
/// and subtractions. Leaving out a weight of 0 changes no sum of finite
/// features: it added a zero.
fn responses_function(table: &CombineTable) -> String {
    let weights = table.to_gpu();
    let features = weights.len() / 3;
    let response = |t: usize| -> String {
        let mut sum = String::new();
        for f in 0..features {
            let w = weights[3 * f + t / 4][t % 4];
            let term = match w {
                0.0 => continue,
                1.0 => format!("f[{f}]"),
                -1.0 => format!("-f[{f}]"),
                w => format!("{} * f[{f}]", shaders::float(w)),
            };
            match (sum.is_empty(), term.strip_prefix('-')) {
                (true, _) => sum = term,
                (false, Some(negated)) if w == -1.0 => sum += &format!(" - {negated}"),
                (false, _) => sum += &format!(" + {term}"),
            }
        }
        if sum.is_empty() {
            "0.0".to_string()
        } else {
            sum
        }
    };
    let vec4 = |first: usize| -> String {
        let parts: Vec<String> = (first..first + 4).map(response).collect();
        format!(
            "        vec4<f32>(\n            {},\n        ),\n",
            parts.join(",\n            ")
        )
    };
    format!(
        "fn responses(f: array<f32, FEATURES>) -> Responses {{\n    return Responses(\n{}{}{}    );\n}}",
        vec4(0),
        vec4(4),
        vec4(8)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shader file carries the paper's table as the host writes it, so
    /// that it validates alone and reads as what runs.
    #[test]
    fn the_shader_file_holds_the_papers_responses() {
        let paper = DetectorConfig::paper();
        let table = CombineTable::new(
            paper.half_size,
            paper.z,
            paper.cone_reference,
            paper.zero_mean,
        );
        let function = responses_function(&table);
        assert!(
            Submask::SHADER.body.contains(&function),
            "shaders/submask.wgsl should hold:\n{function}"
        );
    }
}
