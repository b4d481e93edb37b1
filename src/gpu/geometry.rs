//! How a stage's work is cut into invocations, by the kind of adapter.
//!
//! A CPU adapter (lavapipe, SwiftShader) runs each invocation's lanes on a
//! few cores, so it wants few, long invocations that keep sums in registers
//! down a tall strip: the strip walks were tuned there (about four thousand
//! invocations at 1080p). A GPU has tens of thousands of lanes to fill, so
//! it gets shorter, narrower strips: more invocations, each repeating a
//! little more of the rows around its strip. Each strip walk declares its
//! shape for both (`StripGeometry` in `stages/mod.rs`); the context picks
//! one for its adapter.

/// The dispatch shapes a detector builds its strip walks with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Geometry {
    /// Few, long invocations: for adapters that run shaders on the CPU.
    Cpu,
    /// Many short ones: for discrete, integrated and virtual GPUs.
    Gpu,
}

impl Geometry {
    /// Both, in a fixed order (for tests and sweeps).
    pub const ALL: [Geometry; 2] = [Geometry::Cpu, Geometry::Gpu];

    /// The geometry for an adapter of this type: [`Cpu`](Self::Cpu) for a
    /// CPU adapter, [`Gpu`](Self::Gpu) for every other (an adapter of
    /// unknown type is treated as a GPU).
    pub fn for_device_type(device_type: wgpu::DeviceType) -> Geometry {
        match device_type {
            wgpu::DeviceType::Cpu => Geometry::Cpu,
            _ => Geometry::Gpu,
        }
    }

    /// `cpu` or `gpu`, as reports and the throughput sweep print it.
    pub fn name(self) -> &'static str {
        match self {
            Geometry::Cpu => "cpu",
            Geometry::Gpu => "gpu",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Geometry;

    #[test]
    fn cpu_adapters_get_the_cpu_geometry_and_every_other_the_gpu_one() {
        use wgpu::DeviceType::*;
        assert_eq!(Geometry::for_device_type(Cpu), Geometry::Cpu);
        for other in [DiscreteGpu, IntegratedGpu, VirtualGpu, Other] {
            assert_eq!(Geometry::for_device_type(other), Geometry::Gpu, "{other:?}");
        }
    }
}
