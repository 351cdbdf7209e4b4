//! Adapted (Malcev-type) orderings of a basis.
//!
//! An ordering `b_1, ..., b_n` of the basis elements is *adapted* when
//! `[g, b_k] ⊂ span{b_(k+1), ..., b_n}` for every `k`: every tail
//! `span{b_k, ..., b_n}` is an ideal and `b_k` is central modulo the next
//! one. In such an order the coordinates of the second kind
//! `exp(x_1 b_1) ... exp(x_n b_n)` are a global chart whose relation to the
//! coordinates of the first kind is triangular and polynomial both ways,
//! so the group laws are exact polynomials. An adapted ordering of the
//! given basis exists only for nilpotent algebras (all `ad` are then
//! strictly triangular), and not for every basis of one.
//!
//! The ordering is found from the end: the last element must be central,
//! and each earlier one central modulo the span of those already placed.
//! The set of candidates only grows, so the greedy choice never fails when
//! an adapted ordering exists; among candidates the one latest in the
//! basis is placed last, so an already adapted basis keeps its order.
//!
//! # Examples
//!
//! ```
//! use lie_core::catalogue;
//!
//! let g4 = catalogue::rigid_body();
//! assert_eq!(g4.malcev_order(), Some(vec![0, 1, 2, 3]));
//! assert!(g4.is_adapted_order(&[1, 0, 2, 3]));
//! assert!(!g4.is_adapted_order(&[2, 0, 1, 3]));
//! assert_eq!(catalogue::sl2().malcev_order(), None);
//! ```

use crate::LieAlgebra;

impl LieAlgebra {
    /// An adapted ordering of the basis (as basis indices, in product
    /// order), or `None` if there is none (see the module docs).
    pub fn malcev_order(&self) -> Option<Vec<usize>> {
        // On the non-zero structure constants: `[g, a_e]` lies in the span
        // of the tail when every bracket in row `e` does.
        let n = self.dim();
        let mut in_tail = vec![false; n];
        let mut tail: Vec<usize> = Vec::new();
        while tail.len() < n {
            let next = (0..n).rev().filter(|&e| !in_tail[e]).find(|&e| {
                self.row(e)
                    .iter()
                    .all(|(_, entries)| entries.iter().all(|(k, _, _)| in_tail[*k]))
            })?;
            in_tail[next] = true;
            tail.push(next);
        }
        tail.reverse();
        Some(tail)
    }

    /// Whether `order` (basis indices, a permutation) is adapted:
    /// `[g, b_k] ⊂ span{b_(k+1), ..., b_n}` for all `k`.
    pub fn is_adapted_order(&self, order: &[usize]) -> bool {
        let n = self.dim();
        if order.len() != n {
            return false;
        }
        let mut position = vec![usize::MAX; n];
        for (k, &e) in order.iter().enumerate() {
            match position.get_mut(e) {
                Some(p) if *p == usize::MAX => *p = k,
                _ => return false,
            }
        }
        order.iter().enumerate().all(|(k, &e)| {
            self.row(e)
                .iter()
                .all(|(_, entries)| entries.iter().all(|(m, _, _)| position[*m] > k))
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::catalogue;

    #[test]
    fn catalogue_bases_are_adapted_or_not_nilpotent() {
        for name in [
            "heisenberg",
            "rigid-body",
            "kinematic-car",
            "chained:7",
            "free-nilpotent:2,5",
        ] {
            let g = catalogue::by_name(name).unwrap();
            let o = g.malcev_order().unwrap();
            assert!(g.is_adapted_order(&o), "{name}");
            assert_eq!(o, (0..g.dim()).collect::<Vec<_>>(), "{name}");
        }
        for name in ["se2", "so3", "sl2", "aff1"] {
            assert_eq!(
                catalogue::by_name(name).unwrap().malcev_order(),
                None,
                "{name}"
            );
        }
    }
}
