//! Free nilpotent Lie algebras on a Lyndon basis.
//!
//! The free nilpotent Lie algebra `f(G, S)` on `G` generators of step `S` is
//! the free Lie algebra on `G` letters modulo all brackets of more than `S`
//! letters. A basis is given by the Lyndon words `w` of length at most `S`
//! with their standard bracketing `P(w) = [P(u), P(v)]`, where `w = uv` and
//! `v` is the longest proper Lyndon suffix. The number of basis elements of
//! degree `d` is Witt's formula `(1/d) sum_{e | d} mu(e) G^(d/e)`
//! (2, 1, 2, 3, 6, 9, 18, ... for `G = 2`).
//!
//! Structure constants are computed, never tabulated: each `P(w)` is
//! expanded in the free associative algebra, the bracket of two basis
//! elements is the commutator of their expansions, and it is written back in
//! the Lyndon basis by the triangularity `P(w) = w + (words greater than
//! w)`: the lexicographically least word of a Lie polynomial is the Lyndon
//! word of its leading basis element.
//!
//! # Examples
//!
//! ```
//! use lie_core::free_nilpotent::{free_nilpotent, witt_dimension};
//!
//! let f = free_nilpotent(2, 4).unwrap();
//! assert_eq!(f.algebra.dim(), 2 + 1 + 2 + 3);
//! assert_eq!(witt_dimension(2, 5), 6);
//! assert_eq!(f.brackets[5], "[a1,[a1,[a1,a2]]]");
//! assert_eq!(f.algebra.step(), Some(4));
//! ```

use std::collections::{BTreeMap, HashMap};

use crate::Error;
use crate::LieAlgebra;
use crate::Rational;

/// Largest dimension the catalogue builds (the structure theory is exact
/// and at least quadratic in the dimension).
pub const MAX_DIMENSION: usize = 400;

/// A free nilpotent Lie algebra with the description of its basis.
#[derive(Clone, Debug)]
pub struct FreeNilpotent {
    /// The algebra, basis `a1..an`: generators first, then by degree and
    /// lexicographic order of the Lyndon words.
    pub algebra: LieAlgebra,
    /// The Lyndon word of each basis element, as generator indices.
    pub words: Vec<Vec<u8>>,
    /// Each basis element as a bracket of generators, e.g. `[a1,[a1,a2]]`.
    pub brackets: Vec<String>,
    /// The degree (number of letters) of each basis element.
    pub degrees: Vec<usize>,
}

/// Witt's formula: the dimension of the degree-`d` part of the free Lie
/// algebra on `g` generators.
pub fn witt_dimension(g: usize, d: usize) -> usize {
    if d == 0 {
        return 0;
    }
    let mut sum: i128 = 0;
    for e in 1..=d {
        if d % e == 0 {
            sum += mobius(e) as i128 * (g as i128).pow((d / e) as u32);
        }
    }
    (sum / d as i128) as usize
}

fn mobius(mut n: usize) -> i32 {
    let mut m = 1;
    let mut p = 2;
    while p * p <= n {
        if n % p == 0 {
            n /= p;
            if n % p == 0 {
                return 0;
            }
            m = -m;
        }
        p += 1;
    }
    if n > 1 {
        m = -m;
    }
    m
}

/// All Lyndon words over `0..g` of length at most `s`, in lexicographic
/// order (Duval's algorithm).
pub fn lyndon_words(g: usize, s: usize) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    if g == 0 || s == 0 {
        return out;
    }
    let mut w: Vec<u8> = vec![0];
    loop {
        out.push(w.clone());
        // Repeat w to length s, then increment the last letter that is not
        // maximal, dropping the rest.
        let m = w.len();
        while w.len() < s {
            let c = w[w.len() - m];
            w.push(c);
        }
        while let Some(&last) = w.last() {
            if last as usize == g - 1 {
                w.pop();
            } else {
                break;
            }
        }
        match w.last_mut() {
            Some(last) => *last += 1,
            None => return out,
        }
    }
}

/// The standard factorisation `w = u v` of a Lyndon word, as the indices
/// of `u` and `v` among the words; `None` for a letter.
pub type Split = Option<(usize, usize)>;

