//! Topology-preserving thinning of the crack to a one-point-wide skeleton.
//!
//! Directional thinning (Rosenfeld's four sub-cycles north, south, east, west): in each
//! sub-cycle the candidates are the crack points whose neighbour in that direction is not
//! crack, taken from the state at the start of the sub-cycle; a candidate is deleted when, at
//! that moment, it is an (8, 4)-simple point (deleting it changes neither the number of
//! 8-connected crack components nor the number of 4-connected holes) and not an end point
//! (it has at least two crack neighbours). Deleting one simple point at a time preserves the
//! topology exactly, so, unlike plain Zhang–Suen, two-point-thick diagonals and 2 × 2 blocks
//! never vanish. Peeling one layer per direction per cycle keeps the skeleton on the band's
//! centre line to within half a spacing.
//!
//! Only the current border points are visited, so the cost is the crack area plus the
//! perimeter times the number of cycles (about half the band thickness), not the lattice size
//! times the thickness.

use super::field::{CellGrid, RING};

/// Ring code of p: bit k set when the k-th neighbour of [`RING`] is in `member`.
pub(crate) fn ring_code(member: &[bool], p: usize, ring: &[isize; 8]) -> usize {
    let mut code = 0;
    for (k, &o) in ring.iter().enumerate() {
        if member[CellGrid::step(p, o)] {
            code |= 1 << k;
        }
    }
    code
}

/// Table of (8, 4)-simple configurations, indexed by ring code, computed from the definition:
/// the crack neighbours form exactly one 8-connected component and the non-crack cells of
/// the 3 × 3 neighbourhood (centre excluded) that are 4-adjacent to the centre lie in exactly
/// one 4-connected component of the ring.
fn simple_table() -> [bool; 256] {
    let mut table = [false; 256];
    for (code, entry) in table.iter_mut().enumerate() {
        let fg = |k: usize| code & (1 << k) != 0;
        // 8-components of the crack neighbours.
        let mut label = [usize::MAX; 8];
        let mut fg_components = 0;
        for start in 0..8 {
            if !fg(start) || label[start] != usize::MAX {
                continue;
            }
            fg_components += 1;
            let mut stack = vec![start];
            label[start] = start;
            while let Some(a) = stack.pop() {
                for b in 0..8 {
                    let (da, db) = (RING[a], RING[b]);
                    let cheb = (da.0 - db.0).abs().max((da.1 - db.1).abs());
                    if fg(b) && label[b] == usize::MAX && cheb == 1 {
                        label[b] = start;
                        stack.push(b);
                    }
                }
            }
        }
        // 4-components of the background ring cells that contain a 4-neighbour of the centre.
        let mut bg_label = [usize::MAX; 8];
        let mut bg_components = 0;
        for start in [0usize, 2, 4, 6] {
            if fg(start) || bg_label[start] != usize::MAX {
                continue;
            }
            bg_components += 1;
            let mut stack = vec![start];
            bg_label[start] = start;
            while let Some(a) = stack.pop() {
                for b in 0..8 {
                    let (da, db) = (RING[a], RING[b]);
                    let manhattan = (da.0 - db.0).abs() + (da.1 - db.1).abs();
                    if !fg(b) && bg_label[b] == usize::MAX && manhattan == 1 {
                        bg_label[b] = start;
                        stack.push(b);
                    }
                }
            }
        }
        *entry = fg_components == 1 && bg_components == 1;
    }
    table
}

/// Thins the crack `member` (padded mask over `cells`) in place; returns the skeleton cells.
pub(crate) fn thin(lat: &CellGrid, member: &mut [bool], cells: &[usize]) -> Vec<usize> {
    let simple = simple_table();
    let ring = lat.ring();
    // Ring indices of the four directions, in sub-cycle order: N, S, E, W.
    const DIRECTIONS: [usize; 4] = [2, 6, 0, 4];
    let four = [ring[0], ring[2], ring[4], ring[6]];
    // `border`: crack points that may still be deleted. A point that survives all four
    // directional sub-cycles while its neighbourhood stays unchanged can only become
    // deletable again when a neighbour is deleted, so it leaves the list until then (`age`
    // counts the sub-cycles survived since its neighbourhood last changed). This keeps the
    // cost at the perimeter per sub-cycle even when the skeleton itself is large.
    let mut listed = vec![false; lat.len];
    let mut age = vec![0u8; lat.len];
    let mut border: Vec<usize> = Vec::new();
    for &p in cells {
        if member[p] && four.iter().any(|&o| !member[CellGrid::step(p, o)]) && !listed[p] {
            listed[p] = true;
            border.push(p);
        }
    }
    let mut candidates = Vec::new();
    let mut deleted = Vec::new();
    let mut idle = 0;
    while idle < DIRECTIONS.len() && !border.is_empty() {
        for d in DIRECTIONS {
            let o = ring[d];
            candidates.clear();
            candidates.extend(
                border
                    .iter()
                    .copied()
                    .filter(|&p| member[p] && !member[CellGrid::step(p, o)]),
            );
            deleted.clear();
            for &p in &candidates {
                let code = ring_code(member, p, &ring);
                if code.count_ones() >= 2 && simple[code] {
                    member[p] = false;
                    deleted.push(p);
                }
            }
            idle = if deleted.is_empty() { idle + 1 } else { 0 };
            for &p in &border {
                age[p] = age[p].saturating_add(1);
            }
            for &p in &deleted {
                for &o8 in &ring {
                    let q = CellGrid::step(p, o8);
                    if member[q] {
                        age[q] = 0;
                        if !listed[q] {
                            listed[q] = true;
                            border.push(q);
                        }
                    }
                }
            }
            border.retain(|&p| {
                let keep = member[p] && usize::from(age[p]) < DIRECTIONS.len();
                if !keep {
                    listed[p] = false;
                }
                keep
            });
            if idle >= DIRECTIONS.len() {
                break;
            }
        }
    }
    cells.iter().copied().filter(|&p| member[p]).collect()
}
