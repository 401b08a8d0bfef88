//! The buffer layouts a SPIR-V module declares (member offsets, array and matrix strides of
//! every uniform, storage and push-constant block), so that naga's SPIR-V can be held against
//! glslangValidator's for the same GLSL. naga's GLSL front end has its own std140 and std430
//! layouter; where it disagrees with glslang (a std140 struct member not rounded up to 16:
//! `struct S { float a; }; ... { S s; float b; }` put `b` at 4, glslang at 16), naga's SPIR-V
//! reads other bytes than the GLSL says, and spirv-val, which checks each module on its own,
//! cannot see it.

use std::collections::HashMap;

use rspirv::dr::{Instruction, Operand};
use rspirv::spirv::{Decoration, Op, StorageClass};

use crate::message::LayoutDifference;

/// One buffer of a module: what binds it, its name, and its layout flattened in declaration
/// order: (member path, what, value), e.g. (`b.w`, "a stride of", 16).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Buffer {
    pub key: BufferKey,
    pub name: String,
    pub layout: Vec<(String, &'static str, u32)>,
}

/// What binds a buffer: its descriptor set and binding, or the push-constant block.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BufferKey {
    Binding { set: u32, binding: u32 },
    PushConstant,
}

/// The buffers of a SPIR-V module; empty when rspirv cannot read it.
pub fn buffers(words: &[u32]) -> Vec<Buffer> {
    let Ok(module) = rspirv::dr::load_words(words) else {
        return Vec::new();
    };
    let (names, member_names) = debug_names(&module);
    let (decorations, member_decorations) = decorations_of(&module);
    let types: HashMap<u32, &Instruction> = module
        .types_global_values
        .iter()
        .filter_map(|i| Some((i.result_id?, i)))
        .collect();
    let walker = Walker {
        types: &types,
        member_names: &member_names,
        decorations: &decorations,
        member_decorations: &member_decorations,
    };
    let mut out = Vec::new();
    for inst in &module.types_global_values {
        let (Op::Variable, Some(id), Some(pointer)) =
            (inst.class.opcode, inst.result_id, inst.result_type)
        else {
            continue;
        };
        let Some(Operand::StorageClass(class)) = inst.operands.first() else {
            continue;
        };
        let key = match class {
            StorageClass::PushConstant => BufferKey::PushConstant,
            StorageClass::Uniform | StorageClass::StorageBuffer => {
                match (
                    decorations.get(&(id, Decoration::DescriptorSet)),
                    decorations.get(&(id, Decoration::Binding)),
                ) {
                    (Some(&set), Some(&binding)) => BufferKey::Binding { set, binding },
                    _ => continue,
                }
            }
            _ => continue,
        };
        let Some(pointee) = types
            .get(&pointer)
            .and_then(|p| match p.operands.as_slice() {
                [Operand::StorageClass(_), Operand::IdRef(t)] => Some(*t),
                _ => None,
            })
        else {
            continue;
        };
        let pointee = without_naga_wrapper(pointee, &types, &names, &member_decorations);
        let name = names.get(&id).cloned().unwrap_or_default();
        let mut layout = Vec::new();
        walker.walk(
            pointee,
            if name.is_empty() { "buffer" } else { &name },
            &mut layout,
            0,
        );
        out.push(Buffer { key, name, layout });
    }
    out
}

/// The names (`OpName`) and member names (`OpMemberName`) of a module's ids.
fn debug_names(module: &rspirv::dr::Module) -> (HashMap<u32, String>, HashMap<(u32, u32), String>) {
    let mut names: HashMap<u32, String> = HashMap::new();
    let mut member_names: HashMap<(u32, u32), String> = HashMap::new();
    for inst in &module.debug_names {
        match (inst.class.opcode, inst.operands.as_slice()) {
            (Op::Name, [Operand::IdRef(id), Operand::LiteralString(s)]) => {
                names.insert(*id, s.clone());
            }
            (
                Op::MemberName,
                [
                    Operand::IdRef(id),
                    Operand::LiteralBit32(m),
                    Operand::LiteralString(s),
                ],
            ) => {
                member_names.insert((*id, *m), s.clone());
            }
            _ => {}
        }
    }
    (names, member_names)
}

