//! glslang's combined image samplers (`sampler2D`, `samplerCube`, `sampler2DShadow`,
//! `sampler2DArray` and the rest: `OpTypeSampledImage`), which naga's SPIR-V front end cannot
//! read, split into a texture and a sampler, as WebGPU has them ([`split`]).
//!
//! A combined variable at `(set, binding)` becomes a texture variable at the same place (it
//! keeps the variable's id, name and decorations) and a sampler variable named
//! `{name}_sampler` at `binding + B` in the same set, where `B` is one past the highest binding
//! of the set in every file of the run and in this module: past every binding, and the same in
//! every stage of a pipeline. An array of combined samplers becomes an array
//! of textures and an array of samplers. A pointer to a combined sampler becomes a pair of
//! pointers wherever it goes (access chains, function parameters, call arguments), and each
//! load of one becomes a load of each half and an `OpSampledImage` of the two, so that every
//! sampling instruction is left as glslang wrote it.

use std::collections::{BTreeMap, HashMap};

use rspirv::dr::{Instruction, Module, Operand};
use rspirv::spirv::{Decoration, Op, Word};
use serde::Serialize;

use crate::message::Unsplit;

/// One combined image sampler the split took apart.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct SplitSampler {
    /// The GLSL name (`albedoMap`); the texture keeps it, the sampler is `{name}_sampler`.
    pub name: String,
    pub group: u32,
    /// The texture's binding: the combined sampler's own.
    pub texture_binding: u32,
    /// The binding the split gave the sampler.
    pub sampler_binding: u32,
}

/// The sampler variable's name for the combined variable `name`.
pub fn sampler_name(name: &str) -> String {
    format!("{name}_sampler")
}

/// `module` with every combined image sampler split, and what was split; `None` (and
/// `module` untouched) when it has no combined sampler type. `Err`: what the split cannot
/// carry (a combined sampler inside a struct, a use of one it does not know). `ceilings`: the
/// highest binding of each set in the run's files ([`crate::source::bindings::ceilings`]).
pub fn split(
    module: &mut Module,
    ceilings: &BTreeMap<u32, u32>,
) -> Result<Option<Vec<SplitSampler>>, Unsplit> {
    let mut splitter = Splitter::new(module);
    if splitter.sampled.is_empty() {
        return Ok(None);
    }
    splitter.types_and_globals(module)?;
    let splits = splitter.bind(module, ceilings)?;
    let before = splitter.sampler_of.clone();
    for function in &mut module.functions {
        splitter.function(function)?;
    }
    // The parameters' sampler halves named after them, as the variables' are.
    let names = names_of(module);
    for (value, sampler) in &splitter.sampler_of {
        if !before.contains_key(value)
            && let Some(name) = names.get(value)
        {
            module
                .debug_names
                .push(name_instruction(*sampler, &sampler_name(name)));
        }
    }
    splitter.no_other_use(module)?;
    // The dropped copies' decorations (`NonUniform`) go with them.
    module
        .annotations
        .retain(|a| !matches!(a.operands.first(), Some(Operand::IdRef(t)) if splitter.copies.contains_key(t)));
    if let Some(header) = &mut module.header {
        header.bound = splitter.bound;
    }
    Ok(Some(splits))
}

/// The state of one split.
struct Splitter {
    /// The next free id.
    bound: Word,
    /// Each `OpTypeSampledImage` and its image type.
    sampled: HashMap<Word, Word>,
    /// The module's `OpTypeSampler`, when it has one before the split.
    sampler_type: Option<Word>,
    /// Each type that holds a combined sampler (the sampled image, arrays of it, pointers to
    /// those, function types taking such pointers) and its texture and sampler halves.
    halves: HashMap<Word, (Word, Word)>,
    /// Each function type with split parameters, and the new one.
    function_types: HashMap<Word, Word>,
    /// Each value that points at a combined sampler (its id stays the texture half's) and the
    /// id of its sampler half.
    sampler_of: HashMap<Word, Word>,
    /// Each `OpCopyObject` of a combined sampler's value dropped, and the value it copied.
    copies: HashMap<Word, Word>,
}

impl Splitter {
    fn new(module: &Module) -> Splitter {
        let mut sampled = HashMap::new();
        let mut sampler_type = None;
        for inst in &module.types_global_values {
            match (inst.class.opcode, inst.result_id) {
                (Op::TypeSampledImage, Some(id)) => {
                    if let Some(Operand::IdRef(image)) = inst.operands.first() {
                        sampled.insert(id, *image);
                    }
                }
                (Op::TypeSampler, Some(id)) => sampler_type = sampler_type.or(Some(id)),
                _ => {}
            }
        }
        let bound = module.header.as_ref().map_or(0, |h| h.bound);
        Splitter {
            bound,
            sampled,
            sampler_type,
            halves: HashMap::new(),
            function_types: HashMap::new(),
            sampler_of: HashMap::new(),
            copies: HashMap::new(),
        }
    }

