//! What each entry point says of itself, read once from its expansion without defines: the
//! front end that reads it, the targets its `#pragma luz` names, the light defines it leaves
//! open to the matrix and those it fixes. A run reads its entry points once ([`entries`]) and
//! hands them to the plan, the glslang check and the report.

use crate::front::{self, FrontEnd};
use crate::permutation::{UsedDefines, light_defines};
use crate::source::pragma::file_targets;
use crate::source::{ShaderSet, Stage, expand};
use crate::target::Targets;
use crate::tool::khronos::glslang;

/// An entry point of a shader set and what it says of itself.
#[derive(Clone, Debug)]
pub struct Entry {
    /// Its path relative to the set's root.
    pub path: String,
    pub stage: Stage,
    /// What its expansion says; `None` when it does not expand (its failure is then reported
    /// as any shader's, on its one permutation).
    pub read: Option<EntryFacts>,
}

/// What an expanded entry point says of itself.
#[derive(Clone, Debug)]
pub struct EntryFacts {
    pub front: &'static dyn FrontEnd,
    /// The targets of its `#pragma luz targets(...)`, when it has a valid one.
    pub file_targets: Option<Targets>,
    /// The light defines it mentions outside comments and leaves open: those the matrix spans.
    pub used: UsedDefines,
    /// The light defines its files set unconditionally (`#define NUM_PLIGHTS 2` outside any
    /// `#if`): the file's choice, validated as written and not spanned by the matrix.
    pub fixed: Vec<(String, String)>,
}

impl Entry {
    /// Reads entry point `path` of `set`.
    pub fn read(set: &ShaderSet, path: &str, stage: Stage) -> Entry {
        let read = expand(set, path, &[]).ok().map(|e| {
            let names: Vec<&str> = light_defines().collect();
            let fixed = e.fixed_defines(&names);
            let used =
                UsedDefines::from_fn(|d| e.mentions(d) && !fixed.iter().any(|(f, _)| f == d));
            EntryFacts {
                front: front::of(&e),
                file_targets: file_targets(&e.text).ok().flatten().map(|(t, _)| t),
                used,
                fixed,
            }
        });
        Entry {
            path: path.to_string(),
            stage,
            read,
        }
    }

    /// The light defines it leaves open and those it fixes (none for one that does not expand).
    pub fn defines(&self) -> (UsedDefines, Vec<(String, String)>) {
        self.read
            .as_ref()
            .map_or_else(Default::default, |r| (r.used, r.fixed.clone()))
    }

    /// Its front end, when it goes through glslangValidator.
    pub fn glslang_front(&self) -> Option<&'static dyn FrontEnd> {
        self.read
            .as_ref()
            .map(|r| r.front)
            .filter(|f| f.through_glslang())
    }
}

/// Every entry point of `set`, sorted by path, each read once.
pub fn entries(set: &ShaderSet) -> Vec<Entry> {
    set.entry_points()
        .into_iter()
        .map(|(path, stage)| Entry::read(set, &path, stage))
        .collect()
}

/// The check a command makes before its run: when `entries` (of `set`) hold shaders that take
/// a glslang front end, glslangValidator must be on PATH. The error names the shaders and the
/// package.
pub fn require_glslang(set: &ShaderSet, entries: &[Entry]) -> Result<(), String> {
    let through: Vec<String> = entries
        .iter()
        .filter_map(|e| {
            let shown = set.display_path(&e.path);
            if e.stage.naga().is_none() {
                return Some(format!(
                    "{shown} (a {} shader, which naga has no stage for)",
                    e.stage
                ));
            }
            let front = e.glslang_front()?;
            Some(format!("{shown} ({})", front::describe(front)))
        })
        .collect();
    if through.is_empty() {
        return Ok(());
    }
    glslang()
        .map(drop)
        .map_err(|e| format!("{e}: {}", through.join(", ")))
}
