//! Constructs of glslang's SPIR-V that naga's SPIR-V front end does not read, or misreads,
//! rewritten to equivalent ones it reads ([`lower`]). Each rewrite keeps what the shader
//! computes, and what an application can still specialize:
//!
//! - a function's `OpUndef` becomes a module-scope `OpUndef` (naga reads that as a zero value;
//!   inside a function it puts the zero value where its validator then refuses it: "can't be
//!   introduced - it's already in scope"). glslang writes one for a function that can end
//!   without a `return`;
//! - `NonReadable` on a buffer (GLSL's `writeonly buffer`) is dropped: naga has no write-only
//!   storage buffer, and a shader that never reads a buffer computes the same with it readable.
//!   A write-only storage image keeps it;
//! - a `readonly buffer`'s members' `NonWritable` is put on the buffer's variable too, where
//!   naga reads it for SPIR-V 1.3's buffers;
//! - an `OpSpecConstantOp` or `OpSpecConstantComposite` that only functions use (`if (dir ==
//!   1)` on a `constant_id`, `ivec2(N) * 2`) is computed by those functions instead, from the
//!   same specialization constants, so the operation still follows them;
//! - `OpCopyLogical` (SPIR-V 1.4's copy between two struct or array types of the same shape,
//!   which glslang writes for `Model m = models[i];`) is copied member by member.

use std::collections::{HashMap, HashSet};

use rspirv::dr::{Function, Instruction, Module, Operand};
use rspirv::spirv::{Decoration, Op, Word};

/// The most members and elements one `OpCopyLogical` is copied as; a larger copy is left to
/// naga, which refuses it as before.
const MAX_COPIED_PARTS: usize = 4096;

/// Every rewrite of this module on `module`; whether any applied.
pub fn lower(module: &mut Module) -> bool {
    let mut bound = module.header.as_ref().map_or(0, |h| h.bound);
    let mut fresh = || {
        bound += 1;
        bound - 1
    };
    let undef = hoist_undef(module);
    let readable = readable_buffers(module);
    let read_only = read_only_buffers(module);
    let spec = spec_constant_ops(module, &mut fresh);
    let copies = copy_logical(module, &mut fresh);
    if let Some(h) = &mut module.header {
        h.bound = bound;
    }
    undef || readable || read_only || spec || copies
}

/// `words` with each `OpExecutionModeId … LocalSizeId X Y Z` whose sizes are constants written
/// as `OpExecutionMode … LocalSize x y z` (what glslang writes for a compute shader from SPIR-V
/// 1.6 on; rspirv cannot load the first, naga reads the second); `None` when there is none.
/// Sizes that are specialization constants are left, and the load then fails as before.
pub fn literal_local_size(words: &[u32]) -> Option<Vec<u32>> {
    const OP_CONSTANT: u32 = 43;
    const OP_EXECUTION_MODE: u32 = 16;
    const OP_EXECUTION_MODE_ID: u32 = 331;
    const LOCAL_SIZE: u32 = 17;
    const LOCAL_SIZE_ID: u32 = 38;
    let instructions = || {
        let mut at = 5;
        std::iter::from_fn(move || {
            let count = (*words.get(at)? >> 16) as usize;
            let inst = words.get(at..at + count.max(1))?;
            let start = at;
            at += count.max(1);
            Some((start, inst))
        })
    };
    let constants: HashMap<u32, u32> = instructions()
        .filter(|(_, i)| i[0] & 0xffff == OP_CONSTANT && i.len() == 4)
        .map(|(_, i)| (i[2], i[3]))
        .collect();
    let mut out: Option<Vec<u32>> = None;
    for (start, i) in instructions() {
        if i[0] & 0xffff != OP_EXECUTION_MODE_ID || i.len() != 6 || i[2] != LOCAL_SIZE_ID {
            continue;
        }
        let sizes: Option<Vec<u32>> = i[3..].iter().map(|id| constants.get(id).copied()).collect();
        if let Some(sizes) = sizes {
            let out = out.get_or_insert_with(|| words.to_vec());
            out[start] = (6 << 16) | OP_EXECUTION_MODE;
            out[start + 2] = LOCAL_SIZE;
            out[start + 3..start + 6].copy_from_slice(&sizes);
        }
    }
    out
}

/// Each `OpUndef` of a function moved to module scope, where its type is already declared.
fn hoist_undef(module: &mut Module) -> bool {
    let mut moved = Vec::new();
    for block in module.functions.iter_mut().flat_map(|f| &mut f.blocks) {
        block.instructions.retain(|inst| {
            let undef = inst.class.opcode == Op::Undef;
            if undef {
                moved.push(inst.clone());
            }
            !undef
        });
    }
    let any = !moved.is_empty();
    module.types_global_values.extend(moved);
    any
}

