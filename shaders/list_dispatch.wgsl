// The workgroup count of a stage that walks a list (gate, select, refine,
// hysteresis), written where `dispatch_workgroups_indirect` reads it, so
// that the host never waits to read a list's length: one submit runs the
// whole pipeline. Those stages walk their list in strides of the grid, so a
// count capped at the adapter's limit still covers every entry.

// The adapter's limit on workgroups per dimension.
override MAX_GROUPS: u32;

@group(0) @binding(1) var<storage, read> count: array<u32>;
@group(0) @binding(2) var<storage, read_write> dispatch: array<u32, 3>;

@compute @workgroup_size(1)
fn main() {
    dispatch[0] = min((count[0] + LIST_GROUP - 1u) / LIST_GROUP, MAX_GROUPS);
    dispatch[1] = 1u;
    dispatch[2] = 1u;
}
