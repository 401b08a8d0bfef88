//! Integer outputs of a vertex shader decorated `Flat` in glslang's SPIR-V ([`flat_outputs`]):
//! GLSL needs `flat` only on a fragment shader's integer inputs, and glslang writes the vertex
//! shader's `out int` without it, while naga's validator requires `@interpolate(flat)` on every
//! integer input and output. In Vulkan a vertex output's interpolation is its fragment
//! input's, so the decoration changes nothing.

use std::collections::{HashMap, HashSet};

use rspirv::dr::{Instruction, Module, Operand};
use rspirv::spirv::{Decoration, ExecutionModel, Op, StorageClass, Word};

/// Each integer `Output` variable of a vertex entry point of `module` that has no `Flat`
/// decorated `Flat`; whether there was one.
pub fn flat_outputs(module: &mut Module) -> bool {
    let mut interface: HashSet<Word> = HashSet::new();
    for entry in &module.entry_points {
        if let Some(Operand::ExecutionModel(ExecutionModel::Vertex)) = entry.operands.first() {
            interface.extend(entry.operands[3..].iter().filter_map(|o| match o {
                Operand::IdRef(id) => Some(*id),
                _ => None,
            }));
        }
    }
    // What each type and pointer is: integer scalars and vectors, pointers to them.
    let mut integer: HashSet<Word> = HashSet::new();
    let mut output_pointee: HashMap<Word, Word> = HashMap::new();
    let mut outputs: Vec<Word> = Vec::new();
    for inst in &module.types_global_values {
        let (Some(id), operands) = (inst.result_id, &inst.operands[..]) else {
            continue;
        };
        match (inst.class.opcode, operands) {
            (Op::TypeInt, _) => {
                integer.insert(id);
            }
            (Op::TypeVector, [Operand::IdRef(element), ..]) if integer.contains(element) => {
                integer.insert(id);
            }
            (
                Op::TypePointer,
                [
                    Operand::StorageClass(StorageClass::Output),
                    Operand::IdRef(p),
                ],
            ) => {
                output_pointee.insert(id, *p);
            }
            (Op::Variable, _) => {
                let pointee = inst.result_type.and_then(|t| output_pointee.get(&t));
                if pointee.is_some_and(|p| integer.contains(p)) && interface.contains(&id) {
                    outputs.push(id);
                }
            }
            _ => {}
        }
    }
    let decorated = |id: Word, what: &dyn Fn(&Decoration) -> bool| {
        module.annotations.iter().any(|a| match &a.operands[..] {
            [Operand::IdRef(t), Operand::Decoration(d), ..] => *t == id && what(d),
            _ => false,
        })
    };
    let unflat: Vec<Word> = outputs
        .into_iter()
        // A built-in's interpolation (`gl_Layer`) is not the user's to give.
        .filter(|&id| !decorated(id, &|d| *d == Decoration::Flat || *d == Decoration::BuiltIn))
        .collect();
    if unflat.is_empty() {
        return false;
    }
    // Flat takes no sampling qualifier (`centroid out int`): on a vertex output it meant
    // nothing, the fragment input's decides.
    module.annotations.retain(|a| {
        !matches!(&a.operands[..], [Operand::IdRef(t), Operand::Decoration(Decoration::Centroid | Decoration::Sample)] if unflat.contains(t))
    });
    for id in unflat {
        module.annotations.push(Instruction::new(
            Op::Decorate,
            None,
            None,
            vec![Operand::IdRef(id), Operand::Decoration(Decoration::Flat)],
        ));
    }
    true
}
