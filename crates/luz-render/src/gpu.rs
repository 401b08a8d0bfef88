//! The adapter and device: which one, how it was chosen, and what it can hold.
//!
//! Choice, in order:
//! 1. `--adapter NAME` ([`GpuOptions::adapter`]): the first adapter whose name contains NAME,
//!    case-insensitively;
//! 2. else `WGPU_ADAPTER_NAME`, with the same semantics as
//!    `wgpu::util::initialize_adapter_from_env` (lower-cased substring of the name, first match in
//!    wgpu's enumeration order) — but an error instead of a panic when nothing matches;
//! 3. else the first adapter on which a device opens, non-CPU adapters before CPU ones
//!    (lavapipe is fine) and wgpu's enumeration order (Vulkan first) otherwise.
//!
//! The backends are `--backend vulkan|gl` ([`GpuOptions::backend`]) when it is given, else
//! `WGPU_BACKEND` when it is set (`wgpu::Backends::from_env`): the command line wins, as
//! `--adapter` wins over `WGPU_ADAPTER_NAME`. When neither is, the primary backends (Vulkan,
//! Metal, DX12) are tried first and GL only when they have no adapter that fits: starting GL's
//! EGL costs about 10 ms on every run, which is a sixth of the whole render of the default scene.

use std::fmt;
use std::str::FromStr;
use std::time::{Duration, Instant};

use luz_scene::SceneLimits;

use crate::error::{GL_INSTALL_HINT, INSTALL_HINT, RenderError};
use crate::uniforms;

/// A backend that `--backend` names: the two that run on a machine without a GPU (Mesa's
/// lavapipe on Vulkan, llvmpipe on OpenGL ES through EGL).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Backend {
    /// Vulkan (lavapipe without a GPU).
    Vulkan,
    /// OpenGL ES through EGL (llvmpipe without a GPU); wgpu runs naga's GLSL output there.
    Gl,
}

impl Backend {
    /// Every backend, in the order `--backend all` renders them.
    pub const ALL: [Backend; 2] = [Backend::Vulkan, Backend::Gl];

    /// `vulkan`, `gl`: as `--backend` and `WGPU_BACKEND` spell it.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Vulkan => "vulkan",
            Backend::Gl => "gl",
        }
    }

    /// wgpu's flag for it.
    pub fn backends(self) -> wgpu::Backends {
        match self {
            Backend::Vulkan => wgpu::Backends::VULKAN,
            Backend::Gl => wgpu::Backends::GL,
        }
    }

    /// The backend of an adapter wgpu reports, when it is one of ours.
    pub fn of(backend: wgpu::Backend) -> Option<Backend> {
        match backend {
            wgpu::Backend::Vulkan => Some(Backend::Vulkan),
            wgpu::Backend::Gl => Some(Backend::Gl),
            _ => None,
        }
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Backend {
    type Err = String;

    fn from_str(s: &str) -> Result<Backend, String> {
        Backend::ALL
            .into_iter()
            .find(|b| b.name() == s)
            .ok_or_else(|| format!("unknown backend `{s}`: the backends are vulkan and gl"))
    }
}

/// How to choose the adapter.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GpuOptions {
    /// `--backend`: the one backend to use; wins over `backends`.
    pub backend: Option<Backend>,
    /// `WGPU_BACKEND`: the backends to enumerate; `None` (and no `backend`) = primary backends
    /// first, then GL.
    pub backends: Option<wgpu::Backends>,
    /// `--adapter NAME`: a case-insensitive part of the adapter's name.
    pub adapter: Option<String>,
    /// `WGPU_ADAPTER_NAME`, used when `adapter` is `None`.
    pub adapter_from_env: Option<String>,
}

impl GpuOptions {
    /// Options from the environment (`WGPU_BACKEND`, `WGPU_ADAPTER_NAME`) and `--adapter`.
    pub fn from_env(adapter: Option<&str>) -> GpuOptions {
        GpuOptions {
            backend: None,
            backends: wgpu::Backends::from_env(),
            adapter: adapter.map(str::to_string),
            adapter_from_env: std::env::var("WGPU_ADAPTER_NAME")
                .ok()
                .filter(|s| !s.is_empty()),
        }
    }

