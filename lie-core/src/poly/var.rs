//! Named variables of the polynomial engine.
//!
//! A [`Var`] is an interned name: cheap to copy, compare and hash, and the
//! same name always gives the same variable, so polynomials built in
//! different places (a group law in `x1..xn`, a Wei–Norman system in
//! `v1..vn`, `b1..bn`) combine without any shared context.
//!
//! # Examples
//!
//! ```
//! use lie_core::Var;
//!
//! let x = Var::new("x1");
//! assert_eq!(x, Var::new("x1"));
//! assert_eq!(x.name(), "x1");
//! ```

use std::collections::HashMap;
use std::fmt;
use std::sync::{OnceLock, RwLock};

/// An interned variable name.
///
/// Comparison of `Var`s is by interning order (fast, used for storage);
/// [`Var::name_cmp`] orders by name in natural order (`x2 < x10`, used for
/// printing).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(u32);

struct Interner {
    names: Vec<&'static str>,
    index: HashMap<&'static str, u32>,
}

fn interner() -> &'static RwLock<Interner> {
    static INTERNER: OnceLock<RwLock<Interner>> = OnceLock::new();
    INTERNER.get_or_init(|| {
        RwLock::new(Interner {
            names: Vec::new(),
            index: HashMap::new(),
        })
    })
}

impl Var {
    /// The variable called `name` (interned on first use).
    ///
    /// The caller is responsible for `name` being a valid identifier when
    /// the variable is to be printed and parsed back (a name of the
    /// expression syntax, `[A-Za-z_][A-Za-z0-9_]*`).
    pub fn new(name: &str) -> Var {
        if let Some(&i) = interner()
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .index
            .get(name)
        {
            return Var(i);
        }
        let mut w = interner().write().unwrap_or_else(|e| e.into_inner());
        if let Some(&i) = w.index.get(name) {
            return Var(i);
        }
        let leaked: &'static str = Box::leak(name.to_string().into_boxed_str());
        let i = w.names.len() as u32;
        w.names.push(leaked);
        w.index.insert(leaked, i);
        Var(i)
    }

    /// The variables `prefix1 .. prefixN`.
    pub fn indexed(prefix: &str, n: usize) -> Vec<Var> {
        (1..=n).map(|i| Var::new(&format!("{prefix}{i}"))).collect()
    }

    /// The name of the variable.
    pub fn name(self) -> &'static str {
        interner().read().unwrap_or_else(|e| e.into_inner()).names[self.0 as usize]
    }

    /// Orders by name, with digit runs compared as numbers (`x2 < x10`).
    pub fn name_cmp(self, other: Var) -> std::cmp::Ordering {
        natural_cmp(self.name(), other.name())
    }
}

impl fmt::Display for Var {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Debug for Var {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Whether `s` is an identifier of the expression syntax:
/// `[A-Za-z_][A-Za-z0-9_]*`.
pub(crate) fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Natural order of names: runs of digits compare as numbers.
pub(crate) fn natural_cmp(a: &str, b: &str) -> std::cmp::Ordering {
    use std::cmp::Ordering;
    let (ab, bb) = (a.as_bytes(), b.as_bytes());
    let (mut i, mut j) = (0, 0);
    while i < ab.len() && j < bb.len() {
        if ab[i].is_ascii_digit() && bb[j].is_ascii_digit() {
            let si = i;
            while i < ab.len() && ab[i].is_ascii_digit() {
                i += 1;
            }
            let sj = j;
            while j < bb.len() && bb[j].is_ascii_digit() {
                j += 1;
            }
            let na = a[si..i].trim_start_matches('0');
            let nb = b[sj..j].trim_start_matches('0');
            let c = na.len().cmp(&nb.len()).then_with(|| na.cmp(nb));
            if c != Ordering::Equal {
                return c;
            }
        } else {
            let c = ab[i].cmp(&bb[j]);
            if c != Ordering::Equal {
                return c;
            }
            i += 1;
            j += 1;
        }
    }
    (ab.len() - i).cmp(&(bb.len() - j)).then_with(|| a.cmp(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn natural_order() {
        let mut v = vec!["x10", "x2", "b1", "x1", "theta"];
        v.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(v, vec!["b1", "theta", "x1", "x2", "x10"]);
    }

    #[test]
    fn identifiers() {
        assert!(is_identifier("x_1"));
        assert!(is_identifier("_a"));
        assert!(!is_identifier("1a"));
        assert!(!is_identifier(""));
        assert!(!is_identifier("a-b"));
    }
}
