//! The highest binding each descriptor set is given in a shader set's entry points, their
//! includes with them ([`ceilings`]): where the samplers split from combined image samplers
//! start, the same for every stage of a pipeline ([`crate::front::combined`]).

use std::collections::{BTreeMap, HashMap};

use crate::source::expand::expand;
use crate::source::scan;
use crate::source::set::ShaderSet;

/// The highest `layout(set = S, binding = N)` of each set over the entry points of `set`
/// expanded with `defines` (the run's `-D`), `set` 0 when not given, `N` and `S` literal
/// numbers or names a file `#define`s (or `defines` gives) as one. Read once per set and
/// defines. A file that nothing includes does not count; a binding inside an inactive `#if`
/// does (the preprocessor is not run).
pub fn ceilings(set: &ShaderSet, defines: &[(String, String)]) -> BTreeMap<u32, u32> {
    set.cached_ceilings(defines, || {
        let mut out = BTreeMap::new();
        for (path, _) in set.entry_points() {
            let Ok(expanded) = expand(set, &path, defines) else {
                continue;
            };
            let code = scan::code_text(&expanded.text);
            let defined = numeric_defines(&code);
            for (group, binding) in scan::layout_bindings(&code, &|name| defined.get(name).copied())
            {
                let highest = out.entry(group).or_insert(binding);
                *highest = (*highest).max(binding);
            }
        }
        out
    })
}

/// Each `#define NAME N` of `code` (comments blanked) with `N` a number. GLSL allows no second
/// `#define` of a name without an `#undef` between: a second one is in a branch the
/// preprocessor does not take (`#ifndef NAME`, a default after `-D NAME=…`), so the first
/// value stands until an `#undef`.
fn numeric_defines(code: &str) -> HashMap<String, u32> {
    let mut out = HashMap::new();
    let mut defined: std::collections::HashSet<String> = Default::default();
    for line in code.lines() {
        match scan::directive(line) {
            Some(("define", rest)) => {
                let mut words = rest.split_whitespace();
                let Some(name) = words.next() else { continue };
                if !defined.insert(name.to_string()) {
                    continue;
                }
                if let (Some(value), None) = (words.next(), words.next())
                    && let Some(n) = scan::number(value)
                {
                    out.insert(name.to_string(), n);
                }
            }
            Some(("undef", rest)) => {
                if let Some(name) = rest.split_whitespace().next() {
                    defined.remove(name);
                    out.remove(name);
                }
            }
            _ => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ceiling_of_a_set_is_over_every_entry_point_and_its_includes_with_their_defines() {
        let set = ShaderSet::from_files(
            "s",
            [
                (
                    "a.vert",
                    "#version 450\n#include \"b.glsl\"\nlayout(set = 0, binding = UBO) uniform U { vec4 x; } u;\n",
                ),
                (
                    "b.glsl",
                    "#define UBO 3\nlayout(set = 1, binding = 7) uniform sampler2D t;\n",
                ),
                (
                    "c.frag",
                    "#version 450\nlayout(binding = 1) uniform sampler2D m;\n",
                ),
                // Included by nothing: not counted.
                (
                    "unused.glsl",
                    "layout(binding = 60000) uniform sampler2D n;\n",
                ),
            ],
        );
        assert_eq!(ceilings(&set, &[]), BTreeMap::from([(0, 3), (1, 7)]));
    }

    #[test]
    fn a_binding_the_run_s_defines_give_counts() {
        let set = ShaderSet::from_files(
            "s",
            [(
                "shadow.frag",
                "#version 450\nlayout(set = 2, binding = SHADOW_MAP_BINDING) uniform sampler2DShadow s;\n",
            )],
        );
        let given = [("SHADOW_MAP_BINDING".to_string(), "5".to_string())];
        assert_eq!(ceilings(&set, &given), BTreeMap::from([(2, 5)]));
        // Without them the name is no number: nothing is known of set 2.
        assert_eq!(ceilings(&set, &[]), BTreeMap::new());
    }

    #[test]
    fn a_default_after_ifndef_does_not_override_the_run_s_define() {
        let set = ShaderSet::from_files(
            "s",
            [(
                "lit.frag",
                "#version 450\n#ifndef SHADOW_BINDING\n#define SHADOW_BINDING 1\n#endif\nlayout(binding = SHADOW_BINDING) uniform sampler2DShadow s;\nlayout(binding = BASE + 2) uniform sampler2D t;\n",
            )],
        );
        let given = |v: &str| {
            [
                ("SHADOW_BINDING".to_string(), v.to_string()),
                ("BASE".to_string(), "10".to_string()),
            ]
        };
        assert_eq!(ceilings(&set, &given("7")), BTreeMap::from([(0, 12)]));
        assert_eq!(ceilings(&set, &given("20")), BTreeMap::from([(0, 20)]));
        // Without the define, the file's default.
        assert_eq!(
            ceilings(&set, &[("BASE".to_string(), "0".to_string())]),
            BTreeMap::from([(0, 2)])
        );
    }
}
