//! Samplers inside OpenGL uniform structs (`struct Material { sampler2D diffuse; float
//! shininess; }; uniform Material material;`, LearnOpenGL's style), hoisted out for the OpenGL
//! path's relaxed Vulkan compile ([`hoist_opaque_members`]): glslang's SPIR-V keeps such a
//! sampler inside the default uniform block, where neither spirv-val nor naga take it.
//!
//! Each opaque member of a struct that is only ever the type of `uniform S name;` becomes its
//! own `uniform sampler2D name_member;` on the line of the uniform, and each `name.member` in
//! the code becomes `name_member`; the struct keeps its other members (and goes, with its
//! uniform, when it has none). Lines stay where they were, so glslang's errors keep their line.

use std::collections::HashSet;
use std::ops::Range;

use crate::source::scan;

/// Whether a GLSL type is opaque (a sampler or an image), which a uniform block cannot hold.
fn is_opaque(ty: &str) -> bool {
    let ty = ty.trim_start_matches(['i', 'u']);
    ty.starts_with("sampler") || ty.starts_with("image")
}

/// One struct with opaque members.
struct Struct<'a> {
    name: &'a str,
    /// The byte range of `struct … };`.
    range: std::ops::Range<usize>,
    /// Each opaque member: its type (with its precision, `mediump sampler2D`), name, array
    /// suffix (`[4]` or empty) and the byte range of its declaration.
    opaque: Vec<(String, &'a str, String, std::ops::Range<usize>)>,
    /// Whether it has members that are not opaque.
    rest: bool,
}

/// `text` with the opaque members of its uniform structs hoisted; `None` when it has none, or
/// uses such a struct otherwise than as `uniform S name;` (a parameter, a uniform array),
/// which is left as it is.
pub fn hoist_opaque_members(text: &str) -> Option<String> {
    let code = scan::code_text(text);
    let tokens: Vec<(usize, &str)> = scan::token_iter(&code).collect();
    let structs = structs_with_opaque_members(&tokens)?;
    // Every name the text uses, so that a hoisted uniform's takes none of them.
    let mut taken: HashSet<String> = tokens
        .iter()
        .flat_map(|(_, t)| t.split('.'))
        .map(str::to_string)
        .collect();
    let mut edits: Vec<(Range<usize>, String)> = Vec::new();
    for s in &structs {
        if s.rest {
            for (_, _, _, range) in &s.opaque {
                edits.push((range.clone(), String::new()));
            }
        } else {
            edits.push((s.range.clone(), String::new()));
        }
        let mut variables: Vec<(&str, Vec<String>)> = Vec::new();
        for (i, &(at, token)) in tokens.iter().enumerate() {
            if token != s.name || s.range.contains(&at) {
                continue;
            }
            // `uniform S name ;`, and nothing else.
            let (Some((start, "uniform")), Some((_, variable)), Some((end, ";"))) = (
                tokens.get(i.wrapping_sub(1)),
                tokens.get(i + 1),
                tokens.get(i + 2),
            ) else {
                return None;
            };
            // A `name` that is also a parameter's or a local's would be rewritten where it is
            // not the uniform.
            if tokens.iter().filter(|t| t.1 == *variable).count() > 1 {
                return None;
            }
            let mut declared = if s.rest {
                format!("uniform {} {variable};", s.name)
            } else {
                String::new()
            };
            let mut names = Vec::new();
            for (ty, member, array, _) in &s.opaque {
                let name = fresh(&mut taken, &format!("{variable}_{member}"));
                declared.push_str(&format!(" uniform {ty} {name}{array};"));
                names.push(name);
            }
            edits.push((*start..end + 1, declared));
            variables.push((variable, names));
        }
        for &(at, token) in &tokens {
            for (variable, names) in &variables {
                for ((_, member, _, _), name) in s.opaque.iter().zip(names) {
                    let dotted = format!("{variable}.{member}");
                    if let Some(after) = token.strip_prefix(&dotted)
                        && (after.is_empty() || after.starts_with('.'))
                    {
                        edits.push((at..at + dotted.len(), name.clone()));
                    }
                }
            }
        }
    }
    Some(apply(text, edits))
}

/// `name`, or `name_1`, `name_2` … the first the text does not use; taken from then on.
fn fresh(taken: &mut HashSet<String>, name: &str) -> String {
    let mut candidate = name.to_string();
    let mut n = 0;
    while taken.contains(&candidate) {
        n += 1;
        candidate = format!("{name}_{n}");
    }
    taken.insert(candidate.clone());
    candidate
}