    /// The same options with `--backend` (which wins over `WGPU_BACKEND`).
    pub fn with_backend(self, backend: Option<Backend>) -> GpuOptions {
        GpuOptions { backend, ..self }
    }

    /// The backends to enumerate, and what chose them (`None`: luz's default order).
    fn chosen_backends(&self) -> Option<(wgpu::Backends, &'static str)> {
        match (self.backend, self.backends) {
            (Some(b), _) => Some((b.backends(), "--backend")),
            (None, Some(b)) => Some((b, "WGPU_BACKEND")),
            (None, None) => None,
        }
    }
}

/// The adapter in use, for printing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AdapterSummary {
    /// `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub name: String,
    /// `vulkan`, `gl`, ...
    pub backend: wgpu::Backend,
    /// `Cpu`, `DiscreteGpu`, ...
    pub device_type: wgpu::DeviceType,
    /// The driver's name and version, when the backend reports them (may be empty).
    pub driver: String,
}

impl AdapterSummary {
    fn of(info: &wgpu::AdapterInfo) -> AdapterSummary {
        let driver = match (info.driver.is_empty(), info.driver_info.is_empty()) {
            (false, false) => format!("{} {}", info.driver, info.driver_info),
            (false, true) => info.driver.clone(),
            (true, false) => info.driver_info.clone(),
            (true, true) => String::new(),
        };
        AdapterSummary {
            name: info.name.clone(),
            backend: info.backend,
            device_type: info.device_type,
            driver,
        }
    }

    /// The device type as a reader would say it.
    pub fn device_type_name(&self) -> &'static str {
        match self.device_type {
            wgpu::DeviceType::DiscreteGpu => "discrete GPU",
            wgpu::DeviceType::IntegratedGpu => "integrated GPU",
            wgpu::DeviceType::VirtualGpu => "virtual GPU",
            wgpu::DeviceType::Cpu => "CPU",
            wgpu::DeviceType::Other => "other",
        }
    }
}

impl fmt::Display for AdapterSummary {
    /// `llvmpipe (LLVM 15.0.6, 256 bits), vulkan, CPU`
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}, {}, {}",
            self.name,
            self.backend,
            self.device_type_name()
        )
    }
}

/// An open device on the chosen adapter, with its queue.
#[derive(Debug)]
pub struct Gpu {
    /// Kept alive for the device's lifetime.
    _instance: wgpu::Instance,
    adapter: wgpu::Adapter,
    /// The device (with the adapter's own limits, not wgpu's defaults).
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    summary: AdapterSummary,
    startup: Duration,
}

impl Gpu {
    /// Opens a device: `adapter` is `--adapter NAME`; the rest comes from the environment
    /// (see the module docs).
    pub fn new(adapter: Option<&str>) -> Result<Gpu, RenderError> {
        Gpu::with_options(&GpuOptions::from_env(adapter))
    }

    /// Opens a device as `options` say.
    pub fn with_options(options: &GpuOptions) -> Result<Gpu, RenderError> {
        let start = Instant::now();
        let chosen = options.chosen_backends();
        if chosen.is_some_and(|(b, _)| b.is_empty()) {
            let value = std::env::var("WGPU_BACKEND").unwrap_or_default();
            return Err(RenderError::UnknownBackend(value));
        }
        let wanted = options
            .adapter
            .as_deref()
            .map(|n| ("--adapter", n))
            .or(options
                .adapter_from_env
                .as_deref()
                .map(|n| ("WGPU_ADAPTER_NAME", n)));
        // One instance per group of backends, in the order they are tried.
        let groups = match chosen {
            Some((b, _)) => vec![b],
            None => vec![wgpu::Backends::PRIMARY, wgpu::Backends::SECONDARY],
        };
        let mut tried = wgpu::Backends::empty();
        let mut available = Vec::new();
        let mut failures = Vec::new();
        for backends in groups {
            tried |= backends;
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            desc.backends = backends;
            let instance = wgpu::Instance::new(desc);
            let mut adapters = pollster::block_on(instance.enumerate_adapters(backends));
            available.extend(
                adapters
                    .iter()
                    .map(|a| AdapterSummary::of(&a.get_info()).to_string()),
            );
            match wanted {
                Some((_, name)) => {
                    let name = name.to_lowercase();
                    adapters.retain(|a| a.get_info().name.to_lowercase().contains(&name));
                    adapters.truncate(1);
                }
                // Stable: wgpu's order within a device type.
                None => adapters.sort_by_key(|a| type_rank(a.get_info().device_type)),
            }
            for adapter in adapters {
                match open(&adapter) {
                    Ok((device, queue)) => {
                        let summary = AdapterSummary::of(&adapter.get_info());
                        return Ok(Gpu {
                            _instance: instance,
                            adapter,
                            device,
                            queue,
                            summary,
                            startup: start.elapsed(),
                        });
                    }
                    Err(e) => {
                        failures.push(format!("{}: {e}", AdapterSummary::of(&adapter.get_info())))
                    }
                }
            }
        }
        if !failures.is_empty() {
            return Err(RenderError::Device { failures });
        }
        match wanted {
            Some((what, name)) if !available.is_empty() => Err(RenderError::AdapterNotFound {
                wanted: name.to_string(),
                what,
                available,
            }),
            _ => Err(RenderError::NoAdapter {
                backends: backend_names(tried),
                chosen_by: chosen.map(|(_, by)| by),
                hint: install_hint(tried),
            }),
        }
    }

