//! [`Timings`]: where the time of a render went.

use std::fmt;
use std::time::Duration;

/// Where the time of a render went.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timings {
    /// Instance, adapter and device ([`crate::Gpu::startup_time`]), when the caller opened it.
    pub adapter: Option<Duration>,
    /// The shader crate compiling the permutation (GLSL → naga, validated, emitted, re-read).
    pub compile: Duration,
    /// Whether the compile ran on another thread during the adapter start-up
    /// ([`super::Shaders::spawn`]): then it is not part of [`Timings::total`].
    pub compile_overlapped: bool,
    /// wgpu creating the shader modules and the pipeline.
    pub pipeline: Duration,
    /// Meshes and uniforms built and uploaded.
    pub upload: Duration,
    /// The frame: command encoding, submit, the GPU's work and the readback.
    pub frame: Duration,
    /// Encoding the image file, when it was written.
    pub encode: Option<Duration>,
    /// Writing the file (atomically), when it was written.
    pub write: Option<Duration>,
}

impl Timings {
    /// The sum of every part (the compile left out when it overlapped the start-up).
    pub fn total(&self) -> Duration {
        let compile = if self.compile_overlapped {
            Duration::ZERO
        } else {
            self.compile
        };
        self.adapter.unwrap_or_default()
            + compile
            + self.pipeline
            + self.upload
            + self.frame
            + self.encode.unwrap_or_default()
            + self.write.unwrap_or_default()
    }
}

fn ms(d: Duration) -> String {
    format!("{:.1} ms", d.as_secs_f64() * 1e3)
}

impl fmt::Display for Timings {
    /// `adapter 29.6 ms, shaders 4.1 ms (during the start-up), pipeline 6.5 ms, upload 0.3 ms,
    /// frame 10.2 ms, encoding 3.3 ms, write 0.8 ms (total 50.7 ms)`
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        if let Some(a) = self.adapter {
            parts.push(format!("adapter {}", ms(a)));
        }
        if self.compile_overlapped {
            parts.push(format!(
                "shaders {} (during the start-up)",
                ms(self.compile)
            ));
        } else {
            parts.push(format!("shaders {}", ms(self.compile)));
        }
        parts.push(format!("pipeline {}", ms(self.pipeline)));
        parts.push(format!("upload {}", ms(self.upload)));
        parts.push(format!("frame {}", ms(self.frame)));
        if let Some(e) = self.encode {
            parts.push(format!("encoding {}", ms(e)));
        }
        if let Some(w) = self.write {
            parts.push(format!("write {}", ms(w)));
        }
        write!(f, "{} (total {})", parts.join(", "), ms(self.total()))
    }
}