/// The structs of `tokens` with opaque members; `None` when there is none.
fn structs_with_opaque_members<'a>(tokens: &[(usize, &'a str)]) -> Option<Vec<Struct<'a>>> {
    let mut out = Vec::new();
    let mut i = 0;
    while i + 2 < tokens.len() {
        let (start, token) = tokens[i];
        if token != "struct" || tokens[i + 2].1 != "{" {
            i += 1;
            continue;
        }
        let name = tokens[i + 1].1;
        let mut s = Struct {
            name,
            range: start..start,
            opaque: Vec::new(),
            rest: false,
        };
        let mut j = i + 3;
        // Each member: `[PRECISION] TYPE name [N], name [N] … ;`.
        while j < tokens.len() && tokens[j].1 != "}" {
            let end = (j..tokens.len()).find(|&k| tokens[k].1 == ";")?;
            let member = &tokens[j..end];
            let at = member.first().map_or(0, |t| t.0);
            let (precision, rest) = match member {
                [(_, p @ ("lowp" | "mediump" | "highp")), rest @ ..] => (format!("{p} "), rest),
                _ => (String::new(), member),
            };
            match rest {
                [(_, ty), declarators @ ..] if is_opaque(ty) && !declarators.is_empty() => {
                    for declarator in declarators.split(|t| t.1 == ",") {
                        let [(_, name), array @ ..] = declarator else {
                            return None;
                        };
                        let array: String = array.iter().map(|t| t.1).collect();
                        let range = at..tokens[end].0 + 1;
                        s.opaque
                            .push((format!("{precision}{ty}"), name, array, range));
                    }
                }
                _ => s.rest = true,
            }
            j = end + 1;
        }
        // `}` then `;`.
        let close = tokens.get(j + 1).filter(|t| t.1 == ";")?;
        s.range = start..close.0 + 1;
        if !s.opaque.is_empty() {
            out.push(s);
        }
        i = j + 2;
    }
    (!out.is_empty()).then_some(out)
}

/// `text` with each byte range of `edits` replaced (ranges do not overlap); a range that held
/// line ends keeps them, so every line stays where it was.
fn apply(text: &str, mut edits: Vec<(std::ops::Range<usize>, String)>) -> String {
    edits.sort_by_key(|(r, _)| r.start);
    let mut out = String::with_capacity(text.len() + 256);
    let mut at = 0;
    for (range, with) in edits {
        if range.start < at {
            continue;
        }
        out.push_str(&text[at..range.start]);
        out.push_str(&with);
        out.extend(text[range.clone()].chars().filter(|&c| c == '\n'));
        at = range.end;
    }
    out.push_str(&text[at..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samplers_leave_uniform_structs_for_uniforms_of_their_own_on_the_same_lines() {
        let text = "#version 330 core\nstruct Material {\n    sampler2D diffuse;\n    sampler2D specular;\n    float shininess;\n};\nuniform Material material;\nvoid main() { c = texture(material.diffuse, uv) * material.shininess + texture(material.specular, uv); }\n";
        let out = hoist_opaque_members(text).unwrap();
        assert_eq!(out.lines().count(), text.lines().count());
        assert_eq!(
            out,
            "#version 330 core\nstruct Material {\n    \n    \n    float shininess;\n};\nuniform Material material; uniform sampler2D material_diffuse; uniform sampler2D material_specular;\nvoid main() { c = texture(material_diffuse, uv) * material.shininess + texture(material_specular, uv); }\n"
        );
        // A struct of samplers alone goes, and its uniform with it.
        let text = "struct Maps {\n  sampler2D albedo;\n  samplerCube env[2];\n};\nuniform Maps maps;\nvoid main() { texture(maps.env[1], d); }\n";
        assert_eq!(
            hoist_opaque_members(text).unwrap(),
            "\n\n\n\n uniform sampler2D maps_albedo; uniform samplerCube maps_env[2];\nvoid main() { texture(maps_env[1], d); }\n"
        );
    }

    #[test]
    fn members_with_a_precision_or_several_declarators_are_hoisted() {
        let text = "struct M {\n    mediump sampler2D a, b[2];\n    float k;\n};\nuniform M m;\nvoid main() { f(m.a, m.b[1], m.k); }\n";
        assert_eq!(
            hoist_opaque_members(text).unwrap(),
            "struct M {\n    \n    float k;\n};\nuniform M m; uniform mediump sampler2D m_a; uniform mediump sampler2D m_b[2];\nvoid main() { f(m_a, m_b[1], m.k); }\n"
        );
    }

    #[test]
    fn a_hoisted_uniform_takes_a_name_the_shader_does_not_use() {
        let text = "struct M { sampler2D x_y; sampler2D x; vec3 y; };\nuniform M m;\nuniform sampler2D m_x;\nvoid main() { f(m.x_y, m.x, m_x); }\n";
        let out = hoist_opaque_members(text).unwrap();
        assert!(
            out.contains("uniform sampler2D m_x_y; uniform sampler2D m_x_1;")
                && out.contains("f(m_x_y, m_x_1, m_x)"),
            "{out}"
        );
    }

    #[test]
    fn a_struct_of_samplers_used_otherwise_than_as_one_uniform_is_left_alone() {
        for text in [
            "#version 330 core\nuniform vec3 tint;\nvoid main() {}\n",
            "struct M { sampler2D d; };\nuniform M m;\nvec4 f(M x) { return texture(x.d, uv); }\n",
            "struct M { sampler2D d; };\nuniform M m[2];\n",
            "struct M { sampler2D , d; };\nuniform M m;\n",
            // `m` is also a parameter: `m.d` there is not the uniform's.
            "struct M { sampler2D d; };\nuniform M m;\nstruct L { vec3 d; };\nvec3 f(L m) { return m.d; }\n",
        ] {
            assert_eq!(hoist_opaque_members(text), None, "{text}");
        }
    }
}