/// The Lyndon words on `g` letters up to length `s`, by length then
/// lexicographically, each with its standard factorisation `w = u v` (the
/// indices of `u` and `v`, `v` the longest proper Lyndon suffix; `None` for
/// a letter), so that the bracket `P(w) = [P(u), P(v)]` is built from
/// earlier ones: a Hall basis of the free Lie algebra, without its
/// expansion in the free associative algebra.
///
/// # Examples
///
/// ```
/// use lie_core::free_nilpotent::lyndon_factorisations;
///
/// let (words, split) = lyndon_factorisations(2, 3);
/// assert_eq!(words, vec![vec![0], vec![1], vec![0, 1], vec![0, 0, 1], vec![0, 1, 1]]);
/// // [a1, [a1, a2]] and [[a1, a2], a2]
/// assert_eq!(split[3], Some((0, 2)));
/// assert_eq!(split[4], Some((2, 1)));
/// ```
pub fn lyndon_factorisations(g: usize, s: usize) -> (Vec<Vec<u8>>, Vec<Split>) {
    let mut words = lyndon_words(g, s);
    words.sort_by(|a, b| a.len().cmp(&b.len()).then_with(|| a.cmp(b)));
    let index: HashMap<&[u8], usize> = words
        .iter()
        .enumerate()
        .map(|(i, w)| (w.as_slice(), i))
        .collect();
    let split = words
        .iter()
        .map(|w| {
            (w.len() > 1).then(|| {
                let k = (1..w.len())
                    .find(|&k| index.contains_key(&w[k..]))
                    .expect("a Lyndon word of length > 1 has a proper Lyndon suffix");
                (index[&w[..k]], index[&w[k..]])
            })
        })
        .collect();
    (words, split)
}

/// A non-commutative polynomial: words (as letter indices) with rational
/// coefficients, no zero coefficients.
pub type NcPoly = BTreeMap<Vec<u8>, Rational>;

/// `a b` in the free associative algebra, dropping words longer than
/// `max_len`.
pub fn nc_mul(a: &NcPoly, b: &NcPoly, max_len: usize) -> NcPoly {
    let mut out = NcPoly::new();
    for (u, c) in a {
        for (v, d) in b {
            if u.len() + v.len() > max_len {
                continue;
            }
            let mut uv = u.clone();
            uv.extend_from_slice(v);
            nc_add(&mut out, uv, c * d);
        }
    }
    out.retain(|_, c| !c.is_zero());
    out
}

/// `p += c w`.
pub fn nc_add(p: &mut NcPoly, w: Vec<u8>, c: Rational) {
    let e = p.entry(w).or_insert(Rational::ZERO);
    *e = &*e + &c;
}

/// `a b - b a`.
pub fn commutator(a: &NcPoly, b: &NcPoly) -> NcPoly {
    let mut out = NcPoly::new();
    for (u, c) in a {
        for (v, d) in b {
            let cd = c * d;
            let mut uv = u.clone();
            uv.extend_from_slice(v);
            nc_add(&mut out, uv, cd.clone());
            let mut vu = v.clone();
            vu.extend_from_slice(u);
            nc_add(&mut out, vu, -cd);
        }
    }
    out.retain(|_, c| !c.is_zero());
    out
}

/// The Lyndon basis of the free Lie algebra on `g` letters, up to degree
/// `s`: the words, their standard factorisations and their expansions in
/// the free associative algebra.
#[derive(Clone, Debug)]
pub struct LyndonBasis {
    /// The Lyndon words, by degree then lexicographically.
    pub words: Vec<Vec<u8>>,
    /// For words of length > 1, the indices of the standard factorisation
    /// `w = u v`, so that `P(w) = [P(u), P(v)]`.
    pub split: Vec<Option<(usize, usize)>>,
    /// `P(w)` expanded in the free associative algebra.
    pub expansions: Vec<NcPoly>,
    index: HashMap<Vec<u8>, usize>,
}

impl LyndonBasis {
    /// The basis on `g` letters up to degree `s`.
    pub fn new(g: usize, s: usize) -> LyndonBasis {
        let (words, split) = lyndon_factorisations(g, s);
        let mut expansions: Vec<NcPoly> = Vec::with_capacity(words.len());
        for (w, sp) in words.iter().zip(&split) {
            match *sp {
                None => {
                    let mut p = NcPoly::new();
                    p.insert(w.clone(), Rational::ONE);
                    expansions.push(p);
                }
                Some((iu, iv)) => {
                    let c = commutator(&expansions[iu], &expansions[iv]);
                    expansions.push(c);
                }
            }
        }
        let index = words
            .iter()
            .enumerate()
            .map(|(i, w)| (w.clone(), i))
            .collect();
        LyndonBasis {
            words,
            split,
            expansions,
            index,
        }
    }

    /// The number of basis elements.
    pub fn len(&self) -> usize {
        self.words.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
    }

