//! WGSL out: naga's WGSL writer, and the read-back of what it wrote (naga's WGSL front end and
//! validator), with every buffer's layout held across the round trip.

use std::ops::Range;

use naga::valid::{Capabilities, ModuleInfo};

use crate::back::writer::{Emitted, Writer, Writing, cannot_express, expressible, too_much_text};
use crate::diagnostic::{Cause, Diagnostic, error_chain, error_with_cause, locate_in};
use crate::failure::Failure;
use crate::front;
use crate::front::naga_glsl::declaration;
use crate::limits::WGSL_MAX_BRACE_NESTING;
use crate::message::{Message, Unexpressible, WgslLayoutDifference};
use crate::nesting::Nesting;
use crate::target::{Target, WGSL_CAPABILITIES};
use crate::valid::validator;

/// The WGSL target's writer: naga's WGSL, read back.
pub struct Wgsl;

impl Writer for Wgsl {
    fn target(&self) -> Target {
        Target::Wgsl
    }

    fn write(
        &self,
        w: &Writing<'_>,
        unsupported: &mut Vec<Diagnostic>,
    ) -> Result<Option<Emitted>, Failure> {
        if let Some(why) = too_nested_for_wgsl(&w.nesting).or_else(|| too_much_text(&w.nesting)) {
            unsupported.push(cannot_express(Target::Wgsl, why));
            return Ok(None);
        }
        let name = format!(
            "{} [{}].wgsl (emitted)",
            w.set.display_path(&w.permutation.shader),
            w.permutation.name
        );
        // Where a global is declared in the user's file: its span on naga's GLSL path; the
        // module of a glslang path holds SPIR-V spans, so there it is the line that chose the
        // path.
        let place_global = |h: naga::Handle<naga::GlobalVariable>, d: Diagnostic| match w
            .front
            .path_line(w.set, w.expanded)
        {
            None => d.at(declaration(w.set, w.expanded, w.module, Some(h))),
            Some(_) => front::place_on_module(w.front, w.set, w.expanded, d),
        };
        let checked = write_wgsl(w.module, w.info)
            .and_then(|wgsl| read_back_wgsl(&name, &wgsl, w.module, &place_global).map(|()| wgsl));
        match checked {
            Ok(wgsl) => Ok(Some(Emitted::Text(wgsl))),
            Err(f) => expressible(f, unsupported),
        }
    }
}

/// naga's WGSL of a validated module.
pub fn write_wgsl(module: &naga::Module, info: &ModuleInfo) -> Result<String, Failure> {
    use naga::back::wgsl::Error;
    naga::back::wgsl::write_string(module, info, naga::back::wgsl::WriterFlags::empty()).map_err(
        |e| {
            Failure::many(vec![match e {
                // A built-in is what naga's `TryToWgsl for BuiltIn` calls a "builtin value";
                // the value is its IR name, `gl_` + which is its GLSL name (`gl_PointSize`).
                Error::Unsupported {
                    kind: "builtin value",
                    ref value,
                } => cannot_express(Target::Wgsl, Unexpressible::Naga(e.to_string()))
                    .because(Cause::UnsupportedBuiltin(format!("gl_{value}"))),
                Error::Unsupported { .. } | Error::UnsupportedRelationalFunction(_) => {
                    cannot_express(Target::Wgsl, Unexpressible::Naga(e.to_string()))
                }
                _ => Diagnostic::error(Message::WriterFailed {
                    target: Target::Wgsl,
                    naga: e.to_string(),
                }),
            }])
        },
    )
}

/// Why WGSL cannot take a module nested past its brace limit, if it is.
pub fn too_nested_for_wgsl(nesting: &Nesting) -> Option<Unexpressible> {
    (nesting.max_depth + 1 > WGSL_MAX_BRACE_NESTING).then_some(Unexpressible::BraceLimit {
        depth: Some(nesting.max_depth + 1),
    })
}

