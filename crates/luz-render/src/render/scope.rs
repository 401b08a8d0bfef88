//! The two ways a GPU operation is waited on and its errors caught: a buffer mapped for
//! reading, and work inside wgpu's error scopes.

use crate::error::{GpuErrorSource, RenderError};
use crate::gpu::Gpu;

/// Maps `slice` for reading and waits until it is mapped. `waiting` and `reading` name the two
/// stages in errors ("waiting for the frame", "reading the frame back").
pub(crate) fn map_for_reading(
    gpu: &Gpu,
    slice: &wgpu::BufferSlice<'_>,
    waiting: &'static str,
    reading: &'static str,
) -> Result<(), RenderError> {
    let (send, receive) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = send.send(r);
    });
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Gpu {
            stage: waiting,
            source: e.into(),
        })?;
    let read_error = |source: GpuErrorSource| RenderError::Gpu {
        stage: reading,
        source,
    };
    match receive.recv() {
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => Err(read_error(e.into())),
        Err(_) => Err(read_error("the map callback was dropped".into())),
    }
}

/// Runs `work` inside validation, out-of-memory and internal error scopes (wgpu's GL backend
/// reports a pipeline it cannot link, a texture read through two samplers, as internal); their
/// first error becomes a [`RenderError::Gpu`] for `stage`.
pub(crate) fn scoped<T>(
    gpu: &Gpu,
    stage: &'static str,
    work: impl FnOnce() -> T,
) -> Result<T, RenderError> {
    let internal = gpu.device.push_error_scope(wgpu::ErrorFilter::Internal);
    let oom = gpu.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let value = work();
    let errors = [
        pollster::block_on(validation.pop()),
        pollster::block_on(oom.pop()),
        pollster::block_on(internal.pop()),
    ];
    match errors.into_iter().flatten().next() {
        Some(e) => Err(RenderError::Gpu {
            stage,
            source: e.into(),
        }),
        None => Ok(value),
    }
}
