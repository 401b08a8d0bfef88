//! Comparison samplers where SPIR-V cannot say so ([`comparison_samplers`]): SPIR-V has one
//! sampler type, and naga's SPIR-V front end tells a comparison sampler from the others by how
//! it is used. It marks the global a comparison sample uses, and the global a call passes to a
//! function that compares with its parameter; it leaves the parameter itself a plain sampler,
//! which its validator then refuses in the function ("Comparison sampling mismatch"), or at
//! the call when the function only asks the texture's size. And a shadow map's sampler that
//! no sample compares with stays plain, where the GLSL said `sampler2DShadow`.

use naga::{AddressSpace, Expression, Handle, ImageClass, Module, Statement, Type, TypeInner};

use crate::front::combined::SplitSampler;

/// The sampler of each split `sampler2DShadow` (and its kin: the texture is a depth texture)
/// of `split`, and each sampler parameter of a function that compares with it, passes it to
/// such a parameter, or is passed a comparison sampler, given the comparison sampler type;
/// whether there was one.
pub fn comparison_samplers(module: &mut Module, split: &[SplitSampler]) -> bool {
    let shadows = shadow_samplers(module, split);
    let mut compared = compared_parameters(module);
    let comparison = |m: &Module, ty: Handle<Type>| {
        matches!(m.types[ty].inner, TypeInner::Sampler { comparison: true })
    };
    // Along the calls, both ways, until nothing changes: no more rounds than functions.
    for _ in 0..=module.functions.len() {
        let before = compared.len();
        // The entry points call too (their arguments are the stage's inputs, no samplers).
        let callers = module.functions.iter().map(|(h, f)| (Some(h), f));
        let callers = callers.chain(module.entry_points.iter().map(|e| (None, &e.function)));
        for (h, f) in callers {
            visit_calls(&f.body, &mut |callee, arguments| {
                for (k, &a) in arguments.iter().enumerate() {
                    let k = k as u32;
                    match (h, &f.expressions[a]) {
                        (Some(h), &Expression::FunctionArgument(i)) => {
                            if compared.contains(&(callee, k)) && !compared.contains(&(h, i)) {
                                compared.push((h, i));
                            }
                            if compared.contains(&(h, i)) && !compared.contains(&(callee, k)) {
                                compared.push((callee, k));
                            }
                        }
                        (_, &Expression::GlobalVariable(g)) => {
                            let is = shadows.contains(&g)
                                || comparison(module, module.global_variables[g].ty);
                            if is && !compared.contains(&(callee, k)) {
                                compared.push((callee, k));
                            }
                        }
                        _ => {}
                    }
                }
            });
        }
        if compared.len() == before {
            break;
        }
    }
    let plain = |m: &Module, ty: Handle<Type>| {
        matches!(m.types[ty].inner, TypeInner::Sampler { comparison: false })
    };
    let globals: Vec<_> = shadows
        .into_iter()
        .filter(|&g| plain(module, module.global_variables[g].ty))
        .collect();
    let parameters: Vec<_> = compared
        .into_iter()
        .filter(|&(h, i)| plain(module, module.functions[h].arguments[i as usize].ty))
        .collect();
    if globals.is_empty() && parameters.is_empty() {
        return false;
    }
    let ty = module.types.insert(
        Type {
            name: None,
            inner: TypeInner::Sampler { comparison: true },
        },
        naga::Span::UNDEFINED,
    );
    for g in globals {
        module.global_variables[g].ty = ty;
    }
    for (h, i) in parameters {
        module.functions[h].arguments[i as usize].ty = ty;
    }
    true
}

/// The sampler globals of `split` whose texture is a depth texture.
fn shadow_samplers(module: &Module, split: &[SplitSampler]) -> Vec<Handle<naga::GlobalVariable>> {
    let at = |group: u32, binding: u32| {
        module.global_variables.iter().find(|(_, g)| {
            g.space == AddressSpace::Handle
                && g.binding
                    .as_ref()
                    .is_some_and(|b| b.group == group && b.binding == binding)
        })
    };
    split
        .iter()
        .filter_map(|s| {
            let (_, texture) = at(s.group, s.texture_binding)?;
            let depth = matches!(
                module.types[texture.ty].inner,
                TypeInner::Image {
                    class: ImageClass::Depth { .. },
                    ..
                }
            );
            let (sampler, _) = at(s.group, s.sampler_binding)?;
            depth.then_some(sampler)
        })
        .collect()
}

/// Each function argument that an image sample with a depth reference uses as its sampler.
fn compared_parameters(module: &Module) -> Vec<(Handle<naga::Function>, u32)> {
    let mut out = Vec::new();
    for (h, f) in module.functions.iter() {
        for (_, e) in f.expressions.iter() {
            if let Expression::ImageSample {
                sampler,
                depth_ref: Some(_),
                ..
            } = *e
                && let Expression::FunctionArgument(i) = f.expressions[sampler]
                && !out.contains(&(h, i))
            {
                out.push((h, i));
            }
        }
    }
    out
}

/// What [`visit_calls`] calls with each call's callee and arguments.
type OnCall<'a> = &'a mut dyn FnMut(Handle<naga::Function>, &[Handle<Expression>]);

/// `f` on the callee and arguments of each call in `block`, nested blocks included.
fn visit_calls(block: &naga::Block, f: OnCall) {
    for s in block.iter() {
        match s {
            Statement::Call {
                function,
                arguments,
                ..
            } => f(*function, arguments),
            Statement::Block(b) => visit_calls(b, f),
            Statement::If { accept, reject, .. } => {
                visit_calls(accept, f);
                visit_calls(reject, f);
            }
            Statement::Switch { cases, .. } => {
                for c in cases {
                    visit_calls(&c.body, f);
                }
            }
            Statement::Loop {
                body, continuing, ..
            } => {
                visit_calls(body, f);
                visit_calls(continuing, f);
            }
            _ => {}
        }
    }
}