/// Read-back: the emitted WGSL through naga's WGSL front end and the validator again. Its
/// diagnostics point into the emitted text, which the failure carries as `name`. A buffer whose
/// layout the WGSL does not keep ([`lost_layouts`]) is [`Code::TargetUnsupported`], placed by
/// `place` at the buffer's declaration in `original`, the module that was written.
pub fn read_back_wgsl(
    name: &str,
    wgsl: &str,
    original: &naga::Module,
    place: &dyn Fn(naga::Handle<naga::GlobalVariable>, Diagnostic) -> Diagnostic,
) -> Result<(), Failure> {
    let with_text = |d: Diagnostic| {
        let mut f = Failure::many(vec![d]);
        f.sources.insert_emitted(Target::Wgsl, name, wgsl);
        f
    };
    let reparsed = naga::front::wgsl::parse_str(wgsl).map_err(|e| {
        // naga's WGSL front end stops at its own limits: what WGSL (as naga reads it) cannot
        // take, not a broken round trip. Its parse errors carry no kind, only their message.
        if e.message().contains("internal WGSL front end error") {
            return Failure::one(cannot_express(Target::Wgsl, Unexpressible::RecursionLimit));
        }
        if e.message().contains("brace nesting limit reached") {
            return Failure::one(cannot_express(
                Target::Wgsl,
                Unexpressible::BraceLimit { depth: None },
            ));
        }
        let mut d = Diagnostic::error(Message::WgslReparse {
            naga: e.message().to_string(),
        });
        for (span, label) in e.labels() {
            if let Some(range) = span.to_range() {
                d = d.with_label(locate_in(name, wgsl, range), label.to_string());
            }
        }
        with_text(d)
    })?;
    // Every buffer whose layout the WGSL changed, before the validator stops at the first one
    // WGSL's rules refuse (and one they allow is a silent change of the layout).
    let lost = lost_layouts(original, &reparsed);
    if !lost.is_empty() {
        return Err(Failure::many(
            lost.into_iter()
                .map(|(h, why)| place(h, cannot_express(Target::Wgsl, why)))
                .collect(),
        ));
    }
    validator(WGSL_CAPABILITIES)
        .validate(&reparsed)
        .map(drop)
        .map_err(|e| {
            // Valid with every capability: it is what WGSL lacks, not a broken round trip.
            if validator(Capabilities::all()).validate(&reparsed).is_ok() {
                let cause = error_chain(e.as_inner())
                    .pop()
                    .unwrap_or_else(|| e.as_inner().to_string());
                return Failure::one(cannot_express(
                    Target::Wgsl,
                    Unexpressible::Capability { naga: cause },
                ));
            }
            // The cause, not only naga's outermost "Global variable [2] 'u' is invalid".
            let mut d = Diagnostic::error(Message::WgslRevalidate {
                naga: error_with_cause(e.as_inner()),
            })
            .with_note(
                "the module validated before it was written as WGSL, with the same layouts: a bug in naga's WGSL round trip, or a rule of WGSL its writer does not meet",
            );
            if let Some(range) = first_span(e.spans().map(|(s, _)| s.to_range())) {
                d = d.at(locate_in(name, wgsl, range));
            }
            with_text(d)
        })
}

