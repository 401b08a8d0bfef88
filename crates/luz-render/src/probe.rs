//! The lighting probe: `shaders/probe.comp` runs `shadeFragment` — the very function the
//! fragment shader calls — on the adapter at chosen view-space positions and normals, so that
//! the GPU's f32 lighting can be held against the f64 reference at inputs a rendered image
//! rarely hits exactly (a light on the surface, R·V = 0 with shininess 0, a cone's edge).
//!
//! [`functions`] evaluates each function of `lighting.glsl` on its own, in the compute and
//! the fragment stage, on the inputs of each function's input struct: what luz-probe (`cargo
//! xtask probe`) measures.

pub mod functions;

use std::borrow::Cow;

use encase::ShaderType;
use glam::DVec3;
use luz_model::gpu::{Vec3f, storage_bytes, v3};
use luz_scene::{Fog, Material, ViewLights};
use luz_shader::{Compiled, ShaderSet};
use wgpu::util::DeviceExt;

use crate::error::RenderError;
use crate::gpu::Gpu;
use crate::render::scope::{map_for_reading, scoped};
use crate::render::shaders::compile_builtin;
use crate::uniforms::{MaterialUniform, lights_bytes};

/// The probe's entry point among the built-in shaders.
pub const PROBE_SHADER: &str = "probe.comp";
/// `layout(local_size_x = …)` of the probe.
const WORKGROUP_SIZE: u32 = 64;

/// One input: a view-space position and unit normal, and the material there.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeCase {
    pub position: DVec3,
    pub normal: DVec3,
    pub material: Material,
}

/// `struct ProbeCase` of `probe.comp` (layout derived by encase, std430 in the storage buffer).
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct ProbeCaseUniform {
    pub position: Vec3f,
    pub normal: Vec3f,
    pub material: MaterialUniform,
}

impl ProbeCaseUniform {
    pub fn of(case: &ProbeCase) -> ProbeCaseUniform {
        ProbeCaseUniform {
            position: v3(case.position),
            normal: v3(case.normal),
            material: MaterialUniform::of(&case.material),
        }
    }
}

/// The bytes of the probe's `Cases` storage buffer: its runtime-sized array of cases.
pub fn cases_bytes(cases: &[ProbeCase]) -> Vec<u8> {
    let cases: Vec<ProbeCaseUniform> = cases.iter().map(ProbeCaseUniform::of).collect();
    storage_bytes(&cases)
}

/// The GPU objects of one probe run.
struct ProbeRun {
    pipeline: wgpu::ComputePipeline,
    bind_groups: [wgpu::BindGroup; 2],
    results: wgpu::Buffer,
    readback: wgpu::Buffer,
    size: u64,
}

/// Runs `shadeFragment` on the adapter for every case, with the lights (in view space),
/// ambient light and fog given; returns the f32 colours, one per case.
pub fn run_probe(
    gpu: &Gpu,
    ambient: DVec3,
    lights: &ViewLights,
    fog: Option<&Fog>,
    cases: &[ProbeCase],
) -> Result<Vec<[f32; 3]>, RenderError> {
    let config = lights.config(fog.is_some());
    let compiled = compile_builtin(&ShaderSet::builtin(), PROBE_SHADER, config)?;
    if cases.is_empty() {
        return Ok(Vec::new());
    }
    let run = scoped(gpu, "setting up the probe", || {
        set_up(gpu, compiled, &lights_bytes(ambient, lights, fog), cases)
    })?;
    scoped(gpu, "running the probe", || {
        dispatch(gpu, &run, cases.len())
    })?;
    read_back(gpu, &run)
}

/// The pipeline, the lights, the cases and the result buffers.
fn set_up(gpu: &Gpu, compiled: Compiled, lights: &[u8], cases: &[ProbeCase]) -> ProbeRun {
    let device = &gpu.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(PROBE_SHADER),
        source: wgpu::ShaderSource::Naga(Cow::Owned(compiled.module)),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("probe"),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let lights = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("probe lights"),
        contents: lights,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let inputs = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("probe cases"),
        contents: &cases_bytes(cases),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = (cases.len() * std::mem::size_of::<[f32; 4]>()) as u64;
    let buffer = |label: &str, usage: wgpu::BufferUsages| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage,
            mapped_at_creation: false,
        })
    };
    let results = buffer(
        "probe results",
        wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
    );
    let readback = buffer(
        "probe readback",
        wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
    );
    let group = |index: u32, entries: &[wgpu::BindGroupEntry<'_>]| {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("probe"),
            layout: &pipeline.get_bind_group_layout(index),
            entries,
        })
    };
    let bind_groups = [
        group(0, &[entry(1, &lights)]),
        group(1, &[entry(0, &inputs), entry(1, &results)]),
    ];
    ProbeRun {
        pipeline,
        bind_groups,
        results,
        readback,
        size,
    }
}

/// Binds all of `buffer` at `binding`.
fn entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}

/// One dispatch over `n` cases, and the copy of the results to the readback buffer.
fn dispatch(gpu: &Gpu, run: &ProbeRun, n: usize) {
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("probe"),
        });
    {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("probe"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&run.pipeline);
        for (i, group) in run.bind_groups.iter().enumerate() {
            pass.set_bind_group(i as u32, group, &[]);
        }
        pass.dispatch_workgroups((n as u32).div_ceil(WORKGROUP_SIZE), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&run.results, 0, &run.readback, 0, run.size);
    gpu.queue.submit([encoder.finish()]);
}

/// The colours, read back.
fn read_back(gpu: &Gpu, run: &ProbeRun) -> Result<Vec<[f32; 3]>, RenderError> {
    let slice = run.readback.slice(..);
    map_for_reading(
        gpu,
        &slice,
        "waiting for the probe",
        "reading the probe back",
    )?;
    let out = {
        let view = slice.get_mapped_range().map_err(|e| RenderError::Gpu {
            stage: "reading the probe back",
            source: e.into(),
        })?;
        bytemuck::cast_slice::<u8, [f32; 4]>(&view)
            .iter()
            .map(|c| [c[0], c[1], c[2]])
            .collect()
    };
    run.readback.unmap();
    Ok(out)
}