/// `NonReadable` dropped from every buffer: the decorations of block members, and of
/// variables whose type is a struct (a storage image, whose type is an image, keeps it).
fn readable_buffers(module: &mut Module) -> bool {
    let pointee: HashMap<Word, Word> = module
        .types_global_values
        .iter()
        .filter(|i| i.class.opcode == Op::TypePointer)
        .filter_map(|i| match &i.operands[..] {
            [Operand::StorageClass(_), Operand::IdRef(t)] => Some((i.result_id?, *t)),
            _ => None,
        })
        .collect();
    let structs: HashSet<Word> = module
        .types_global_values
        .iter()
        .filter(|i| i.class.opcode == Op::TypeStruct)
        .filter_map(|i| i.result_id)
        .collect();
    let buffers: HashSet<Word> = module
        .types_global_values
        .iter()
        .filter(|i| i.class.opcode == Op::Variable)
        .filter(|i| {
            let ty = i.result_type.and_then(|p| pointee.get(&p));
            ty.is_some_and(|t| structs.contains(t))
        })
        .filter_map(|i| i.result_id)
        .collect();
    let before = module.annotations.len();
    module.annotations.retain(|a| {
        let non_readable = |o: &Operand| *o == Operand::Decoration(Decoration::NonReadable);
        match (a.class.opcode, &a.operands[..]) {
            (Op::MemberDecorate, [_, _, d]) => !non_readable(d),
            (Op::Decorate, [Operand::IdRef(v), d]) => !(non_readable(d) && buffers.contains(v)),
            _ => true,
        }
    });
    module.annotations.len() != before
}

/// `NonWritable` on each `StorageBuffer` variable whose block has it on every member (GLSL's
/// `readonly buffer` from SPIR-V 1.3 on): naga's SPIR-V front end reads it from the members of
/// a `BufferBlock` (SPIR-V 1.0's buffers) only, and would make the buffer writable.
fn read_only_buffers(module: &mut Module) -> bool {
    let mut non_writable: HashMap<Word, HashSet<u32>> = HashMap::new();
    for a in &module.annotations {
        if let (
            Op::MemberDecorate,
            [
                Operand::IdRef(t),
                Operand::LiteralBit32(m),
                Operand::Decoration(Decoration::NonWritable),
            ],
        ) = (a.class.opcode, &a.operands[..])
        {
            non_writable.entry(*t).or_default().insert(*m);
        }
    }
    let globals = &module.types_global_values;
    let by_id = |id: Word| globals.iter().find(|i| i.result_id == Some(id));
    let read_only_struct = |ty: Word| {
        let members = by_id(ty)
            .filter(|i| i.class.opcode == Op::TypeStruct)?
            .operands
            .len();
        let marked = non_writable.get(&ty)?;
        (members > 0 && (0..members as u32).all(|m| marked.contains(&m))).then_some(())
    };
    let mut variables = Vec::new();
    for v in globals.iter().filter(|i| i.class.opcode == Op::Variable) {
        let pointee = v
            .result_type
            .and_then(by_id)
            .and_then(|p| match &p.operands[..] {
                [
                    Operand::StorageClass(rspirv::spirv::StorageClass::StorageBuffer),
                    Operand::IdRef(t),
                ] => Some(*t),
                _ => None,
            });
        if let (Some(id), Some(t)) = (v.result_id, pointee)
            && read_only_struct(t).is_some()
        {
            variables.push(id);
        }
    }
    let decorated = |id: Word| {
        module.annotations.iter().any(|a| {
            a.operands[..]
                == [
                    Operand::IdRef(id),
                    Operand::Decoration(Decoration::NonWritable),
                ]
        })
    };
    variables.retain(|&v| !decorated(v));
    for &v in &variables {
        module.annotations.push(Instruction::new(
            Op::Decorate,
            None,
            None,
            vec![
                Operand::IdRef(v),
                Operand::Decoration(Decoration::NonWritable),
            ],
        ));
    }
    !variables.is_empty()
}