/// The decorations (`OpDecorate`) and member decorations (`OpMemberDecorate`) of a module's
/// ids, with their literal.
#[allow(clippy::type_complexity)]
fn decorations_of(
    module: &rspirv::dr::Module,
) -> (
    HashMap<(u32, Decoration), u32>,
    HashMap<(u32, u32, Decoration), u32>,
) {
    let mut decorations: HashMap<(u32, Decoration), u32> = HashMap::new();
    let mut member_decorations: HashMap<(u32, u32, Decoration), u32> = HashMap::new();
    for inst in &module.annotations {
        match (inst.class.opcode, inst.operands.as_slice()) {
            (Op::Decorate, [Operand::IdRef(id), Operand::Decoration(d), rest @ ..]) => {
                decorations.insert((*id, *d), literal(rest));
            }
            (
                Op::MemberDecorate,
                [
                    Operand::IdRef(id),
                    Operand::LiteralBit32(m),
                    Operand::Decoration(d),
                    rest @ ..,
                ],
            ) => {
                member_decorations.insert((*id, *m, *d), literal(rest));
            }
            _ => {}
        }
    }
    (decorations, member_decorations)
}

/// The struct a buffer's type `pointee` lays out: naga wraps a block that is not a struct of
/// its own in an unnamed struct of one member (glslang does not), and the wrapper is not part
/// of the layout.
fn without_naga_wrapper(
    mut pointee: u32,
    types: &HashMap<u32, &Instruction>,
    names: &HashMap<u32, String>,
    member_decorations: &HashMap<(u32, u32, Decoration), u32>,
) -> u32 {
    while let Some(inner) = types
        .get(&pointee)
        .and_then(|t| match t.operands.as_slice() {
            [Operand::IdRef(member)]
                if t.class.opcode == Op::TypeStruct
                    && !names.contains_key(&pointee)
                    && member_decorations.get(&(pointee, 0, Decoration::Offset)) == Some(&0) =>
            {
                Some(*member)
            }
            _ => None,
        })
    {
        if types.get(&inner).map(|t| t.class.opcode) != Some(Op::TypeStruct) {
            break;
        }
        pointee = inner;
    }
    pointee
}

/// The first difference between naga's and glslang's layout of the same buffer, if their
/// layouts have the same shape (the same members and arrays) and differ in a value. Buffers of
/// another shape are not compared: the two front ends may declare them differently.
pub fn first_difference(naga: &Buffer, glslang: &Buffer) -> Option<LayoutDifference> {
    if naga.layout.len() != glslang.layout.len()
        || naga
            .layout
            .iter()
            .zip(&glslang.layout)
            .any(|(a, b)| a.1 != b.1)
    {
        return None;
    }
    naga.layout
        .iter()
        .zip(&glslang.layout)
        .find(|(a, b)| a.2 != b.2)
        .map(|(a, b)| LayoutDifference {
            path: a.0.clone(),
            what: a.1,
            naga: a.2,
            glslang: b.2,
        })
}

fn literal(operands: &[Operand]) -> u32 {
    match operands.first() {
        Some(Operand::LiteralBit32(v)) => *v,
        _ => 0,
    }
}

struct Walker<'a> {
    types: &'a HashMap<u32, &'a Instruction>,
    member_names: &'a HashMap<(u32, u32), String>,
    decorations: &'a HashMap<(u32, Decoration), u32>,
    member_decorations: &'a HashMap<(u32, u32, Decoration), u32>,
}

impl Walker<'_> {
    /// Appends the layout of type `ty`, named `path`, to `out`. `depth` stops a malformed
    /// module's cycle (a block's real nesting is bounded by the source's bracket bound).
    fn walk(&self, ty: u32, path: &str, out: &mut Vec<(String, &'static str, u32)>, depth: u32) {
        if depth > 64 {
            return;
        }
        let Some(inst) = self.types.get(&ty) else {
            return;
        };
        match inst.class.opcode {
            Op::TypeStruct => {
                for (m, operand) in inst.operands.iter().enumerate() {
                    let Operand::IdRef(member_ty) = operand else {
                        continue;
                    };
                    let m = m as u32;
                    let name = self
                        .member_names
                        .get(&(ty, m))
                        .cloned()
                        .unwrap_or_else(|| m.to_string());
                    let member = format!("{path}.{name}");
                    if let Some(&offset) = self.member_decorations.get(&(ty, m, Decoration::Offset))
                    {
                        out.push((member.clone(), "an offset of", offset));
                    }
                    if let Some(&stride) =
                        self.member_decorations
                            .get(&(ty, m, Decoration::MatrixStride))
                    {
                        out.push((member.clone(), "a matrix stride of", stride));
                    }
                    self.walk(*member_ty, &member, out, depth + 1);
                }
            }
            Op::TypeArray | Op::TypeRuntimeArray => {
                if let Some(&stride) = self.decorations.get(&(ty, Decoration::ArrayStride)) {
                    out.push((path.to_string(), "a stride of", stride));
                }
                if let Some(Operand::IdRef(element)) = inst.operands.first() {
                    self.walk(*element, &format!("{path}[]"), out, depth + 1);
                }
            }
            _ => {}
        }
    }
}
