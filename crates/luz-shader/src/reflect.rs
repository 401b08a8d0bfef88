//! Reflection: the resource bindings of a module and the byte layout of its uniform blocks, as
//! naga's layouter and the struct member offsets of the IR give them.
//!
//! The render crate's upload structs are tested against this, byte for byte.

use naga::common::wgsl::TypeContext;
use naga::proc::Layouter;
use serde::Serialize;

use crate::front::combined::SplitSampler;

/// The bindings and block layouts of one compiled permutation.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Reflection {
    pub bindings: Vec<Binding>,
}

/// One resource binding: `layout(set = group, binding = binding)`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Binding {
    pub group: u32,
    pub binding: u32,
    /// The GLSL instance name (`lights`), or the block name if the block has none.
    pub variable: String,
    /// `uniform`, `storage` or `handle` (textures and samplers).
    pub space: &'static str,
    /// The block's type name (`Lights`).
    pub type_name: String,
    pub size: u32,
    pub align: u32,
    /// Every field, nested ones and array elements included, in offset order of declaration (a
    /// runtime-sized array with its first [`RUNTIME_ARRAY_ELEMENTS`] elements).
    pub fields: Vec<Field>,
    /// The GLSL name of the combined image sampler (`sampler2D albedoMap`) this texture or
    /// sampler was split from, when it was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub combined: Option<String>,
}

/// One field of a block, by its path from the block (`plights[1].attenuation`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Field {
    pub path: String,
    /// The field's type in WGSL notation (`vec3<f32>`).
    #[serde(rename = "type")]
    pub ty: String,
    pub offset: u32,
    pub size: u32,
    pub align: u32,
}

impl Reflection {
    pub fn of(module: &naga::Module) -> Result<Reflection, String> {
        let mut layouter = Layouter::default();
        layouter
            .update(module.to_ctx())
            .map_err(|e| format!("naga's layouter failed: {e}"))?;
        let ctx = module.to_ctx();
        let mut bindings = Vec::new();
        for (_, var) in module.global_variables.iter() {
            let Some(rb) = &var.binding else { continue };
            let space = match var.space {
                naga::AddressSpace::Uniform => "uniform",
                naga::AddressSpace::Storage { .. } => "storage",
                naga::AddressSpace::Handle => "handle",
                _ => "other",
            };
            let ty = &module.types[var.ty];
            let layout = layouter[var.ty];
            let mut fields = Vec::new();
            flatten(module, &layouter, &ctx, var.ty, "", 0, &mut fields);
            bindings.push(Binding {
                group: rb.group,
                binding: rb.binding,
                variable: var
                    .name
                    .clone()
                    .or_else(|| ty.name.clone())
                    .unwrap_or_default(),
                space,
                type_name: ty
                    .name
                    .clone()
                    .unwrap_or_else(|| ctx.type_to_string(var.ty)),
                size: layout.size,
                align: layout.alignment.round_up(1),
                fields,
                combined: None,
            });
        }
        bindings.sort_by_key(|b| (b.group, b.binding));
        Ok(Reflection { bindings })
    }

    /// Marks the texture and the sampler of each combined image sampler in `split` with the
    /// combined sampler's name.
    pub fn with_split(mut self, split: &[SplitSampler]) -> Reflection {
        for s in split {
            for b in &mut self.bindings {
                if b.group == s.group && [s.texture_binding, s.sampler_binding].contains(&b.binding)
                {
                    b.combined = Some(s.name.clone());
                }
            }
        }
        self
    }

    /// The binding at `(group, binding)`.
    pub fn binding(&self, group: u32, binding: u32) -> Option<&Binding> {
        self.bindings
            .iter()
            .find(|b| b.group == group && b.binding == binding)
    }

    /// A readable table of every binding and field, as `--reflect` prints it.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        for b in &self.bindings {
            // An unnamed variable (glslang's `gl_DefaultUniformBlock` of an OpenGL shader's
            // loose uniforms) is shown by its type alone.
            let variable = if b.variable.is_empty() {
                String::new()
            } else {
                format!(" {}", b.variable)
            };
            out.push_str(&format!(
                "set {} binding {}: {}{variable} ({}), size {}, align {}\n",
                b.group, b.binding, b.space, b.type_name, b.size, b.align
            ));
            if let Some(name) = &b.combined {
                out.push_str(&format!(
                    "  split from the combined image sampler `{name}`\n"
                ));
            }
            for f in &b.fields {
                out.push_str(&format!(
                    "  {:>5}  {:<36} {:<20} size {:>4}  align {:>2}\n",
                    f.offset, f.path, f.ty, f.size, f.align
                ));
            }
        }
        out
    }
}

impl Binding {
    pub fn field(&self, path: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.path == path)
    }
}

/// How many elements of a runtime-sized array [`Binding::fields`] lists.
pub const RUNTIME_ARRAY_ELEMENTS: u32 = 2;

fn flatten(
    module: &naga::Module,
    layouter: &Layouter,
    ctx: &naga::proc::GlobalCtx<'_>,
    ty: naga::Handle<naga::Type>,
    prefix: &str,
    base: u32,
    out: &mut Vec<Field>,
) {
    match &module.types[ty].inner {
        naga::TypeInner::Struct { members, .. } => {
            for m in members {
                let name = m.name.clone().unwrap_or_else(|| "?".into());
                let path = if prefix.is_empty() {
                    name
                } else {
                    format!("{prefix}.{name}")
                };
                push(layouter, ctx, m.ty, &path, base + m.offset, out);
                flatten(module, layouter, ctx, m.ty, &path, base + m.offset, out);
            }
        }
        naga::TypeInner::Array {
            base: element,
            size,
            stride,
        } => {
            // A runtime-sized array (a storage buffer's `cases[]`) is listed with its first two
            // elements, so that its stride shows.
            let count = match size {
                naga::ArraySize::Constant(count) => count.get(),
                naga::ArraySize::Dynamic => RUNTIME_ARRAY_ELEMENTS,
                naga::ArraySize::Pending(_) => 0,
            };
            for i in 0..count {
                let path = format!("{prefix}[{i}]");
                push(layouter, ctx, *element, &path, base + i * stride, out);
                flatten(
                    module,
                    layouter,
                    ctx,
                    *element,
                    &path,
                    base + i * stride,
                    out,
                );
            }
        }
        _ => {}
    }
}

fn push(
    layouter: &Layouter,
    ctx: &naga::proc::GlobalCtx<'_>,
    ty: naga::Handle<naga::Type>,
    path: &str,
    offset: u32,
    out: &mut Vec<Field>,
) {
    let layout = layouter[ty];
    out.push(Field {
        path: path.to_string(),
        ty: ctx.type_to_string(ty),
        offset,
        size: layout.size,
        align: layout.alignment.round_up(1),
    });
}
