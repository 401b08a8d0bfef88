//! A vertex or fragment shader's matrix and array inputs and outputs (`layout(location = 3) in
//! mat4 instanceModel;`, `out vec3 lightColor[2];`) split into one variable per column or
//! element at consecutive locations, in glslang's SPIR-V ([`split_varyings`]): WGSL and naga's
//! validator take only scalars and vectors as a stage's inputs and outputs, and a matrix or an
//! array of N vectors takes N locations in Vulkan, one per column or element, as the split
//! variables do. A load of the whole becomes a load of each part and a construct; a store, an
//! extract and a store of each part; an access chain by a constant index, the part.

use std::collections::{HashMap, HashSet};

use rspirv::dr::{Function, Instruction, Module, Operand};
use rspirv::spirv::{Decoration, ExecutionModel, Op, StorageClass, Word};

/// A matrix or array input or output and its parts' variables.
struct Split {
    /// The type of one part (a column, an element).
    part: Word,
    /// The parts' variables, at the variable's location and the next ones.
    parts: Vec<Word>,
}

/// `module` with its vertex and fragment shaders' matrix and array inputs and outputs split;
/// whether it was. It is left as it is when it has none, or when one is used otherwise than by
/// a whole load, a whole store or an access chain by a constant index.
pub fn split_varyings(module: &mut Module) -> bool {
    let constants = integer_constants(module);
    let candidates = candidates(module, &constants);
    if candidates.is_empty() {
        return false;
    }
    // Rewritten on a copy, kept only when every use could be rewritten.
    let mut copy = module.clone();
    let split = split_into(&mut copy, candidates, &constants).is_some();
    if split {
        *module = copy;
    }
    split
}

/// [`split_varyings`] of `candidates` in `module`; `None` on a use it cannot rewrite (the
/// module is then half rewritten).
fn split_into(
    module: &mut Module,
    candidates: Vec<(Word, StorageClass, Word, u32, u32)>,
    constants: &HashMap<Word, u32>,
) -> Option<()> {
    let mut bound = module.header.as_ref()?.bound;
    let mut fresh = || {
        bound += 1;
        bound - 1
    };
    let mut splits: HashMap<Word, Split> = HashMap::new();
    let mut new_globals: Vec<Instruction> = Vec::new();
    for (variable, class, part, count, location) in candidates {
        let pointer = fresh();
        new_globals.push(Instruction::new(
            Op::TypePointer,
            None,
            Some(pointer),
            vec![Operand::StorageClass(class), Operand::IdRef(part)],
        ));
        let parts: Vec<Word> = (0..count).map(|_| fresh()).collect();
        for (k, &id) in parts.iter().enumerate() {
            new_globals.push(Instruction::new(
                Op::Variable,
                Some(pointer),
                Some(id),
                vec![Operand::StorageClass(class)],
            ));
            decorate_part(module, variable, id, location + k as u32);
        }
        splits.insert(variable, Split { part, parts });
    }
    for function in &mut module.functions {
        rewrite(function, &splits, constants, &mut fresh)?;
    }
    // The whole variables go, their parts take their place.
    module
        .types_global_values
        .retain(|i| !i.result_id.is_some_and(|id| splits.contains_key(&id)));
    module.types_global_values.extend(new_globals);
    module.annotations.retain(|a| !targets_split(a, &splits));
    // The parts named after the whole: `instanceModel_0` …
    let mut names = Vec::new();
    for n in &module.debug_names {
        if let [Operand::IdRef(t), Operand::LiteralString(name)] = &n.operands[..]
            && let Some(s) = splits.get(t)
        {
            for (k, part) in s.parts.iter().enumerate() {
                let operands = vec![
                    Operand::IdRef(*part),
                    Operand::LiteralString(format!("{name}_{k}")),
                ];
                names.push(Instruction::new(Op::Name, None, None, operands));
            }
        }
    }
    module.debug_names.retain(|a| !targets_split(a, &splits));
    module.debug_names.extend(names);
    for entry in &mut module.entry_points {
        let mut operands = Vec::with_capacity(entry.operands.len());
        for o in entry.operands.drain(..) {
            match &o {
                Operand::IdRef(id) if splits.contains_key(id) => {
                    operands.extend(splits[id].parts.iter().map(|p| Operand::IdRef(*p)));
                }
                _ => operands.push(o),
            }
        }
        entry.operands = operands;
    }
    if let Some(h) = &mut module.header {
        h.bound = bound;
    }
    Some(())
}

