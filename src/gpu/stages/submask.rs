//! Paper §6–7 in one pass: both separable sub-mask passes and their
//! combination into the twelve type responses, the cornerness and its type,
//! with the passes' sums kept in registers (see `shaders/submask.wgsl`).
//! Twin: `reference::submask::submask`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::Buffers;
use super::super::shaders;
use crate::config::DetectorConfig;
use crate::submask::{CombineTable, SubMaskProfiles};

/// Rows of the strip each invocation walks down: each strip also sums the
/// 3n + 1 rows around it that its sums reach, so longer strips waste less,
/// and at 64 a 1080p image still has 510 workgroups.
const STRIP_ROWS: u32 = 64;
/// Invocations per workgroup, side by side along a row
/// (`@workgroup_size` in the shader).
const WORKGROUP_COLUMNS: u32 = 64;

pub(in crate::gpu) struct Submask {
    pipeline: wgpu::ComputePipeline,
    /// Columns each invocation writes (`OUTPUTS` in the shader).
    outputs: u32,
}

/// Columns each invocation writes for half-size `n`. Four share the sums
/// of the columns between them and the ones W to their left; from n = 7
/// the sums of eight columns no longer fit in registers on lavapipe, and
/// one column an invocation is faster (BENCHMARKS.md, Speed).
fn outputs_per_invocation(half_size: usize) -> u32 {
    if half_size <= 6 {
        4
    } else {
        1
    }
}

impl Submask {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Submask {
        let table = CombineTable::new(
            config.half_size,
            config.z,
            config.cone_reference,
            config.zero_mean,
        );
        let source = with_profiles(shaders::SUBMASK, config);
        let source = shaders::with_const_u32(&source, "HALF_SIZE", config.half_size as u32);
        let source = shaders::with_const_u32(&source, "STRIP", STRIP_ROWS);
        let source = shaders::with_function(&source, "responses", &responses_function(&table));
        let outputs = outputs_per_invocation(config.half_size);
        let source = shaders::with_const_u32(&source, "OUTPUTS", outputs);
        let walk = walk_function(config.half_size, outputs as usize);
        let source = shaders::with_function(&source, "walk", &walk);
        Submask {
            pipeline: c.compute_pipeline_loop_bounded("submask", &source, &[]),
            outputs,
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        let planes = [&b.params, &b.image, &b.cornerness, &b.types];
        c.bind_group(&self.pipeline, &planes)
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        let invocations = at.width.div_ceil(self.outputs);
        let columns = invocations.div_ceil(WORKGROUP_COLUMNS);
        let strips = at.height.div_ceil(STRIP_ROWS);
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

/// `fn walk` of `shaders/submask.wgsl` for half-size `n` and `outputs`
/// columns an invocation: one variable for the sums of each column the
/// combination reads (`c{i}` for column `x0 − W + i`, W = n + 1: each output
/// column and the one W to its left), each column's horizontal and vertical
/// pass in turn, and the combination of the output columns.
fn walk_function(half_size: usize, outputs: usize) -> String {
    let w = half_size + 1;
    let mut columns: Vec<usize> = (0..outputs).flat_map(|k| [k, w + k]).collect();
    columns.sort_unstable();
    columns.dedup();
    let each = |line: &dyn Fn(usize) -> String, items: &[usize]| -> String {
        items.iter().map(|&i| format!("{}\n", line(i))).collect()
    };
    let declarations = each(&|i| format!("    var c{i}: ColumnSums;"), &columns);
    let horizontal = each(
        &|i| format!("        add_horizontal_row(&c{i}, left + {i}, row);"),
        &columns,
    );
    let vertical = each(&|i| format!("        add_vertical_row(&c{i});"), &columns);
    let output_columns: Vec<usize> = (0..outputs).collect();
    let combine = each(
        &|k| format!("        combine(&c{}, &c{k}, row_start, x0 + {k}u);", w + k),
        &output_columns,
    );
    format!(
        "fn walk(x0: u32, first_row: i32, end_row: i32) {{
{declarations}    let left = i32(x0) - i32(W);
    let n = i32(HALF_SIZE);
    // Row t of the horizontal pass completes the vertical pass at t − n;
    // the first combination reads the vertical pass W rows above the strip.
    let first_t = first_row - i32(W) - n;
    for (var t = first_t; t < end_row + n; t++) {{
        let row = u32(clamp(t, 0, i32(params.height) - 1));
{horizontal}        if t < first_t + 2 * n {{
            continue;
        }}
{vertical}        let y = t - n;
        if y < first_row {{
            continue;
        }}
        let row_start = u32(y) * params.width;
{combine}    }}
}}"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shader file carries the paper's table and strip walk as the host
    /// writes them, so that it validates alone and reads as what runs.
    #[test]
    fn the_shader_file_holds_the_papers_responses() {
        let paper = DetectorConfig::paper();
        let table = CombineTable::new(
            paper.half_size,
            paper.z,
            paper.cone_reference,
            paper.zero_mean,
        );
        let outputs = outputs_per_invocation(paper.half_size) as usize;
        let walk = walk_function(paper.half_size, outputs);
        for function in [responses_function(&table), walk] {
            assert!(
                shaders::SUBMASK.contains(&function),
                "shaders/submask.wgsl should hold:\n{function}"
            );
        }
    }
}
