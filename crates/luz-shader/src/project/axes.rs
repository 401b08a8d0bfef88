//! Permutation axes, as Unreal's permutation domains: a rule names the shaders it is for (by
//! glob), the axes it spans (each a define and its values), and the combinations never
//! shipped (`skip`). A shader takes the axes of every rule that matches it.

use globset::GlobSet;

/// One define and the values a shader is compiled with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Axis {
    pub name: String,
    pub values: Vec<String>,
}

/// A combination never built: each named axis at one of the values listed. It skips a
/// combination that has all of them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skip(pub Vec<(String, Vec<String>)>);

impl Skip {
    /// Whether `combination` (each axis with its value) is one this rule skips.
    pub fn skips(&self, combination: &[(String, String)]) -> bool {
        self.0.iter().all(|(axis, values)| {
            combination
                .iter()
                .any(|(name, value)| name == axis && values.contains(value))
        })
    }
}

/// One `[[permutations]]` of a project file.
#[derive(Clone, Debug)]
pub struct Rule {
    /// The globs as written: shader paths under the root.
    pub patterns: Vec<String>,
    pub(super) matcher: GlobSet,
    /// The light-count axes (each light kind's count define 0..=N and FOG, those the shader
    /// reads), when the rule has them.
    pub lights: Option<u32>,
    pub axes: Vec<Axis>,
    pub skip: Vec<Skip>,
    /// The line of the project file the rule starts on (0 for the default rule).
    pub line: usize,
}

impl Rule {
    /// Whether the rule is for the shader at `path` (under the root).
    pub fn matches(&self, path: &str) -> bool {
        self.matcher.is_match(path)
    }

    /// Every combination of the rule's axes, in order (the first axis varies slowest), less
    /// those a skip names. One empty combination when the rule has no axes.
    pub fn combinations(&self) -> Vec<Vec<(String, String)>> {
        let mut out: Vec<Vec<(String, String)>> = vec![Vec::new()];
        for axis in &self.axes {
            out = out
                .into_iter()
                .flat_map(|c| {
                    axis.values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push((axis.name.clone(), v.clone()));
                        c
                    })
                })
                .collect();
        }
        out.retain(|c| !self.skip.iter().any(|s| s.skips(c)));
        out
    }

    /// How many combinations the axes span before any skip (to refuse a huge matrix before
    /// it is built).
    pub fn span(&self) -> u128 {
        self.axes.iter().map(|a| a.values.len() as u128).product()
    }
}

/// The combinations of several rules' axes: each rule's own (its skips applied), crossed.
pub fn crossed<'a>(rules: impl IntoIterator<Item = &'a Rule>) -> Vec<Vec<(String, String)>> {
    let mut out: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for rule in rules {
        let own = rule.combinations();
        out = out
            .into_iter()
            .flat_map(|c| {
                own.iter().map(move |o| {
                    let mut c = c.clone();
                    c.extend(o.iter().cloned());
                    c
                })
            })
            .collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rule(axes: &[(&str, &[&str])], skip: &[&[(&str, &[&str])]]) -> Rule {
        let own = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        Rule {
            patterns: vec!["**".into()],
            matcher: GlobSet::empty(),
            lights: None,
            axes: axes
                .iter()
                .map(|(n, v)| Axis {
                    name: n.to_string(),
                    values: own(v),
                })
                .collect(),
            skip: skip
                .iter()
                .map(|s| Skip(s.iter().map(|(n, v)| (n.to_string(), own(v))).collect()))
                .collect(),
            line: 0,
        }
    }

    #[test]
    fn an_axis_of_three_values_triples_the_combinations_and_a_skip_removes_what_it_names() {
        let two = rule(&[("USE_SHADOWS", &["0", "1"])], &[]);
        assert_eq!(two.combinations().len(), 2);
        let six = rule(
            &[("USE_SHADOWS", &["0", "1"]), ("QUALITY", &["0", "1", "2"])],
            &[],
        );
        assert_eq!(six.combinations().len(), 6);
        assert_eq!(six.span(), 6);
        let skipped = rule(
            &[("USE_SHADOWS", &["0", "1"]), ("QUALITY", &["0", "1", "2"])],
            &[&[("USE_SHADOWS", &["0"]), ("QUALITY", &["1", "2"])]],
        );
        let left = skipped.combinations();
        assert_eq!(left.len(), 4);
        let pair = |s: &str, q: &str| {
            vec![
                ("USE_SHADOWS".into(), s.into()),
                ("QUALITY".into(), q.into()),
            ]
        };
        assert!(!left.contains(&pair("0", "1")) && !left.contains(&pair("0", "2")));
        assert!(left.contains(&pair("0", "0")) && left.contains(&pair("1", "2")));
        assert_eq!(crossed([&two, &skipped]).len(), 8);
        assert_eq!(crossed([]), vec![Vec::<(String, String)>::new()]);
    }
}
