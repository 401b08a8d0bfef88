//! A fragment shader's textures, samplers and uniform blocks bound as a list says, drawn over a
//! small target and read back: what shows which binding a shader sampled, on any backend.
//!
//! Every texture layer is [`TEXELS`]×[`TEXELS`] texels, every sampler filters to the nearest
//! texel, and the target is [`SIZE`]×[`SIZE`] `Rgba8Unorm` pixels covered by one triangle, so
//! that each pixel reads known texels. [`resources`] derives the list from a module's
//! [`Reflection`]; the texels of each binding are the caller's.

use std::borrow::Cow;

use luz_render::Gpu;
use luz_shader::Reflection;
use luz_shader::reflect::Binding;

/// The texels a row and a column of every texture layer.
pub const TEXELS: u32 = 2;
/// The target's pixels a row and a column.
pub const SIZE: u32 = 4;

/// One `Rgba8Unorm` layer, row by row from the top.
pub type Texels = [[u8; 4]; (TEXELS * TEXELS) as usize];
/// One depth layer in [0, 1], row by row from the top (a `Depth32Float` texture).
pub type Depths = [f32; (TEXELS * TEXELS) as usize];
/// A read-back target, row by row from the top.
pub type Pixels = Vec<[u8; 4]>;

/// How a texture is viewed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// `texture_2d<f32>` (`sampler2D`'s image).
    D2,
    /// `texture_2d_array<f32>` (`sampler2DArray`'s image).
    D2Array,
}

/// The resource bound at one binding, with its contents.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// An `Rgba8Unorm` texture of one layer per element (one for [`View::D2`]).
    Texture { view: View, layers: Vec<Texels> },
    /// A one-layer `Depth32Float` texture (`texture_depth_2d`, `sampler2DShadow`'s image).
    Depth(Depths),
    /// A nearest-filter sampler with this address mode on every axis.
    Sampler(wgpu::AddressMode),
    /// A nearest-filter comparison sampler (`sampler_comparison`), clamped to the edge.
    ComparisonSampler(wgpu::CompareFunction),
    /// A uniform buffer with these bytes.
    Uniform(Vec<u8>),
}

/// One entry of a bind group: `@group(group) @binding(binding)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Resource {
    pub group: u32,
    pub binding: u32,
    pub kind: Kind,
}

/// What a shader declares at a binding: the [`Kind`] it must be given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Declared {
    Texture(View),
    Depth,
    Sampler,
    ComparisonSampler,
    Uniform { size: u32 },
}

impl Kind {
    /// What the kind binds as.
    pub fn declared(&self) -> Declared {
        match self {
            Kind::Texture { view, .. } => Declared::Texture(*view),
            Kind::Depth(_) => Declared::Depth,
            Kind::Sampler(_) => Declared::Sampler,
            Kind::ComparisonSampler(_) => Declared::ComparisonSampler,
            Kind::Uniform(bytes) => Declared::Uniform {
                size: u32::try_from(bytes.len()).unwrap_or(u32::MAX),
            },
        }
    }
}

/// What a reflected binding declares. The reflection has no typed kind of resource: a handle's
/// is read from its WGSL type name (`texture_2d<f32>`), which naga gives unnamed types.
pub fn declared(b: &Binding) -> Result<Declared, String> {
    let at = || format!("group {} binding {} ({})", b.group, b.binding, b.variable);
    match (b.space, b.type_name.as_str()) {
        ("uniform", _) => Ok(Declared::Uniform { size: b.size }),
        ("handle", "texture_2d<f32>") => Ok(Declared::Texture(View::D2)),
        ("handle", "texture_2d_array<f32>") => Ok(Declared::Texture(View::D2Array)),
        ("handle", "texture_depth_2d") => Ok(Declared::Depth),
        ("handle", "sampler") => Ok(Declared::Sampler),
        ("handle", "sampler_comparison") => Ok(Declared::ComparisonSampler),
        (space, ty) => Err(format!("{}: {space} {ty} is not drawn here", at())),
    }
}

