//! How deeply a module's statements nest, measured on naga's IR before a text writer runs.
//!
//! naga's WGSL and GLSL writers open a brace level for each nested block (an `if` and each of
//! its `else if` arms, a loop, a `switch`, and each `?:`, which naga's GLSL front end lowers to
//! an `if`) and indent every line by it, so a chain of n arms is written as about n²/2 levels
//! of indentation (docs/robustness.md). Measuring the IR first lets `compile`
//! report such a shader as what the text target cannot take, without writing it.

use naga::{Block, Module, Statement};

/// The nesting of a module's function bodies: a function's own statements are at depth 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Nesting {
    /// The deepest block: a statement inside it is at this depth.
    pub max_depth: usize,
    /// Statements, all functions together.
    pub statements: u64,
    /// Blocks: each `{}`, `if`, loop and `switch` statement.
    pub blocks: u64,
    /// The sum of every statement's depth: what a writer that indents each level by one unit
    /// writes in indentation alone.
    pub depth_sum: u64,
}

impl Nesting {
    /// The indentation naga's text writers write (four spaces a level), in bytes: a lower
    /// bound of their output's size.
    pub fn indentation_bytes(&self) -> u64 {
        self.depth_sum.saturating_mul(4)
    }
}

/// The nesting of every function and entry point of `module`. Iterative: the IR may nest tens
/// of thousands of levels.
pub fn of(module: &Module) -> Nesting {
    let mut n = Nesting::default();
    let bodies = module
        .functions
        .iter()
        .map(|(_, f)| &f.body)
        .chain(module.entry_points.iter().map(|e| &e.function.body));
    let mut stack: Vec<(&Block, usize)> = bodies.map(|b| (b, 0)).collect();
    while let Some((block, depth)) = stack.pop() {
        n.max_depth = n.max_depth.max(depth);
        for statement in block.iter() {
            n.statements += 1;
            n.depth_sum = n.depth_sum.saturating_add(depth as u64);
            if matches!(
                statement,
                Statement::Block(_)
                    | Statement::If { .. }
                    | Statement::Switch { .. }
                    | Statement::Loop { .. }
            ) {
                n.blocks += 1;
            }
            match statement {
                Statement::Block(b) => stack.push((b, depth + 1)),
                Statement::If { accept, reject, .. } => {
                    stack.push((accept, depth + 1));
                    stack.push((reject, depth + 1));
                }
                Statement::Switch { cases, .. } => {
                    stack.extend(cases.iter().map(|c| (&c.body, depth + 1)));
                }
                Statement::Loop {
                    body, continuing, ..
                } => {
                    stack.push((body, depth + 1));
                    stack.push((continuing, depth + 1));
                }
                _ => {}
            }
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    fn module(body: &str) -> Module {
        let src = format!(
            "#version 450\nlayout(location = 0) in float v;\nlayout(location = 0) out vec4 o;\nvoid main() {{\n{body}\n}}\n"
        );
        naga::front::glsl::Frontend::default()
            .parse(
                &naga::front::glsl::Options::from(naga::ShaderStage::Fragment),
                &src,
            )
            .unwrap()
    }

    #[test]
    fn a_chain_of_arms_nests_one_level_an_arm() {
        let flat = of(&module("o = vec4(v);"));
        assert_eq!(flat.max_depth, 0);
        let mut chain = String::from("float x = 0.0;\nif (v > 0.0) x = 1.0;");
        for i in 1..10 {
            chain.push_str(&format!(" else if (v > {i}.0) x = {i}.0;"));
        }
        chain.push_str("\no = vec4(x);");
        let n = of(&module(&chain));
        // The first `if`'s blocks are at depth 1, the tenth arm's at depth 10.
        assert_eq!(n.max_depth, 10);
        assert_eq!(n.blocks, 10);
        // Braces are a block of their own: one level more.
        let braced = of(&module("if (v > 0.0) { o = vec4(v); }"));
        assert_eq!(braced.max_depth, 2);
        assert!(n.depth_sum > 45, "{n:?}");
        // A `?:` chain is lowered to nested `if`s as well.
        let ternary = format!(
            "float x = {}0.0;\no = vec4(x);",
            (0..10)
                .map(|i| format!("v > {i}.0 ? {i}.0 : "))
                .collect::<String>()
        );
        assert_eq!(of(&module(&ternary)).max_depth, 10);
    }
}
