//! The WGSL sources, one file a stage, compiled into the binary.

pub const DECODE: &str = include_str!("../../shaders/decode.wgsl");
pub const SUBMASK_HORIZONTAL: &str = include_str!("../../shaders/submask_horizontal.wgsl");
pub const SUBMASK_VERTICAL: &str = include_str!("../../shaders/submask_vertical.wgsl");
pub const COMBINE: &str = include_str!("../../shaders/combine.wgsl");
pub const REDUCE_MAX: &str = include_str!("../../shaders/reduce_max.wgsl");
pub const GAUSSIAN: &str = include_str!("../../shaders/gaussian.wgsl");
pub const SOBEL: &str = include_str!("../../shaders/sobel.wgsl");
pub const CANNY_NMS: &str = include_str!("../../shaders/canny_nms.wgsl");
pub const HYSTERESIS: &str = include_str!("../../shaders/hysteresis.wgsl");
pub const GATE: &str = include_str!("../../shaders/gate.wgsl");
pub const SELECT: &str = include_str!("../../shaders/select.wgsl");

/// Every shader with its file name, for validation.
pub const ALL: [(&str, &str); 11] = [
    ("decode.wgsl", DECODE),
    ("submask_horizontal.wgsl", SUBMASK_HORIZONTAL),
    ("submask_vertical.wgsl", SUBMASK_VERTICAL),
    ("combine.wgsl", COMBINE),
    ("reduce_max.wgsl", REDUCE_MAX),
    ("gaussian.wgsl", GAUSSIAN),
    ("sobel.wgsl", SOBEL),
    ("canny_nms.wgsl", CANNY_NMS),
    ("hysteresis.wgsl", HYSTERESIS),
    ("gate.wgsl", GATE),
    ("select.wgsl", SELECT),
];
