//! How the stages that walk a list (gate, select, refine, hysteresis) are
//! dispatched: in workgroups of [`LIST_GROUP`] invocations, as many as the
//! list needs (`list_dispatch.wgsl`, and its twin
//! `reference::list_dispatch`).

/// Invocations per workgroup of a stage that walks a list, and the unit in
/// which `list_dispatch` counts its workgroups.
pub const LIST_GROUP: u32 = 64;