/// Each matrix or array (of scalars or vectors) `Input` or `Output` variable of a vertex or
/// fragment entry point with a `Location` and no `BuiltIn`: (variable, storage class, part
/// type, count, location).
fn candidates(
    module: &Module,
    constants: &HashMap<Word, u32>,
) -> Vec<(Word, StorageClass, Word, u32, u32)> {
    let mut staged: HashSet<Word> = HashSet::new();
    for entry in &module.entry_points {
        if let Some(Operand::ExecutionModel(ExecutionModel::Vertex | ExecutionModel::Fragment)) =
            entry.operands.first()
        {
            staged.extend(entry.operands[3..].iter().filter_map(|o| match o {
                Operand::IdRef(id) => Some(*id),
                _ => None,
            }));
        }
    }
    let mut vector: HashSet<Word> = HashSet::new();
    let mut composite: HashMap<Word, (Word, u32)> = HashMap::new();
    let mut pointers: HashMap<Word, (StorageClass, Word)> = HashMap::new();
    let mut out = Vec::new();
    for inst in &module.types_global_values {
        let Some(id) = inst.result_id else { continue };
        match (inst.class.opcode, &inst.operands[..]) {
            (Op::TypeFloat | Op::TypeInt, [Operand::LiteralBit32(32), ..]) => {
                vector.insert(id);
            }
            (Op::TypeVector, [Operand::IdRef(e), _]) if vector.contains(e) => {
                vector.insert(id);
            }
            (Op::TypeMatrix, [Operand::IdRef(column), Operand::LiteralBit32(n)])
                if vector.contains(column) =>
            {
                composite.insert(id, (*column, *n));
            }
            (Op::TypeArray, [Operand::IdRef(e), Operand::IdRef(len)]) if vector.contains(e) => {
                if let Some(&n) = constants.get(len) {
                    composite.insert(id, (*e, n));
                }
            }
            (Op::TypePointer, [Operand::StorageClass(class), Operand::IdRef(t)]) => {
                pointers.insert(id, (*class, *t));
            }
            (Op::Variable, _) if staged.contains(&id) => {
                let Some(&(class, t)) = inst.result_type.and_then(|p| pointers.get(&p)) else {
                    continue;
                };
                if let (Some(&(part, n)), Some(location), false) =
                    (composite.get(&t), location(module, id), builtin(module, id))
                {
                    out.push((id, class, part, n, location));
                }
            }
            _ => {}
        }
    }
    out
}

/// The `Location` decoration of `id`.
fn location(module: &Module, id: Word) -> Option<u32> {
    module
        .annotations
        .iter()
        .find_map(|a| match &a.operands[..] {
            [
                Operand::IdRef(t),
                Operand::Decoration(Decoration::Location),
                Operand::LiteralBit32(l),
            ] if *t == id => Some(*l),
            _ => None,
        })
}

fn builtin(module: &Module, id: Word) -> bool {
    module.annotations.iter().any(|a| {
        matches!(&a.operands[..], [Operand::IdRef(t), Operand::Decoration(Decoration::BuiltIn), ..] if *t == id)
    })
}

/// Whether an annotation decorates one of the split variables.
fn targets_split(a: &Instruction, splits: &HashMap<Word, Split>) -> bool {
    matches!(a.operands.first(), Some(Operand::IdRef(t)) if splits.contains_key(t))
}

/// `part` given the decorations of `variable` (its interpolation), at `location`.
fn decorate_part(module: &mut Module, variable: Word, part: Word, location: u32) {
    let mut copies = vec![Instruction::new(
        Op::Decorate,
        None,
        None,
        vec![
            Operand::IdRef(part),
            Operand::Decoration(Decoration::Location),
            Operand::LiteralBit32(location),
        ],
    )];
    for a in &module.annotations {
        if let [Operand::IdRef(t), Operand::Decoration(d), rest @ ..] = &a.operands[..]
            && *t == variable
            && a.class.opcode == Op::Decorate
            && *d != Decoration::Location
        {
            let mut operands = vec![Operand::IdRef(part), Operand::Decoration(*d)];
            operands.extend(rest.iter().cloned());
            copies.push(Instruction::new(Op::Decorate, None, None, operands));
        }
    }
    module.annotations.extend(copies);
}