/// Each `OpSpecConstantOp` and `OpSpecConstantComposite` used only by functions (and by other
/// such operations), and not decorated, computed at the start of each function that uses it:
/// as the instruction it names, and as `OpCompositeConstruct`.
fn spec_constant_ops(module: &mut Module, fresh: &mut dyn FnMut() -> Word) -> bool {
    let globals = &module.types_global_values;
    // What a module-scope instruction other than such an operation uses stays at module
    // scope, and so does what a staying operation uses. The list is in definition order:
    // walked backwards, each instruction's users have been seen before it.
    let mut staying: HashSet<Word> = HashSet::new();
    for inst in module.entry_points.iter().chain(&module.execution_modes) {
        staying.extend(ids(inst));
    }
    // A decorated one (`gl_WorkGroupSize`, a built-in) is the module's.
    for a in &module.annotations {
        staying.extend(a.operands.first().and_then(|o| match o {
            Operand::IdRef(id) => Some(*id),
            _ => None,
        }));
    }
    let mut movable: HashSet<Word> = HashSet::new();
    for inst in globals.iter().rev() {
        let id = inst.result_id.unwrap_or_default();
        let operation = matches!(
            inst.class.opcode,
            Op::SpecConstantOp | Op::SpecConstantComposite
        );
        if operation && !staying.contains(&id) {
            movable.insert(id);
        } else {
            staying.extend(ids(inst));
        }
    }
    if movable.is_empty() {
        return false;
    }
    let ops: Vec<Instruction> = globals
        .iter()
        .filter(|i| i.result_id.is_some_and(|id| movable.contains(&id)))
        .cloned()
        .collect();
    module
        .types_global_values
        .retain(|i| !i.result_id.is_some_and(|id| movable.contains(&id)));
    let named = |i: &Instruction| ids(i).any(|id| movable.contains(&id));
    module.debug_names.retain(|i| !named(i));
    module.annotations.retain(|i| !named(i));
    for function in &mut module.functions {
        compute_in(function, &ops, fresh);
    }
    true
}

/// The operations of `ops` (in definition order) that `function` uses, and those they use,
/// computed after the `OpVariable`s of its first block; its uses renamed to them.
fn compute_in(function: &mut Function, ops: &[Instruction], fresh: &mut dyn FnMut() -> Word) {
    let used: HashSet<Word> = function
        .blocks
        .iter()
        .flat_map(|b| &b.instructions)
        .flat_map(ids)
        .collect();
    let mut needed: HashSet<Word> = HashSet::new();
    for op in ops.iter().rev() {
        let id = op.result_id.unwrap_or_default();
        if used.contains(&id) || needed.contains(&id) {
            needed.insert(id);
            needed.extend(ids(op));
        }
    }
    let mut renamed: HashMap<Word, Word> = HashMap::new();
    let mut computed = Vec::new();
    for op in ops {
        let id = op.result_id.unwrap_or_default();
        if !needed.contains(&id) {
            continue;
        }
        // A composite of specialization constants is built as any composite.
        let (opcode, operands) = match op.operands.first() {
            Some(Operand::LiteralSpecConstantOpInteger(opcode)) => (*opcode, &op.operands[1..]),
            _ if op.class.opcode == Op::SpecConstantComposite => {
                (Op::CompositeConstruct, &op.operands[..])
            }
            _ => continue,
        };
        let new = fresh();
        renamed.insert(id, new);
        let mut operands = operands.to_vec();
        rename(&mut operands, &renamed);
        computed.push(Instruction::new(
            opcode,
            op.result_type,
            Some(new),
            operands,
        ));
    }
    if computed.is_empty() {
        return;
    }
    for inst in function.blocks.iter_mut().flat_map(|b| &mut b.instructions) {
        rename(&mut inst.operands, &renamed);
    }
    if let Some(first) = function.blocks.first_mut() {
        let at = first
            .instructions
            .iter()
            .position(|i| i.class.opcode != Op::Variable)
            .unwrap_or(first.instructions.len());
        first.instructions.splice(at..at, computed);
    }
}

/// Each `OpCopyLogical` replaced by the extraction of its members and elements and their
/// construction as the result's type, recursively; one that would take more than
/// [`MAX_COPIED_PARTS`] instructions, or whose types do not match, is left as it is.
fn copy_logical(module: &mut Module, fresh: &mut dyn FnMut() -> Word) -> bool {
    let has_copy = module
        .functions
        .iter()
        .flat_map(|f| &f.blocks)
        .flat_map(|b| &b.instructions)
        .any(|i| i.class.opcode == Op::CopyLogical);
    if !has_copy {
        return false;
    }
    // Module-scope instructions by id: the types, and the values (a constant struct copied
    // into a buffer) a copy may read.
    let types: HashMap<Word, Instruction> = module
        .types_global_values
        .iter()
        .filter_map(|i| Some((i.result_id?, i.clone())))
        .collect();
    let mut any = false;
    for function in &mut module.functions {
        let mut value_type: HashMap<Word, Word> = function
            .parameters
            .iter()
            .filter_map(|p| Some((p.result_id?, p.result_type?)))
            .collect();
        for block in &mut function.blocks {
            let old = std::mem::take(&mut block.instructions);
            for inst in old {
                if let (Some(id), Some(ty)) = (inst.result_id, inst.result_type) {
                    value_type.insert(id, ty);
                }
                let copied = match (inst.class.opcode, &inst.operands[..]) {
                    (Op::CopyLogical, [Operand::IdRef(source)]) => {
                        let mut copy = Copy {
                            types: &types,
                            fresh: &mut *fresh,
                            out: Vec::new(),
                        };
                        let global = || types.get(source)?.result_type;
                        value_type
                            .get(source)
                            .copied()
                            .or_else(global)
                            .and_then(|from| {
                                let to = inst.result_type?;
                                copy.value(*source, from, to, inst.result_id)?;
                                Some(copy.out)
                            })
                    }
                    _ => None,
                };
                match copied {
                    Some(out) => {
                        any = true;
                        block.instructions.extend(out);
                    }
                    None => block.instructions.push(inst),
                }
            }
        }
    }
    any
}