/// The buffers (uniform, storage, push-constant globals) of `original` whose layout `written`,
/// the module read back from its WGSL, does not keep, each with the first difference. naga's
/// WGSL writer writes an array as `array<T, N>` (WGSL has no stride attribute) and a struct by
/// its members, so a stride or offset the GLSL gave otherwise (std140's 16 for a `float` array)
/// comes back as WGSL's own: in a uniform block WGSL's rules then refuse it, in a storage
/// buffer they allow it, and the WGSL reads other bytes than the shader does.
pub fn lost_layouts(
    original: &naga::Module,
    written: &naga::Module,
) -> Vec<(naga::Handle<naga::GlobalVariable>, Unexpressible)> {
    use naga::AddressSpace as Space;
    let (mut lo, mut lw) = (
        naga::proc::Layouter::default(),
        naga::proc::Layouter::default(),
    );
    if lo.update(original.to_ctx()).is_err() || lw.update(written.to_ctx()).is_err() {
        return Vec::new();
    }
    let is_buffer =
        |s: Space| matches!(s, Space::Uniform | Space::Storage { .. } | Space::Immediate);
    let same_space = |a: Space, b: Space| std::mem::discriminant(&a) == std::mem::discriminant(&b);
    let mut out = Vec::new();
    for (h, g) in original.global_variables.iter() {
        if !is_buffer(g.space) {
            continue;
        }
        let Some((_, w)) = written
            .global_variables
            .iter()
            .find(|(_, w)| same_space(w.space, g.space) && w.binding == g.binding)
        else {
            continue;
        };
        // naga names a global after its instance, else its block; glslang's SPIR-V may name
        // neither (OpenGL's loose uniforms: an empty name).
        let named = |n: &Option<String>| n.clone().filter(|n| !n.is_empty());
        let (instance, block) = (named(&g.name), named(&original.types[g.ty].name));
        let shown = match (&instance, &block) {
            (Some(n), _) => format!("`{n}`"),
            (None, Some(block)) => format!("the block `{block}`"),
            (None, None) => "the buffer".to_string(),
        };
        let root = instance.or(block).unwrap_or_else(|| "buffer".to_string());
        let sides = Sides {
            original,
            written,
            lo: &lo,
            lw: &lw,
        };
        if let Some(diff) = sides.first_difference(g.ty, w.ty, &root) {
            // naga lays a push-constant block out by std140, where Vulkan GLSL's default is
            // std430: then it is naga's module that differs from the shader, not the WGSL.
            out.push((
                h,
                Unexpressible::Layout {
                    buffer: shown,
                    diff,
                    push: matches!(g.space, Space::Immediate),
                },
            ));
        }
    }
    out
}

/// The two modules of [`lost_layouts`] and their layouts.
struct Sides<'a> {
    original: &'a naga::Module,
    written: &'a naga::Module,
    lo: &'a naga::proc::Layouter,
    lw: &'a naga::proc::Layouter,
}

impl Sides<'_> {
    /// The first place where type `a` of the original and `b` of the written module are laid
    /// out differently, named by `path` (`weights.w`). Iterative over arrays, recursive over
    /// struct members (a block's nesting is bounded by the source's bracket bound).
    fn first_difference(
        &self,
        a: naga::Handle<naga::Type>,
        b: naga::Handle<naga::Type>,
        path: &str,
    ) -> Option<WgslLayoutDifference> {
        use naga::TypeInner as T;
        match (&self.original.types[a].inner, &self.written.types[b].inner) {
            (T::Struct { members: ma, .. }, T::Struct { members: mb, .. })
                if ma.len() == mb.len() =>
            {
                for (x, y) in ma.iter().zip(mb) {
                    let member = format!("{path}.{}", x.name.as_deref().unwrap_or("?"));
                    if x.offset != y.offset {
                        return Some(WgslLayoutDifference::Offset {
                            member,
                            naga: x.offset,
                            wgsl: y.offset,
                        });
                    }
                    if let Some(d) = self.first_difference(x.ty, y.ty, &member) {
                        return Some(d);
                    }
                }
            }
            (
                T::Array {
                    base: ba,
                    stride: sa,
                    ..
                },
                T::Array {
                    base: bb,
                    stride: sb,
                    ..
                },
            ) => {
                if sa != sb {
                    return Some(WgslLayoutDifference::Stride {
                        path: path.to_string(),
                        naga: *sa,
                        wgsl: *sb,
                    });
                }
                if let Some(d) = self.first_difference(*ba, *bb, &format!("{path}[]")) {
                    return Some(d);
                }
            }
            _ => {}
        }
        let (x, y) = (self.lo[a].size, self.lw[b].size);
        (x != y).then(|| WgslLayoutDifference::Size {
            path: path.to_string(),
            naga: x,
            wgsl: y,
        })
    }
}

/// The first span that has a range (where a re-validation error is shown).
fn first_span(spans: impl IntoIterator<Item = Option<Range<usize>>>) -> Option<Range<usize>> {
    spans.into_iter().flatten().next()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_span_with_a_range_is_taken() {
        assert_eq!(first_span([None, Some(3..4), Some(1..2)]), Some(3..4));
        assert_eq!(first_span([None, None]), None);
    }
}