/// Each 32-bit integer `OpConstant` and its value.
fn integer_constants(module: &Module) -> HashMap<Word, u32> {
    module
        .types_global_values
        .iter()
        .filter_map(|i| match (i.class.opcode, i.result_id, &i.operands[..]) {
            (Op::Constant, Some(id), [Operand::LiteralBit32(v)]) => Some((id, *v)),
            _ => None,
        })
        .collect()
}

/// A load of a whole split variable: a load of each part and their construct.
fn load_parts(
    inst: &Instruction,
    s: &Split,
    fresh: &mut dyn FnMut() -> Word,
    out: &mut Vec<Instruction>,
) {
    let loads: Vec<Word> = s.parts.iter().map(|_| fresh()).collect();
    for (&part, &load) in s.parts.iter().zip(&loads) {
        let operands = vec![Operand::IdRef(part)];
        out.push(Instruction::new(
            Op::Load,
            Some(s.part),
            Some(load),
            operands,
        ));
    }
    let operands = loads.into_iter().map(Operand::IdRef).collect();
    out.push(Instruction::new(
        Op::CompositeConstruct,
        inst.result_type,
        inst.result_id,
        operands,
    ));
}

/// A store of `value` to a whole split variable: an extract and a store for each part.
fn store_parts(
    value: &Operand,
    s: &Split,
    fresh: &mut dyn FnMut() -> Word,
    out: &mut Vec<Instruction>,
) {
    for (k, &part) in s.parts.iter().enumerate() {
        let extracted = fresh();
        out.push(Instruction::new(
            Op::CompositeExtract,
            Some(s.part),
            Some(extracted),
            vec![value.clone(), Operand::LiteralBit32(k as u32)],
        ));
        let operands = vec![Operand::IdRef(part), Operand::IdRef(extracted)];
        out.push(Instruction::new(Op::Store, None, None, operands));
    }
}

/// One function's uses of the split variables rewritten; `None` for a use the split cannot
/// take (a dynamic index, a pointer passed on).
fn rewrite(
    function: &mut Function,
    splits: &HashMap<Word, Split>,
    constants: &HashMap<Word, u32>,
    fresh: &mut dyn FnMut() -> Word,
) -> Option<()> {
    // An access chain that names a whole part is that part's variable.
    let mut alias: HashMap<Word, Word> = HashMap::new();
    for block in &mut function.blocks {
        let old = std::mem::take(&mut block.instructions);
        for mut inst in old {
            for o in &mut inst.operands {
                if let Operand::IdRef(id) = o
                    && let Some(&a) = alias.get(id)
                {
                    *id = a;
                }
            }
            let base = match inst.operands.first() {
                Some(Operand::IdRef(id)) => splits.get(id),
                _ => None,
            };
            let out = &mut block.instructions;
            match (inst.class.opcode, base) {
                (Op::Load, Some(s)) => load_parts(&inst, s, fresh, out),
                (Op::Store, Some(s)) => store_parts(inst.operands.get(1)?, s, fresh, out),
                (Op::AccessChain | Op::InBoundsAccessChain, Some(s)) => {
                    let Some(Operand::IdRef(index)) = inst.operands.get(1) else {
                        return None;
                    };
                    let part = *s.parts.get(*constants.get(index)? as usize)?;
                    if inst.operands.len() == 2 {
                        alias.insert(inst.result_id?, part);
                    } else {
                        inst.operands.remove(1);
                        inst.operands[0] = Operand::IdRef(part);
                        out.push(inst);
                    }
                }
                _ => {
                    let uses_split = inst
                        .operands
                        .iter()
                        .any(|o| matches!(o, Operand::IdRef(id) if splits.contains_key(id)));
                    if uses_split {
                        return None;
                    }
                    out.push(inst);
                }
            }
        }
    }
    Some(())
}