    /// Opens a device on `backend` only (as `--backend` does), whatever the environment says of
    /// the backends; `WGPU_ADAPTER_NAME` still applies.
    pub fn on_backend(backend: Backend) -> Result<Gpu, RenderError> {
        Gpu::with_options(&GpuOptions::from_env(None).with_backend(Some(backend)))
    }

    /// The adapter in use.
    pub fn adapter(&self) -> &AdapterSummary {
        &self.summary
    }

    /// Whether the adapter can render to `format` (its format features allow a render
    /// attachment): wgpu's GL backend on llvmpipe cannot render to `Rgba32Float`.
    pub fn can_render_to(&self, format: crate::render::format::ColorFormat) -> bool {
        self.adapter
            .get_texture_format_features(format.wgpu())
            .allowed_usages
            .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
    }

    /// wgpu's full description of the adapter.
    pub fn adapter_info(&self) -> wgpu::AdapterInfo {
        self.adapter.get_info()
    }

    /// The time [`Gpu::new`] took: instance, enumeration, device.
    pub fn startup_time(&self) -> Duration {
        self.startup
    }

    /// Whether the device has f16 arithmetic in shaders (`SHADER_F16`, requested when the
    /// adapter offers it).
    pub fn has_shader_f16(&self) -> bool {
        self.device.features().contains(wgpu::Features::SHADER_F16)
    }

    /// Whether the device has what the approximation `a` needs beyond every tier's (f16
    /// arithmetic for `half`): the one answer for `render`, which refuses, and `tradeoff`, which
    /// lists what it cannot measure.
    pub fn can_draw(&self, a: luz_model::Approximation) -> bool {
        match a {
            luz_model::Approximation::Half => self.has_shader_f16(),
            luz_model::Approximation::Cull | luz_model::Approximation::BlinnPhong => true,
        }
    }

    /// What a scene may ask of this device: the image size is bounded by
    /// `max_texture_dimension_2d`; the lights by `max_uniform_buffer_binding_size`, each type's
    /// count the most that fits with no light of the other types (and with fog, the worst case).
    /// [`crate::render::check_scene`] also checks that a scene's lights fit all together.
    pub fn scene_limits(&self) -> SceneLimits {
        scene_limits(&self.device.limits())
    }
}

/// [`Gpu::scene_limits`] for given device limits.
pub fn scene_limits(limits: &wgpu::Limits) -> SceneLimits {
    let ubo = usize::try_from(limits.max_uniform_buffer_binding_size).unwrap_or(usize::MAX);
    let room = ubo.saturating_sub(uniforms::LIGHTS_FIXED_BYTES);
    SceneLimits {
        max_dimension: limits.max_texture_dimension_2d,
        max_lights: luz_model::KINDS.map(|k| room / k.gpu_size),
    }
}

/// The optional features luz uses where the adapter has them: GPU timestamps (frame times of
/// `cargo xtask tradeoff`) and f16 arithmetic in shaders (its half-precision row).
pub const OPTIONAL_FEATURES: wgpu::Features =
    wgpu::Features::TIMESTAMP_QUERY.union(wgpu::Features::SHADER_F16);

