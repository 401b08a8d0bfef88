//! What a run finds once and would otherwise find again for every permutation: the files free
//! of forbidden characters, and the expanded texts within the bounds ([`Expanded::check_bounds`],
//! keyed by [`Expanded::bounds_key`]). Only passes are kept: a failure is found again, with its
//! place, each time. A clone of the set gets a copy of its own.
//!
//! [`Expanded::check_bounds`]: crate::source::Expanded::check_bounds
//! [`Expanded::bounds_key`]: crate::source::Expanded::bounds_key

use std::sync::{Mutex, MutexGuard};

/// A set hashed with foldhash: a bounds key is a whole expanded text.
type HashSet<T> = std::collections::HashSet<T, foldhash::fast::RandomState>;

/// The largest expanded text whose pass is kept: beyond it a key costs more memory than its
/// scan costs time (a large text is rarely one of many permutations).
const MAX_KEPT_BYTES: usize = 1 << 18;

#[derive(Debug, Default)]
pub(super) struct Memo {
    /// The keys of the files found free of forbidden characters.
    clean_files: Mutex<HashSet<String>>,
    /// The bounds keys of the texts found within the bounds.
    in_bounds: Mutex<HashSet<String>>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Memo {
    pub(super) fn is_clean(&self, file: &str) -> bool {
        lock(&self.clean_files).contains(file)
    }

    pub(super) fn clean(&self, file: &str) {
        lock(&self.clean_files).insert(file.to_string());
    }

    pub(super) fn is_in_bounds(&self, key: &str) -> bool {
        lock(&self.in_bounds).contains(key)
    }

    pub(super) fn in_bounds(&self, key: String) {
        if key.len() <= MAX_KEPT_BYTES {
            lock(&self.in_bounds).insert(key);
        }
    }
}

impl Clone for Memo {
    fn clone(&self) -> Self {
        Memo {
            clean_files: Mutex::new(lock(&self.clean_files).clone()),
            in_bounds: Mutex::new(lock(&self.in_bounds).clone()),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::limits::{MAX_MACRO_TOKENS, MAX_NESTING};
    use crate::source::{ShaderSet, expand};

    fn set(text: &str) -> ShaderSet {
        ShaderSet::from_files("s", [("a.frag", text.to_string())])
    }

    fn n(value: &str) -> Vec<(String, String)> {
        vec![("N".to_string(), value.to_string())]
    }

    const PLAIN: &str =
        "#version 450\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(float(N)); }\n";

    #[test]
    fn light_counts_share_a_bounds_key_and_other_values_do_not() {
        let s = set(PLAIN);
        let key = |v: &str| expand(&s, "a.frag", &n(v)).unwrap().bounds_key();
        assert_eq!(key("3"), key("16"));
        assert_ne!(key("3"), key("x3"));
        assert_ne!(key("3"), key("3 + 1"));
        assert!(key("16").ends_with(PLAIN.split_once('\n').unwrap().1));
    }

    #[test]
    fn a_pass_is_kept_and_a_clone_has_its_own() {
        let s = set(PLAIN);
        let e = expand(&s, "a.frag", &n("2")).unwrap();
        assert!(!s.memo().is_in_bounds(&e.bounds_key()));
        e.check_bounds(&s).unwrap();
        assert!(s.memo().is_in_bounds(&e.bounds_key()));
        assert!(s.memo().is_clean("a.frag"));
        let clone = s.clone();
        clone.memo().in_bounds("another".into());
        assert!(clone.memo().is_in_bounds(&e.bounds_key()));
        assert!(!s.memo().is_in_bounds("another"));
    }

    #[test]
    fn a_text_past_the_bounds_fails_each_time_whatever_its_light_counts() {
        let deep = format!(
            "#version 450\nvoid main() {{ float x = {}N{}; }}\n",
            "(".repeat(MAX_NESTING + 1),
            ")".repeat(MAX_NESTING + 1)
        );
        let s = set(&deep);
        for v in ["1", "1", "2"] {
            let e = expand(&s, "a.frag", &n(v)).unwrap();
            assert!(e.check_bounds(&s).is_err(), "N={v}");
        }
    }

    /// `#version`, macros B0 to B40 (B0 is one token and each B doubles the one before, so
    /// B40 expands past any bound), then `rest`.
    fn bomb_then(rest: &str) -> String {
        let mut text = "#version 450\n#define B0 x\n".to_string();
        for k in 1..=40 {
            text.push_str(&format!("#define B{k} B{} B{}\n", k - 1, k - 1));
        }
        text + rest
    }

    #[test]
    fn a_define_whose_value_is_a_macro_is_not_passed_by_a_number_before_it() {
        let text = bomb_then("void main() { float y = N; }\n");
        const { assert!(1u64 << 40 > MAX_MACRO_TOKENS) };
        let s = set(&text);
        let check = |v: &str| expand(&s, "a.frag", &n(v)).unwrap().check_bounds(&s);
        assert!(check("1").is_ok());
        assert!(check("B40").is_err());
        assert!(check("7").is_ok());
    }

    #[test]
    fn a_define_named_by_a_number_is_no_macro_so_light_counts_pass_alike() {
        // A hostile review's shader: `#define 2 B40` made the light count 2 a bomb, and the
        // count checked first (by the threads' timing) decided for the others of its key.
        let text = bomb_then("#define 2 B40\nvoid main() { int y = N; }\n");
        for order in [["2", "0"], ["0", "2"]] {
            let s = set(&text);
            for v in order {
                let e = expand(&s, "a.frag", &n(v)).unwrap();
                assert!(e.check_bounds(&s).is_ok(), "N={v} after {order:?}");
            }
        }
    }
}