    /// The coefficients of a Lie polynomial (all of whose words have length
    /// at most the basis degree) in the basis, by the triangularity
    /// `P(w) = w + (greater words)`; `None` if `p` is not a Lie polynomial.
    pub fn decompose(&self, p: &NcPoly) -> Option<Vec<Rational>> {
        let mut p = p.clone();
        p.retain(|_, c| !c.is_zero());
        let mut v = vec![Rational::ZERO; self.len()];
        while let Some((w, c)) = p.iter().next().map(|(w, c)| (w.clone(), c.clone())) {
            let k = *self.index.get(&w)?;
            for (u, d) in &self.expansions[k] {
                nc_add(&mut p, u.clone(), -(&c * d));
            }
            p.retain(|_, c| !c.is_zero());
            v[k] = c;
        }
        Some(v)
    }

    /// Each basis element as a bracket of letters named `names[letter]`,
    /// e.g. `[a1,[a1,a2]]`.
    pub fn bracket_strings(&self, names: &[String]) -> Vec<String> {
        bracket_strings(&self.words, &self.split, names)
    }
}

/// The brackets of Lyndon words with their factorisations (as
/// [`lyndon_factorisations`] gives them), letters named `names[letter]`:
/// e.g. `[a1,[a1,a2]]`.
pub fn bracket_strings(words: &[Vec<u8>], split: &[Split], names: &[String]) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(words.len());
    for (w, sp) in words.iter().zip(split) {
        let s = match sp {
            None => names[w[0] as usize].clone(),
            Some((u, v)) => format!("[{},{}]", out[*u], out[*v]),
        };
        out.push(s);
    }
    out
}

/// Builds `f(g, s)` (see the module docs).
///
/// # Errors
///
/// [`Error::CatalogueParameter`] if `g == 0`, `s == 0`, or the dimension
/// would exceed [`MAX_DIMENSION`].
pub fn free_nilpotent(g: usize, s: usize) -> Result<FreeNilpotent, Error> {
    let name = format!("free-nilpotent:{g},{s}");
    if g == 0 {
        return Err(Error::CatalogueParameter {
            name,
            detail: "a free nilpotent algebra needs at least one generator (G >= 1)".into(),
        });
    }
    if s == 0 {
        return Err(Error::CatalogueParameter {
            name,
            detail: "the step must be at least 1 (S >= 1)".into(),
        });
    }
    if g > 26 {
        return Err(Error::CatalogueParameter {
            name,
            detail: "at most 26 generators are supported".into(),
        });
    }
    let mut dim = 0usize;
    for d in 1..=s {
        dim = dim.saturating_add(witt_dimension(g, d));
        if dim > MAX_DIMENSION || d > 64 {
            return Err(Error::CatalogueParameter {
                name,
                detail: format!(
                    "the dimension exceeds {MAX_DIMENSION} (Witt's formula); choose fewer generators or a lower step"
                ),
            });
        }
    }
    let basis = LyndonBasis::new(g, s);
    let n = basis.len();
    let names: Vec<String> = (1..=n).map(|i| format!("a{i}")).collect();
    let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut table = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            if basis.words[i].len() + basis.words[j].len() > s {
                continue;
            }
            let p = commutator(&basis.expansions[i], &basis.expansions[j]);
            let v = basis
                .decompose(&p)
                .expect("the bracket of Lie polynomials is a Lie polynomial");
            if v.iter().any(|c| !c.is_zero()) {
                table.push((i, j, v));
            }
        }
    }
    let algebra = LieAlgebra::from_brackets(&name, &name_refs, &table)?;
    let degrees = basis.words.iter().map(Vec::len).collect();
    let brackets = basis.bracket_strings(&names[..g]);
    Ok(FreeNilpotent {
        algebra,
        words: basis.words,
        brackets,
        degrees,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn witt_numbers() {
        let two: Vec<usize> = (1..=8).map(|d| witt_dimension(2, d)).collect();
        assert_eq!(two, vec![2, 1, 2, 3, 6, 9, 18, 30]);
        let three: Vec<usize> = (1..=4).map(|d| witt_dimension(3, d)).collect();
        assert_eq!(three, vec![3, 3, 8, 18]);
    }

    #[test]
    fn lyndon_words_counts_match_witt() {
        for g in 1..=3 {
            let w = lyndon_words(g, 6);
            for d in 1..=6 {
                assert_eq!(
                    w.iter().filter(|x| x.len() == d).count(),
                    witt_dimension(g, d)
                );
            }
        }
    }

    #[test]
    fn bad_parameters() {
        assert!(
            free_nilpotent(0, 3)
                .unwrap_err()
                .to_string()
                .contains("at least one generator")
        );
        assert!(free_nilpotent(2, 0).is_err());
        assert!(
            free_nilpotent(3, 12)
                .unwrap_err()
                .to_string()
                .contains("exceeds")
        );
    }
}