/// The resources of every binding `reflection` lists, each one's contents from `supply`
/// (given the binding and what it declares); a kind that does not fit its declaration is an
/// error.
pub fn resources(
    reflection: &Reflection,
    mut supply: impl FnMut(&Binding, Declared) -> Kind,
) -> Result<Vec<Resource>, String> {
    let mut out = Vec::new();
    for b in &reflection.bindings {
        let wanted = declared(b)?;
        let kind = supply(b, wanted);
        let given = kind.declared();
        // A uniform block may be given more bytes than the shader reads, never fewer.
        let fits = match (wanted, given) {
            (Declared::Uniform { size: w }, Declared::Uniform { size: g }) => g >= w,
            (w, g) => w == g,
        };
        if !fits {
            return Err(format!(
                "group {} binding {} ({}) declares {wanted:?} and was given {given:?}",
                b.group, b.binding, b.variable
            ));
        }
        out.push(Resource {
            group: b.group,
            binding: b.binding,
            kind,
        });
    }
    Ok(out)
}

/// A vertex shader (`main`) that covers the target with one triangle, no vertex buffer, and
/// passes `@location(0) uv: vec2<f32>`: (0, 0) at the top left corner of the target, (1, 1) at
/// the bottom right, so pixel (x, y) has uv ((x + 0.5) / SIZE, (y + 0.5) / SIZE).
pub fn fullscreen_vertex() -> naga::Module {
    let source = "
struct Out {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

@vertex
fn main(@builtin(vertex_index) i: u32) -> Out {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return Out(vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0), uv);
}
";
    wgsl(source)
}

/// A module parsed from WGSL, its errors shown against the source.
pub fn wgsl(source: &str) -> naga::Module {
    naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)))
}

/// Draws `fragment` (its one fragment entry point) over the target, after `vertex` (its one
/// vertex entry point, drawn with three vertices and no vertex buffer: [`fullscreen_vertex`]
/// or the caller's), with `resources` bound (visible to both stages), and reads the
/// [`SIZE`]×[`SIZE`] pixels back. wgpu's validation errors are returned, not panicked on.
pub fn draw(
    gpu: &Gpu,
    vertex: naga::Module,
    fragment: naga::Module,
    resources: &[Resource],
) -> Result<Pixels, String> {
    let vs_entry = entry_point(&vertex, naga::ShaderStage::Vertex)?;
    let fs_entry = entry_point(&fragment, naga::ShaderStage::Fragment)?;
    let device = &gpu.device;
    let target = scoped(gpu, "creating the target and the resources", || {
        let groups = bind_groups(gpu, resources);
        (create_target(device), groups)
    })?;
    let ((target, readback), groups) = target;
    let pipeline = scoped(gpu, "creating the pipeline", || {
        let module = |label: &str, module: naga::Module| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Naga(Cow::Owned(module)),
            })
        };
        let (vs, fs) = (module("vertex", vertex), module("fragment", fragment));
        let layouts: Vec<_> = groups.iter().map(|g| g.as_ref().map(|g| &g.0)).collect();
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("sampling"),
            bind_group_layouts: &layouts,
            immediate_size: 0,
        });
        pipeline(device, &layout, (&vs, &vs_entry), (&fs, &fs_entry))
    })?;
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let view = target.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("sampling"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        for (index, group) in groups.iter().enumerate() {
            if let Some((_, group)) = group {
                pass.set_bind_group(index as u32, group, &[]);
            }
        }
        pass.draw(0..3, 0..1);
    }
    read_back(gpu, encoder, &target, &readback)
}

/// The name of the one entry point of `stage` in `module`.
fn entry_point(module: &naga::Module, stage: naga::ShaderStage) -> Result<String, String> {
    let mut of_stage = module.entry_points.iter().filter(|e| e.stage == stage);
    match (of_stage.next(), of_stage.next()) {
        (Some(e), None) => Ok(e.name.clone()),
        (None, _) => Err(format!("the module has no {stage:?} entry point")),
        (Some(_), Some(_)) => Err(format!("the module has several {stage:?} entry points")),
    }
}

/// Runs `work` inside wgpu's error scopes; their first error is returned, named by `stage`.
/// The internal errors' scope matters: that is how wgpu's GL backend reports a shader it
/// cannot translate (an image used with two samplers), and with no scope it panics.
fn scoped<T>(gpu: &Gpu, stage: &str, work: impl FnOnce() -> T) -> Result<T, String> {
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
        Some(e) => Err(format!("{stage}: {e}")),
        None => Ok(value),
    }
}

/// Per group index up to the highest one used: its layout and bind group, `None` for a group
/// no resource is in.
type Groups = Vec<Option<(wgpu::BindGroupLayout, wgpu::BindGroup)>>;

