//! Sampler parameters made comparison samplers where the function compares with them
//! ([`comparison_parameters`]): `float pcf(sampler2DShadow map, vec4 coord)`, split, passes
//! the sampler half as a parameter. SPIR-V has one sampler type, and naga's SPIR-V front end
//! tells a comparison sampler from the others by how it is used: it marks the global that a
//! call passes, but leaves the parameter a plain sampler, which its validator then refuses in
//! the function ("Comparison sampling mismatch").

use naga::{Expression, Handle, Module, Statement, Type, TypeInner};

/// Each sampler argument of a function of `module` that an image sample with a depth reference
/// in it uses, or that it passes to such an argument of another function, given the type of a
/// comparison sampler; whether there was one.
pub fn comparison_parameters(module: &mut Module) -> bool {
    let mut compared: Vec<(Handle<naga::Function>, u32)> = Vec::new();
    for (h, f) in module.functions.iter() {
        for (_, e) in f.expressions.iter() {
            if let Expression::ImageSample {
                sampler,
                depth_ref: Some(_),
                ..
            } = *e
                && let Expression::FunctionArgument(i) = f.expressions[sampler]
                && !compared.contains(&(h, i))
            {
                compared.push((h, i));
            }
        }
    }
    // A function passing its own argument on to a compared one compares with it too; each
    // round adds one level of calls, and there are no more levels than functions.
    for _ in 0..module.functions.len() {
        let before = compared.len();
        for (h, f) in module.functions.iter() {
            visit_calls(&f.body, &mut |callee, arguments| {
                for (k, a) in arguments.iter().enumerate() {
                    if let Expression::FunctionArgument(i) = f.expressions[*a]
                        && compared.contains(&(callee, k as u32))
                        && !compared.contains(&(h, i))
                    {
                        compared.push((h, i));
                    }
                }
            });
        }
        if compared.len() == before {
            break;
        }
    }
    if compared.is_empty() {
        return false;
    }
    let comparison = module.types.insert(
        Type {
            name: None,
            inner: TypeInner::Sampler { comparison: true },
        },
        naga::Span::UNDEFINED,
    );
    let mut any = false;
    for (h, i) in compared {
        let argument = &mut module.functions[h].arguments[i as usize];
        if matches!(
            module.types[argument.ty].inner,
            TypeInner::Sampler { comparison: false }
        ) {
            argument.ty = comparison;
            any = true;
        }
    }
    any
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
