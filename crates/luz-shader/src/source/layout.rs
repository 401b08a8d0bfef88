//! How a project's folder of shaders is laid out: the stage of a file by glob (`*.vs` is a
//! vertex shader), and the entry points left out (`third_party/**`). Globs are matched against
//! a file's path under the shader root, `/`-separated; `*` matches across folders, so `*.vs`
//! matches `sub/a.vs` too. A file no stage glob matches takes the stage of its extension
//! ([`Stage::from_path`]).

use globset::{Glob, GlobBuilder, GlobMatcher, GlobSet, GlobSetBuilder};

use super::stage::Stage;

/// The stage rules and exclusions of a folder of shaders.
#[derive(Clone, Debug, Default)]
pub struct Layout {
    /// Each stage glob, as written, and its stage, in the order given: the first that
    /// matches wins.
    stages: Vec<(String, GlobMatcher, Stage)>,
    /// The exclusion globs, as written.
    excluded: Vec<String>,
    exclude: GlobSet,
}

/// A glob as a project file writes it: `{a,b}` alternatives, `**` for any folders.
fn glob(pattern: &str) -> Result<Glob, String> {
    GlobBuilder::new(pattern)
        .backslash_escape(true)
        .build()
        .map_err(|e| format!("`{pattern}` is not a glob: {}", e.kind()))
}

impl Layout {
    /// Files matching `pattern` are entry points of `stage`, ahead of the rules added later.
    pub fn add_stage(&mut self, pattern: &str, stage: Stage) -> Result<(), String> {
        let matcher = glob(pattern)?.compile_matcher();
        self.stages.push((pattern.to_string(), matcher, stage));
        Ok(())
    }

    /// Files matching `pattern` are not entry points (they can still be included).
    pub fn add_exclude(&mut self, pattern: &str) -> Result<(), String> {
        glob(pattern)?;
        self.excluded.push(pattern.to_string());
        let mut set = GlobSetBuilder::new();
        for p in &self.excluded {
            set.add(glob(p)?);
        }
        self.exclude = set.build().map_err(|e| e.to_string())?;
        Ok(())
    }

    /// The stage of the entry point at `path`, `None` if it is not one (excluded, or neither
    /// a stage glob nor its extension names a stage).
    pub fn stage_of(&self, path: &str) -> Option<Stage> {
        if self.exclude.is_match(path) {
            return None;
        }
        self.stage_by_glob(path).or_else(|| Stage::from_path(path))
    }

    /// The stage a glob gives `path`, if one matches it.
    pub fn stage_by_glob(&self, path: &str) -> Option<Stage> {
        self.stages
            .iter()
            .find(|(_, m, _)| m.is_match(path))
            .map(|(_, _, s)| *s)
    }

    /// Whether the layout is the default one (no glob).
    pub fn is_default(&self) -> bool {
        self.stages.is_empty() && self.excluded.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stage_glob_wins_over_the_extension_and_an_exclusion_over_both() {
        let mut layout = Layout::default();
        layout.add_stage("*.vs", Stage::Vertex).unwrap();
        layout.add_stage("*.fs", Stage::Fragment).unwrap();
        layout.add_stage("*.vert.glsl", Stage::Vertex).unwrap();
        layout.add_exclude("third_party/**").unwrap();
        assert_eq!(layout.stage_of("a.vs"), Some(Stage::Vertex));
        assert_eq!(layout.stage_of("deep/er/b.fs"), Some(Stage::Fragment));
        assert_eq!(layout.stage_of("c.vert.glsl"), Some(Stage::Vertex));
        assert_eq!(layout.stage_of("d.frag"), Some(Stage::Fragment));
        assert_eq!(layout.stage_of("lib.glsl"), None);
        assert_eq!(layout.stage_of("third_party/x.frag"), None);
        assert!(
            layout
                .add_stage("a[", Stage::Vertex)
                .unwrap_err()
                .contains("not a glob")
        );
        assert!(layout.add_exclude("{a").unwrap_err().contains("not a glob"));
    }
}