    fn fresh(&mut self) -> Word {
        self.bound += 1;
        self.bound - 1
    }

    /// Rewrites the module's types and global variables: each type that holds a combined
    /// sampler is followed by its halves, each such variable by its sampler half.
    fn types_and_globals(&mut self, module: &mut Module) -> Result<(), Unsplit> {
        let mut old = std::mem::take(&mut module.types_global_values);
        self.sampler_type_first(&mut old);
        let mut out = Vec::with_capacity(old.len() + 8);
        for inst in old {
            let id = inst.result_id.unwrap_or(0);
            let ids = ids_of(&inst);
            match inst.class.opcode {
                Op::TypeSampledImage => {
                    let sampler = match self.sampler_type {
                        Some(s) => s,
                        None => {
                            let s = self.fresh();
                            out.push(Instruction::new(Op::TypeSampler, None, Some(s), vec![]));
                            self.sampler_type = Some(s);
                            s
                        }
                    };
                    self.halves.insert(id, (self.sampled[&id], sampler));
                    out.push(inst);
                }
                // An array of combined samplers, a pointer to one: the same of each half.
                Op::TypeArray | Op::TypeRuntimeArray | Op::TypePointer
                    if self.halves.contains_key(&ids[0]) =>
                {
                    let halves = (self.fresh(), self.fresh());
                    let parts = self.halves[&ids[0]];
                    for (half, part) in [(halves.0, parts.0), (halves.1, parts.1)] {
                        let mut operands = inst.operands.clone();
                        for operand in &mut operands {
                            if *operand == Operand::IdRef(ids[0]) {
                                *operand = Operand::IdRef(part);
                            }
                        }
                        out.push(Instruction::new(
                            inst.class.opcode,
                            None,
                            Some(half),
                            operands,
                        ));
                    }
                    self.halves.insert(id, halves);
                    out.push(inst);
                }
                Op::TypeFunction if ids[1..].iter().any(|p| self.halves.contains_key(p)) => {
                    let new = self.fresh();
                    let mut operands = vec![Operand::IdRef(ids[0])];
                    for p in &ids[1..] {
                        match self.halves.get(p) {
                            Some(&(t, s)) => {
                                operands.extend([Operand::IdRef(t), Operand::IdRef(s)])
                            }
                            None => operands.push(Operand::IdRef(*p)),
                        }
                    }
                    self.function_types.insert(id, new);
                    out.push(inst);
                    out.push(Instruction::new(
                        Op::TypeFunction,
                        None,
                        Some(new),
                        operands,
                    ));
                }
                Op::TypeStruct if ids.iter().any(|m| self.halves.contains_key(m)) => {
                    return Err(Unsplit::InStruct);
                }
                Op::Variable if self.halves.contains_key(&inst.result_type.unwrap_or(0)) => {
                    out.extend(self.split_value(inst)?);
                }
                _ => out.push(inst),
            }
        }
        module.types_global_values = out;
        Ok(())
    }

    /// The module's `OpTypeSampler` moved before its first combined sampler's type when glslang
    /// declared it after (a separate `sampler` beside a `sampler2D`): the halves name it. It
    /// has no operands, so it may come anywhere before.
    fn sampler_type_first(&self, types: &mut Vec<Instruction>) {
        let sampler_at = types.iter().position(|i| i.result_id == self.sampler_type);
        let first_sampled = types
            .iter()
            .position(|i| i.class.opcode == Op::TypeSampledImage);
        if let (Some(a), Some(b)) = (sampler_at, first_sampled)
            && a > b
        {
            let sampler = types.remove(a);
            types.insert(b, sampler);
        }
    }