/// One `OpCopyLogical` being written out: the module's types by id.
struct Copy<'a> {
    types: &'a HashMap<Word, Instruction>,
    fresh: &'a mut dyn FnMut() -> Word,
    out: Vec<Instruction>,
}

impl Copy<'_> {
    /// `value` of type `from` as type `to`, in `result` (a fresh id when `None`).
    fn value(&mut self, value: Word, from: Word, to: Word, result: Option<Word>) -> Option<Word> {
        if from == to && result.is_none() {
            return Some(value);
        }
        let parts = self.parts(from, to)?;
        let mut built = Vec::with_capacity(parts.len());
        for (index, (f, t)) in parts.into_iter().enumerate() {
            let part = (self.fresh)();
            self.out.push(Instruction::new(
                Op::CompositeExtract,
                Some(f),
                Some(part),
                vec![Operand::IdRef(value), Operand::LiteralBit32(index as u32)],
            ));
            built.push(Operand::IdRef(self.value(part, f, t, None)?));
            if self.out.len() > MAX_COPIED_PARTS {
                return None;
            }
        }
        let result = result.unwrap_or_else(|| (self.fresh)());
        self.out.push(Instruction::new(
            Op::CompositeConstruct,
            Some(to),
            Some(result),
            built,
        ));
        Some(result)
    }

    /// The member or element types of `from` and `to`, pairwise, when both are structs of as
    /// many members or arrays of one length.
    fn parts(&self, from: Word, to: Word) -> Option<Vec<(Word, Word)>> {
        let (f, t) = (self.types.get(&from)?, self.types.get(&to)?);
        let members = |i: &Instruction| -> Vec<Word> { ids(i).collect() };
        match (f.class.opcode, t.class.opcode) {
            (Op::TypeStruct, Op::TypeStruct) => {
                let (mf, mt) = (members(f), members(t));
                (mf.len() == mt.len()).then(|| mf.into_iter().zip(mt).collect())
            }
            (Op::TypeArray, Op::TypeArray) => match (&f.operands[..], &t.operands[..]) {
                (
                    [Operand::IdRef(ef), Operand::IdRef(lf)],
                    [Operand::IdRef(et), Operand::IdRef(lt)],
                ) => {
                    let n = self.length(*lf)?;
                    (n == self.length(*lt)? && n as usize <= MAX_COPIED_PARTS)
                        .then(|| vec![(*ef, *et); n as usize])
                }
                _ => None,
            },
            _ => None,
        }
    }

    /// The value of the integer constant `id` (an array's length).
    fn length(&self, id: Word) -> Option<u32> {
        let c = self.types.get(&id)?;
        match (c.class.opcode, &c.operands[..]) {
            (Op::Constant, [Operand::LiteralBit32(n)]) => Some(*n),
            _ => None,
        }
    }
}

/// The ids `inst` refers to (its operands, not its result or result type).
fn ids(inst: &Instruction) -> impl Iterator<Item = Word> + '_ {
    inst.operands.iter().filter_map(|o| match o {
        Operand::IdRef(id) => Some(*id),
        _ => None,
    })
}

/// Each id of `operands` that `renamed` maps, replaced.
fn rename(operands: &mut [Operand], renamed: &HashMap<Word, Word>) {
    for o in operands {
        if let Operand::IdRef(id) = o
            && let Some(&new) = renamed.get(id)
        {
            *id = new;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rewrites on glslang's own SPIR-V are tested in `tests/lower.rs`.
    #[test]
    fn a_module_without_the_constructs_is_left_alone() {
        let mut module = Module::new();
        assert!(!lower(&mut module));
    }
}