/// Opens a device with the adapter's own limits (the largest textures and uniform blocks it has)
/// and those of [`OPTIONAL_FEATURES`] it offers.
fn open(adapter: &wgpu::Adapter) -> Result<(wgpu::Device, wgpu::Queue), wgpu::RequestDeviceError> {
    let desc = wgpu::DeviceDescriptor {
        label: Some("luz"),
        required_limits: adapter.limits(),
        required_features: adapter.features() & OPTIONAL_FEATURES,
        ..Default::default()
    };
    pollster::block_on(adapter.request_device(&desc))
}

/// What to install when `tried` found no adapter: OpenGL ES through EGL when only GL was tried,
/// else a Vulkan driver.
fn install_hint(tried: wgpu::Backends) -> &'static str {
    if tried == wgpu::Backends::GL {
        GL_INSTALL_HINT
    } else {
        INSTALL_HINT
    }
}

/// Non-CPU adapters first.
fn type_rank(t: wgpu::DeviceType) -> u8 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    }
}

fn backend_names(b: wgpu::Backends) -> String {
    let names: Vec<&str> = [
        (wgpu::Backends::VULKAN, "vulkan"),
        (wgpu::Backends::METAL, "metal"),
        (wgpu::Backends::DX12, "dx12"),
        (wgpu::Backends::GL, "gl"),
        (wgpu::Backends::BROWSER_WEBGPU, "webgpu"),
    ]
    .into_iter()
    .filter(|(flag, _)| b.contains(*flag))
    .map(|(_, n)| n)
    .collect();
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use luz_model::LightKind;

    #[test]
    fn limits_follow_the_uniform_block_size() {
        let limits = wgpu::Limits {
            max_texture_dimension_2d: 8192,
            max_uniform_buffer_binding_size: 65536,
            ..wgpu::Limits::default()
        };
        let s = scene_limits(&limits);
        assert_eq!(s.max_dimension, 8192);
        // 16 bytes of ambient, 16 of fog, then 48, 32 and 64 bytes a light.
        assert_eq!(s.max(LightKind::Point), (65536 - 32) / 48);
        assert_eq!(s.max(LightKind::Directional), (65536 - 32) / 32);
        assert_eq!(s.max(LightKind::Spot), (65536 - 32) / 64);
    }

    #[test]
    fn the_backend_flag_wins_over_wgpu_backend() {
        let options = GpuOptions {
            backend: Some(Backend::Gl),
            backends: Some(wgpu::Backends::VULKAN),
            adapter: None,
            adapter_from_env: None,
        };
        assert_eq!(
            options.chosen_backends(),
            Some((wgpu::Backends::GL, "--backend"))
        );
        let env_only = options.clone().with_backend(None);
        assert_eq!(
            env_only.chosen_backends(),
            Some((wgpu::Backends::VULKAN, "WGPU_BACKEND"))
        );
        assert_eq!("gl".parse::<Backend>(), Ok(Backend::Gl));
        assert!("metal".parse::<Backend>().is_err());
    }

    #[test]
    fn a_missing_gl_says_to_install_egl_and_mesa() {
        assert!(install_hint(wgpu::Backends::GL).contains("libegl1 libegl-mesa0 libgl1-mesa-dri"));
        assert!(install_hint(wgpu::Backends::VULKAN).contains("mesa-vulkan-drivers"));
        assert!(install_hint(wgpu::Backends::all()).contains("mesa-vulkan-drivers"));
    }

    #[test]
    fn backends_without_adapters_say_what_to_install() {
        let options = GpuOptions {
            backend: None,
            backends: Some(wgpu::Backends::METAL | wgpu::Backends::DX12),
            adapter: None,
            adapter_from_env: None,
        };
        let err = Gpu::with_options(&options).unwrap_err();
        assert!(matches!(err, RenderError::NoAdapter { .. }), "{err}");
        assert_eq!(err.exit_code(), 2);
        let text = err.to_string();
        assert!(
            text.contains("apt-get install -y mesa-vulkan-drivers"),
            "{text}"
        );
        assert!(text.contains("WGPU_BACKEND"), "{text}");
    }
}
