//! f64 twin of `shaders/list_dispatch.wgsl`: the workgroups of a stage that
//! walks a list, from the list's length.

use crate::shared::lists::LIST_GROUP;

/// Twin of `shaders/list_dispatch.wgsl`: the workgroups, of [`LIST_GROUP`]
/// invocations, that a stage walking a list of `count` entries is
/// dispatched with, at most `max_groups` (the stage strides over the rest).
pub fn list_dispatch(count: u32, max_groups: u32) -> [u32; 3] {
    [count.div_ceil(LIST_GROUP).min(max_groups), 1, 1]
}