/// The layouts and bind groups of `resources`, their textures uploaded.
fn bind_groups(gpu: &Gpu, resources: &[Resource]) -> Groups {
    let count = resources.iter().map(|r| r.group + 1).max().unwrap_or(0);
    (0..count)
        .map(|group| {
            let in_group: Vec<&Resource> = resources.iter().filter(|r| r.group == group).collect();
            (!in_group.is_empty()).then(|| bind_group(gpu, group, &in_group))
        })
        .collect()
}

/// A resource created: what a bind group entry points at.
enum Created {
    View(wgpu::TextureView),
    Sampler(wgpu::Sampler),
    Buffer(wgpu::Buffer),
}

fn bind_group(
    gpu: &Gpu,
    group: u32,
    resources: &[&Resource],
) -> (wgpu::BindGroupLayout, wgpu::BindGroup) {
    let device = &gpu.device;
    let layout_entries: Vec<_> = resources
        .iter()
        .map(|r| wgpu::BindGroupLayoutEntry {
            binding: r.binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: binding_type(&r.kind),
            count: None,
        })
        .collect();
    let label = format!("group {group}");
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(&label),
        entries: &layout_entries,
    });
    let created: Vec<Created> = resources.iter().map(|r| create(gpu, &r.kind)).collect();
    let entries: Vec<_> = resources
        .iter()
        .zip(&created)
        .map(|(r, c)| wgpu::BindGroupEntry {
            binding: r.binding,
            resource: match c {
                Created::View(v) => wgpu::BindingResource::TextureView(v),
                Created::Sampler(s) => wgpu::BindingResource::Sampler(s),
                Created::Buffer(b) => b.as_entire_binding(),
            },
        })
        .collect();
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(&label),
        layout: &layout,
        entries: &entries,
    });
    (layout, bind_group)
}

fn binding_type(kind: &Kind) -> wgpu::BindingType {
    let texture = |sample_type, view_dimension| wgpu::BindingType::Texture {
        sample_type,
        view_dimension,
        multisampled: false,
    };
    match kind {
        Kind::Texture { view, .. } => texture(
            wgpu::TextureSampleType::Float { filterable: true },
            view_dimension(*view),
        ),
        Kind::Depth(_) => texture(
            wgpu::TextureSampleType::Depth,
            wgpu::TextureViewDimension::D2,
        ),
        Kind::Sampler(_) => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        Kind::ComparisonSampler(_) => {
            wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison)
        }
        Kind::Uniform(_) => wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
    }
}

fn view_dimension(view: View) -> wgpu::TextureViewDimension {
    match view {
        View::D2 => wgpu::TextureViewDimension::D2,
        View::D2Array => wgpu::TextureViewDimension::D2Array,
    }
}

/// The texture (uploaded), sampler or buffer of `kind`.
fn create(gpu: &Gpu, kind: &Kind) -> Created {
    let sampler = |address: wgpu::AddressMode, compare| {
        Created::Sampler(gpu.device.create_sampler(&wgpu::SamplerDescriptor {
            address_mode_u: address,
            address_mode_v: address,
            address_mode_w: address,
            mag_filter: wgpu::FilterMode::Nearest,
            min_filter: wgpu::FilterMode::Nearest,
            mipmap_filter: wgpu::MipmapFilterMode::Nearest,
            compare,
            ..Default::default()
        }))
    };
    match kind {
        Kind::Texture { view, layers } => {
            let bytes: Vec<u8> = layers.iter().flatten().flatten().copied().collect();
            let format = wgpu::TextureFormat::Rgba8Unorm;
            Created::View(texture(gpu, format, *view, layers.len() as u32, &bytes))
        }
        Kind::Depth(depths) => Created::View(depth_texture(gpu, depths)),
        Kind::Sampler(address) => sampler(*address, None),
        Kind::ComparisonSampler(compare) => sampler(wgpu::AddressMode::ClampToEdge, Some(*compare)),
        Kind::Uniform(bytes) => {
            let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("uniform"),
                size: bytes.len() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            gpu.queue.write_buffer(&buffer, 0, bytes);
            Created::Buffer(buffer)
        }
    }
}

/// A [`TEXELS`]×[`TEXELS`] texture of `layers` layers with `bytes` uploaded, and its view.
fn texture(
    gpu: &Gpu,
    format: wgpu::TextureFormat,
    view: View,
    layers: u32,
    bytes: &[u8],
) -> wgpu::TextureView {
    let size = wgpu::Extent3d {
        width: TEXELS,
        height: TEXELS,
        depth_or_array_layers: layers,
    };
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("texels"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let texel_bytes = format
        .block_copy_size(None)
        .expect("a format with one block size");
    gpu.queue.write_texture(
        texture.as_image_copy(),
        bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(TEXELS * texel_bytes),
            rows_per_image: Some(TEXELS),
        },
        size,
    );
    texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(view_dimension(view)),
        ..Default::default()
    })
}