    /// The sampler halves' names, decorations and bindings, and the entry points' interfaces:
    /// what was split.
    fn bind(
        &mut self,
        module: &mut Module,
        ceilings: &BTreeMap<u32, u32>,
    ) -> Result<Vec<SplitSampler>, Unsplit> {
        let places = places_of(module);
        let mut highest: BTreeMap<u32, u32> = BTreeMap::new();
        for (set, binding) in places.values() {
            if let Some(b) = binding {
                let h = highest.entry(set.unwrap_or(0)).or_insert(0);
                *h = (*h).max(*b);
            }
        }
        let mut combined: Vec<(u32, u32, Word)> = self
            .sampler_of
            .keys()
            .map(|v| {
                let (set, binding) = places.get(v).copied().unwrap_or_default();
                (set.unwrap_or(0), binding.unwrap_or(0), *v)
            })
            .collect();
        combined.sort();
        let names = names_of(module);
        let mut splits = Vec::new();
        for (set, binding, variable) in combined {
            let sampler = self.sampler_of[&variable];
            let ceiling = highest.get(&set).max(ceilings.get(&set)).copied();
            let sampler_binding = binding
                .checked_add(ceiling.map_or(0, |c| c.saturating_add(1)))
                .ok_or(Unsplit::BindingOverflow)?;
            let name = names.get(&variable).cloned().unwrap_or_default();
            if !name.is_empty() {
                let free = free_name(&names, &sampler_name(&name));
                module.debug_names.push(name_instruction(sampler, &free));
            }
            let copies: Vec<Instruction> = module
                .annotations
                .iter()
                .filter_map(|inst| {
                    let (target, d, value) = decoration(inst)?;
                    (target == variable).then(|| {
                        let value = match d {
                            Decoration::Binding => Some(Operand::LiteralBit32(sampler_binding)),
                            _ => value,
                        };
                        let mut operands = vec![Operand::IdRef(sampler), Operand::Decoration(d)];
                        operands.extend(value);
                        Instruction::new(Op::Decorate, None, None, operands)
                    })
                })
                .collect();
            module.annotations.extend(copies);
            for entry in &mut module.entry_points {
                if entry.operands.contains(&Operand::IdRef(variable)) {
                    entry.operands.push(Operand::IdRef(sampler));
                }
            }
            splits.push(SplitSampler {
                name,
                group: set,
                texture_binding: binding,
                sampler_binding,
            });
        }
        Ok(splits)
    }

    /// One function rewritten: its type, its split parameters, and each access chain, load and
    /// call of a split value.
    fn function(&mut self, function: &mut rspirv::dr::Function) -> Result<(), Unsplit> {
        if let Some(def) = &mut function.def
            && let Some(Operand::IdRef(ty)) = def.operands.get_mut(1)
            && let Some(new) = self.function_types.get(ty)
        {
            *ty = *new;
        }
        let mut parameters = Vec::new();
        for mut p in std::mem::take(&mut function.parameters) {
            match self.halves.get(&p.result_type.unwrap_or(0)).copied() {
                Some((t, s)) => {
                    let sampler = self.fresh();
                    p.result_type = Some(t);
                    self.sampler_of.insert(p.result_id.unwrap_or(0), sampler);
                    parameters.push(p);
                    parameters.push(Instruction::new(
                        Op::FunctionParameter,
                        Some(s),
                        Some(sampler),
                        vec![],
                    ));
                }
                None => parameters.push(p),
            }
        }
        function.parameters = parameters;
        for block in &mut function.blocks {
            let old = std::mem::take(&mut block.instructions);
            for inst in old {
                self.instruction(inst, &mut block.instructions)?;
            }
        }
        Ok(())
    }

    /// One instruction of a function body, rewritten into `out`.
    fn instruction(
        &mut self,
        mut inst: Instruction,
        out: &mut Vec<Instruction>,
    ) -> Result<(), Unsplit> {
        for o in &mut inst.operands {
            if let Operand::IdRef(id) = o
                && let Some(&copied) = self.copies.get(id)
            {
                *id = copied;
            }
        }
        // A copy of a combined sampler's value (`nonuniformEXT(sampler2D(t, s))`), which
        // naga's SPIR-V front end cannot follow: its uses take the value itself.
        if inst.class.opcode == Op::CopyObject
            && inst
                .result_type
                .is_some_and(|t| self.sampled.contains_key(&t))
            && let (Some(id), Some(Operand::IdRef(value))) = (inst.result_id, inst.operands.first())
        {
            self.copies.insert(id, *value);
            return Ok(());
        }
        let base = match inst.operands.first() {
            Some(Operand::IdRef(id)) => self.sampler_of.get(id).copied(),
            _ => None,
        };
        match (inst.class.opcode, base) {
            (Op::AccessChain | Op::InBoundsAccessChain, Some(sampler_base)) => {
                let [texture, mut sampler] = self.split_value(inst)?;
                sampler.operands[0] = Operand::IdRef(sampler_base);
                out.extend([texture, sampler]);
            }
            (Op::Load, Some(sampler_pointer)) => {
                let combined = inst.result_type.unwrap_or(0);
                let Some(&image) = self.sampled.get(&combined) else {
                    return Err(Unsplit::WholeArray);
                };
                let (texture, sampler) = (self.fresh(), self.fresh());
                let access = inst.operands[1..].to_vec();
                let mut load_texture = inst.clone();
                load_texture.result_type = Some(image);
                load_texture.result_id = Some(texture);
                let mut operands = vec![Operand::IdRef(sampler_pointer)];
                operands.extend(access);
                let load_sampler =
                    Instruction::new(Op::Load, self.sampler_type, Some(sampler), operands);
                let joined = Instruction::new(
                    Op::SampledImage,
                    Some(combined),
                    inst.result_id,
                    vec![Operand::IdRef(texture), Operand::IdRef(sampler)],
                );
                out.extend([load_texture, load_sampler, joined]);
            }
            (Op::FunctionCall, _) => {
                let mut operands = Vec::with_capacity(inst.operands.len() + 2);
                for (i, operand) in inst.operands.iter().enumerate() {
                    operands.push(operand.clone());
                    if let (1.., Operand::IdRef(id)) = (i, operand)
                        && let Some(&sampler) = self.sampler_of.get(id)
                    {
                        operands.push(Operand::IdRef(sampler));
                    }
                }
                inst.operands = operands;
                out.push(inst);
            }
            _ => out.push(inst),
        }
        Ok(())
    }

