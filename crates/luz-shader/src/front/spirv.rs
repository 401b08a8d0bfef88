//! naga's SPIR-V front end: its options, what it costs on a module, and the bound luz keeps it
//! within (for glslang's SPIR-V on the glslang paths, and for the read-back of naga's own).

use crate::limits::MAX_SPIRV_READ_BACK_COST;

/// The SPIR-V front end's options for reading back what naga emitted: as written (no flip of
/// the coordinate space), capabilities not checked (spirv-val checks them).
pub fn spirv_in_options() -> naga::front::spv::Options {
    naga::front::spv::Options {
        adjust_coordinate_space: false,
        // Which capabilities a module may declare is spirv-val's to judge; naga's front end
        // knows fewer than the back end writes (StorageInputOutput16 for f16).
        strict_capabilities: false,
        block_ctx_dump_prefix: None,
    }
}

/// What naga's SPIR-V front end costs on a module, in expression slots: before it reads a
/// function's body it gives the function one expression for every module-scope constant and
/// global variable (`Frontend::make_expression_storage` in naga 30's `front/spv/mod.rs`), and
/// the validator then checks them all, so the time and memory of a read-back grow with
/// functions × (constants + globals), not with the size of the code. naga's SPIR-V writer adds
/// one `OpConstantNull` per local variable, so 5,000 functions of one distinct constant and one
/// local each cost 50 million slots, 25 million with the
/// nulls merged ([`merge_null_constants`]); 5,000 functions that share their constant, 25
/// million, and 35,000 with the nulls merged.
///
/// Counted from the SPIR-V's words: `OpFunction`, and module-scope `OpConstant*`,
/// `OpSpecConstant*`, `OpConstantNull`, `OpUndef` and `OpVariable` (what naga's front end
/// registers as constants and globals).
pub fn spirv_read_back_cost(spirv: &[u32]) -> u64 {
    use rspirv::spirv::Op;
    let (mut functions, mut module_scope, mut in_function) = (0u64, 0u64, false);
    let mut i = 5; // the header
    while i < spirv.len() {
        let word = spirv[i];
        let count = (word >> 16) as usize;
        match Op::from_u32(word & 0xffff) {
            Some(Op::Function) => {
                functions += 1;
                in_function = true;
            }
            Some(Op::FunctionEnd) => in_function = false,
            Some(
                Op::Constant
                | Op::ConstantTrue
                | Op::ConstantFalse
                | Op::ConstantComposite
                | Op::ConstantNull
                | Op::Undef
                | Op::SpecConstant
                | Op::SpecConstantTrue
                | Op::SpecConstantFalse
                | Op::SpecConstantComposite
                | Op::Variable,
            ) if !in_function => module_scope += 1,
            _ => {}
        }
        i += count.max(1);
    }
    functions.saturating_mul(module_scope)
}

/// The SPIR-V naga's front end reads back: the emitted words when their
/// [`spirv_read_back_cost`] is within [`MAX_SPIRV_READ_BACK_COST`]; past it, the same module
/// with its duplicate `OpConstantNull`s merged ([`merge_null_constants`]) if that brings it
/// within; else the cost, and the read-back is skipped.
pub fn spirv_for_read_back(spirv: &[u32]) -> Result<std::borrow::Cow<'_, [u32]>, u64> {
    let cost = spirv_read_back_cost(spirv);
    if cost <= MAX_SPIRV_READ_BACK_COST {
        return Ok(std::borrow::Cow::Borrowed(spirv));
    }
    let merged = merge_null_constants(spirv).ok_or(cost)?;
    let merged_cost = spirv_read_back_cost(&merged);
    if merged_cost <= MAX_SPIRV_READ_BACK_COST {
        Ok(std::borrow::Cow::Owned(merged))
    } else {
        Err(merged_cost)
    }
}

/// `spirv` with each `OpConstantNull` of a type that already has one removed and its uses
/// pointed at the first: the same values, so the same module to a reader. naga's SPIR-V writer
/// writes a fresh `OpConstantNull` as the initializer of every local variable (naga 30's
/// `back/spv/writer.rs`, `write_constant_null`), so a module of many functions has as many
/// module-scope constants as locals, which its front end then repeats in every function.
/// `None` when rspirv cannot load the module (the read-back will say why).
pub fn merge_null_constants(spirv: &[u32]) -> Option<Vec<u32>> {
    use rspirv::binary::Assemble;
    use rspirv::dr::Operand;
    use rspirv::spirv::Op;
    use std::collections::HashMap;
    let mut module = rspirv::dr::load_words(spirv).ok()?;
    let mut first: HashMap<u32, u32> = HashMap::new();
    let mut alias: HashMap<u32, u32> = HashMap::new();
    module.types_global_values.retain(|inst| {
        let (Op::ConstantNull, Some(ty), Some(id)) =
            (inst.class.opcode, inst.result_type, inst.result_id)
        else {
            return true;
        };
        match first.get(&ty) {
            Some(&kept) => {
                alias.insert(id, kept);
                false
            }
            None => {
                first.insert(ty, id);
                true
            }
        }
    });
    if alias.is_empty() {
        return Some(spirv.to_vec());
    }
    for inst in module.all_inst_iter_mut() {
        for operand in &mut inst.operands {
            if let Operand::IdRef(id) = operand
                && let Some(&kept) = alias.get(id)
            {
                *id = kept;
            }
        }
    }
    Some(module.assemble())
}

/// A SPIR-V module's words as the little-endian bytes naga's SPIR-V front end reads.
pub fn spirv_bytes(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

/// The words of a SPIR-V module's little-endian bytes (a trailing partial word dropped).
pub fn spirv_words(bytes: &[u8]) -> Vec<u32> {
    bytes
        .chunks_exact(4)
        .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spirv_words_are_its_little_endian_bytes_a_partial_word_dropped() {
        let header = [0x0723_0203u32, 0x0001_0000, 0, 10, 0];
        // OpFunction (5 words), OpFunctionEnd (1), OpFunction again.
        let body = [
            5 << 16 | 54,
            1,
            2,
            0,
            3,
            1 << 16 | 56,
            5 << 16 | 54,
            1,
            2,
            0,
            3,
        ];
        let bytes: Vec<u8> = header
            .iter()
            .chain(&body)
            .flat_map(|w| w.to_le_bytes())
            .collect();
        let words: Vec<u32> = header.iter().chain(&body).copied().collect();
        assert_eq!(spirv_words(&bytes), words);
        assert_eq!(spirv_bytes(&words), bytes);
        // Ten bytes: two words, the last two bytes dropped.
        assert_eq!(spirv_words(b"not spir-v").len(), 2);
    }
}