/// A [`TEXELS`]×[`TEXELS`] `Depth32Float` texture holding `depths`, and its view. The depths
/// are drawn, one quad a texel at the texel's depth: wgpu's GL backend cannot copy into a depth
/// texture (it lacks the downlevel flag `DEPTH_TEXTURE_AND_BUFFER_COPIES`).
fn depth_texture(gpu: &Gpu, depths: &Depths) -> wgpu::TextureView {
    const SHADERS: &str = "
@vertex
fn vertex(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return vec4<f32>(position, 1.0);
}

@fragment
fn fragment() {}
";
    let device = &gpu.device;
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("depths"),
        size: wgpu::Extent3d {
            width: TEXELS,
            height: TEXELS,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Depth32Float,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    // Two triangles over each texel, in clip space (y up, the top row first).
    let side = 2.0 / TEXELS as f32;
    let mut vertices: Vec<[f32; 3]> = Vec::new();
    for (i, depth) in depths.iter().enumerate() {
        let (x, y) = ((i as u32 % TEXELS) as f32, (i as u32 / TEXELS) as f32);
        let (left, top) = (-1.0 + x * side, 1.0 - y * side);
        let (right, bottom) = (left + side, top - side);
        for (px, py) in [(left, top), (left, bottom), (right, top)]
            .into_iter()
            .chain([(right, top), (left, bottom), (right, bottom)])
        {
            vertices.push([px, py, *depth]);
        }
    }
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("depth quads"),
        size: std::mem::size_of_val(vertices.as_slice()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    gpu.queue
        .write_buffer(&buffer, 0, bytemuck::cast_slice(&vertices));
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("depths"),
        source: wgpu::ShaderSource::Naga(Cow::Owned(wgsl(SHADERS))),
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("depths"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vertex"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<[f32; 3]>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3],
            })],
        },
        primitive: Default::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: wgpu::TextureFormat::Depth32Float,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fragment"),
            compilation_options: Default::default(),
            targets: &[],
        }),
        multiview_mask: None,
        cache: None,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("depths"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_vertex_buffer(0, buffer.slice(..));
        pass.draw(0..vertices.len() as u32, 0..1);
    }
    gpu.queue.submit([encoder.finish()]);
    view
}

/// The `Rgba8Unorm` target and the buffer it is copied to.
fn create_target(device: &wgpu::Device) -> (wgpu::Texture, wgpu::Buffer) {
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("target"),
        size: wgpu::Extent3d {
            width: SIZE,
            height: SIZE,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(luz_render::render::padded_bytes_per_row(SIZE * 4) * SIZE),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    (target, readback)
}

fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    (vs, vs_entry): (&wgpu::ShaderModule, &str),
    (fs, fs_entry): (&wgpu::ShaderModule, &str),
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("sampling"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: vs,
            entry_point: Some(vs_entry),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: fs,
            entry_point: Some(fs_entry),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: wgpu::TextureFormat::Rgba8Unorm,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Submits `encoder` with the copy of `target` into `readback`, and the pixels without the
/// rows' padding.
fn read_back(
    gpu: &Gpu,
    mut encoder: wgpu::CommandEncoder,
    target: &wgpu::Texture,
    readback: &wgpu::Buffer,
) -> Result<Pixels, String> {
    let padded = luz_render::render::padded_bytes_per_row(SIZE * 4);
    encoder.copy_texture_to_buffer(
        target.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(SIZE),
            },
        },
        target.size(),
    );
    scoped(gpu, "drawing", || gpu.queue.submit([encoder.finish()]))?;
    let slice = readback.slice(..);
    let (send, receive) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = send.send(r);
    });
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| format!("waiting for the draw: {e}"))?;
    receive
        .recv()
        .map_err(|e| format!("the map callback was dropped: {e}"))?
        .map_err(|e| format!("mapping the pixels: {e}"))?;
    let pixels = {
        let view = slice
            .get_mapped_range()
            .map_err(|e| format!("reading the pixels: {e}"))?;
        view.chunks_exact(padded as usize)
            .flat_map(|row| row[..(SIZE * 4) as usize].chunks_exact(4))
            .map(|p| [p[0], p[1], p[2], p[3]])
            .collect()
    };
    readback.unmap();
    Ok(pixels)
}