    /// A value that points at a combined sampler (a variable, an access chain) as its texture
    /// half (its id) and its sampler half (a new id, recorded in `sampler_of`).
    fn split_value(&mut self, mut inst: Instruction) -> Result<[Instruction; 2], Unsplit> {
        let (t, s) = self.halves_of(inst.result_type)?;
        let sampler = self.fresh();
        let mut half = inst.clone();
        half.result_type = Some(s);
        half.result_id = Some(sampler);
        inst.result_type = Some(t);
        self.sampler_of.insert(inst.result_id.unwrap_or(0), sampler);
        Ok([inst, half])
    }

    fn halves_of(&self, ty: Option<Word>) -> Result<(Word, Word), Unsplit> {
        ty.and_then(|t| self.halves.get(&t).copied())
            .ok_or(Unsplit::UnknownPart)
    }

    /// That no instruction left uses a pointer to a combined sampler other than as the split
    /// rewrote it (a store, a copy, a select of two): the split would have changed its meaning.
    fn no_other_use(&self, module: &Module) -> Result<(), Unsplit> {
        for function in &module.functions {
            for inst in function.blocks.iter().flat_map(|b| &b.instructions) {
                let handled = matches!(
                    inst.class.opcode,
                    Op::AccessChain | Op::InBoundsAccessChain | Op::Load | Op::FunctionCall
                );
                if !handled
                    && ids_of(inst)
                        .iter()
                        .any(|id| self.sampler_of.contains_key(id))
                {
                    return Err(Unsplit::OtherUse {
                        op: format!("{:?}", inst.class.opcode),
                    });
                }
            }
        }
        Ok(())
    }
}

/// The target, decoration and value of an `OpDecorate`.
fn decoration(inst: &Instruction) -> Option<(Word, Decoration, Option<Operand>)> {
    match (&inst.operands[..], inst.class.opcode) {
        ([Operand::IdRef(target), Operand::Decoration(d), rest @ ..], Op::Decorate) => {
            Some((*target, *d, rest.first().cloned()))
        }
        _ => None,
    }
}

/// Each decorated id's `DescriptorSet` and `Binding`.
fn places_of(module: &Module) -> HashMap<Word, (Option<u32>, Option<u32>)> {
    let mut places: HashMap<Word, (Option<u32>, Option<u32>)> = HashMap::new();
    for inst in &module.annotations {
        let Some((target, d, Some(Operand::LiteralBit32(value)))) = decoration(inst) else {
            continue;
        };
        let place = places.entry(target).or_default();
        match d {
            Decoration::DescriptorSet => place.0 = Some(value),
            Decoration::Binding => place.1 = Some(value),
            _ => {}
        }
    }
    places
}

/// The ids an instruction's operands name.
fn ids_of(inst: &Instruction) -> Vec<Word> {
    inst.operands
        .iter()
        .filter_map(|o| match o {
            Operand::IdRef(id) => Some(*id),
            _ => None,
        })
        .collect()
}

/// `name`, or `name_1`, `name_2` … the first no id of `names` has (naga's namer would rename a
/// second `x_sampler`, and the reflection name another variable than the WGSL).
fn free_name(names: &HashMap<Word, String>, name: &str) -> String {
    let mut candidate = name.to_string();
    let mut n = 0;
    while names.values().any(|v| *v == candidate) {
        n += 1;
        candidate = format!("{name}_{n}");
    }
    candidate
}

/// Each id's `OpName`.
fn names_of(module: &Module) -> HashMap<Word, String> {
    module
        .debug_names
        .iter()
        .filter_map(|n| match (&n.operands[..], n.class.opcode) {
            ([Operand::IdRef(t), Operand::LiteralString(s)], Op::Name) => Some((*t, s.clone())),
            _ => None,
        })
        .collect()
}

/// `OpName %id "name"`.
fn name_instruction(id: Word, name: &str) -> Instruction {
    Instruction::new(
        Op::Name,
        None,
        None,
        vec![Operand::IdRef(id), Operand::LiteralString(name.to_string())],
    )
}
