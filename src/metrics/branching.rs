//! Branches of the skeleton: branch count with spur pruning, main path and its length,
//! branch point, and the branching time of a series of snapshots.
//!
//! The skeleton is a graph (8-neighbourhood, edge lengths Δx and √2·Δx). From the root (the
//! skeleton point nearest the notch tip) a shortest-path tree is grown; loops of the skeleton
//! (around fragments larger than a horizon) are cut where the two ways round meet, and such cut
//! ends are *not* crack tips: tips are skeleton end points (at most one skeleton neighbour),
//! plus the point farthest from the root.
//!
//! Path lengths use chords: the distance of a point is that of its ancestor `k` tree steps
//! back plus the straight distance to it. The 8-neighbour metric alone over-counts a straight
//! crack at 22.5° by 8 %; chords over `k` steps remove the staircase and leave an error of a
//! fraction of Δx per chord (see [`chord_steps`]).
//!
//! Branches follow the elder rule (persistence pruning): at every junction the sub-tree
//! reaching the farthest tip continues the branch it is on, and each other sub-tree starts a
//! new branch, from the junction to its farthest tip. The longest branch runs from the root to
//! the farthest tip and always counts. Another branch counts when it protrudes at least the
//! pruning length 2δ beyond the crack's inscribed disc at its junction (its length less the
//! distance from the junction to the crack's edge). Skeleton spurs of a ragged band reach out
//! to its edge, i.e. about one inscribed radius, and in a wide damaged zone a bump of the edge
//! grows a spur all the way to the zone's centre line, again about one inscribed radius long;
//! neither protrudes. A split that PD resolves runs at least a horizon or two before its two
//! faces stop interacting, hence 2δ. Without the radius term the rule is the same as
//! repeatedly removing the shortest end branch while it is shorter than 2δ and counting the
//! end points other than the root afterwards, but it does not depend on the order of removal.

use super::field::CellGrid;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Result of the skeleton analysis.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SkeletonBranches {
    /// Length of the main path from the notch tip to the crack tip (m).
    pub length: f64,
    /// Number of branches (main branch included).
    pub count: usize,
    /// Junction, on the main path and nearest the root, where a counted branch leaves it.
    pub branch_point: Option<(f64, f64)>,
    /// Skeleton end points of the counted branches, the longest first.
    pub tips: Vec<(f64, f64)>,
    /// Skeleton points of the main path, from the root to its end (the point nearest the crack
    /// tip), in order.
    pub main_path: Vec<(f64, f64)>,
    /// Index in `main_path` of `branch_point`.
    pub split_index: Option<usize>,
    /// With two or more branches: each counted branch's skeleton points from where it starts
    /// (the longest: the branch point; the others: their junction) to its tip, in `tips` order.
    /// Empty for an unbranched crack.
    pub branch_paths: Vec<Vec<(f64, f64)>>,
}

/// Number of tree steps spanned by a chord: about a horizon (`delta / dx`), clamped to
/// 4..=12. Over k steps a digital straight line deviates from its chord by at most about
/// 0.5·Δx, so each chord is short by at most ~(0.5·Δx)²/(k·Δx); curvature errors (a chord
/// of length ℓ on a path of radius R is short by ℓ³/(24R²)) stay negligible for cracks
/// curved on scales larger than the horizon.
pub(crate) fn chord_steps(delta: f64, dx: f64) -> usize {
    let k = (delta / dx).round();
    if k.is_finite() {
        (k as usize).clamp(4, 12)
    } else {
        4
    }
}

/// Analyses the skeleton made of `cells` (padded indices, one 8-connected set). `notch` is the notch
/// tip, `crack_tip` the crack tip found on the crack set (the main path runs from the root to
/// the skeleton point nearest it), `prune` the pruning length (m), `k` the chord span in steps.
pub(crate) fn analyse_skeleton(
    lat: &CellGrid,
    cells: &[usize],
    radius: &[f64],
    notch: (f64, f64),
    crack_tip: (f64, f64),
    prune: f64,
    k: usize,
) -> Option<SkeletonBranches> {
    let n = cells.len();
    if n == 0 || radius.len() != n {
        return None;
    }
    let mut id = vec![u32::MAX; lat.len];
    for (a, &p) in cells.iter().enumerate() {
        id[p] = a as u32;
    }
    let pos: Vec<(f64, f64)> = cells.iter().map(|&p| lat.centre(p)).collect();
    let ring = lat.ring();
    let nearest = |target: (f64, f64)| {
        let d = |a: usize| (pos[a].0 - target.0).hypot(pos[a].1 - target.1);
        (1..n).fold(0, |best, a| if d(a) < d(best) { a } else { best })
    };

    // Root: skeleton point nearest the notch tip (first in order on ties).
    let root = nearest(notch);

    // Dijkstra on the 8-neighbour graph, integer weights 1000 / 1414 (exact ordering, no
    // floating-point comparisons).
    let mut dist = vec![u64::MAX; n];
    let mut parent = vec![u32::MAX; n];
    let mut order = Vec::with_capacity(n);
    let mut heap = BinaryHeap::new();
    dist[root] = 0;
    heap.push(Reverse((0u64, root as u32)));
    let mut done = vec![false; n];
    while let Some(Reverse((d, a))) = heap.pop() {
        let a = a as usize;
        if done[a] {
            continue;
        }
        done[a] = true;
        order.push(a);
        let p = cells[a];
        for (r, &o) in ring.iter().enumerate() {
            let b = id[CellGrid::step(p, o)];
            if b == u32::MAX {
                continue;
            }
            let b = b as usize;
            let nd = d + if r % 2 == 0 { 1000 } else { 1414 };
            if nd < dist[b] {
                dist[b] = nd;
                parent[b] = a as u32;
                heap.push(Reverse((nd, b as u32)));
            }
        }
    }
    let degree: Vec<usize> = cells
        .iter()
        .map(|&p| {
            ring.iter()
                .filter(|&&o| id[CellGrid::step(p, o)] != u32::MAX)
                .count()
        })
        .collect();

    // Chord distances from the root along the tree (parents come before children in `order`).
    let mut s = vec![0.0f64; n];
    for &a in order.iter().skip(1) {
        let mut b = a;
        for _ in 0..k {
            let pb = parent[b];
            if pb == u32::MAX {
                break;
            }
            b = pb as usize;
        }
        s[a] = s[b] + (pos[a].0 - pos[b].0).hypot(pos[a].1 - pos[b].1);
    }

    // Farthest reached point: a tip even when it is not an end point (a cut loop).
    let far = order
        .iter()
        .copied()
        .fold(root, |f, a| if s[a] > s[f] { a } else { f });
    let is_tip = |a: usize| a != root && (degree[a] <= 1 || a == far);

    // Elder rule, children before parents: best[a] = farthest tip in the sub-tree of a.
    let mut best: Vec<Option<usize>> = vec![None; n];
    let mut secondary: Vec<(usize, usize)> = Vec::new(); // (junction, tip)
    for &a in order.iter().rev() {
        if is_tip(a) {
            best[a] = merge(best[a], Some(a), &s, a, &mut secondary);
        }
        if parent[a] != u32::MAX {
            let pa = parent[a] as usize;
            best[pa] = merge(best[pa], best[a], &s, pa, &mut secondary);
        }
    }
    // A branch counts when it protrudes at least `prune` beyond the inscribed disc of the
    // crack at its junction.
    let significant = |j: usize, t: usize| s[t] - s[j] - radius[j] >= prune;
    let longest = best[root].unwrap_or(root);
    // Counted branches as (junction, tip); the longest branch's junction is the branch point,
    // known once the main path is.
    let mut counted: Vec<(Option<usize>, usize)> = vec![(None, longest)];
    counted.extend(
        secondary
            .iter()
            .filter(|&&(j, t)| significant(j, t))
            .map(|&(j, t)| (Some(j), t)),
    );
    let tips: Vec<usize> = counted.iter().map(|&(_, t)| t).collect();

    // Main path: root to the skeleton point nearest the crack tip.
    let nearest_tip = nearest(crack_tip);
    let end = if dist[nearest_tip] != u64::MAX {
        nearest_tip
    } else {
        longest
    };
    let mut on_main = vec![false; n];
    let mut path = Vec::new();
    let mut a = end;
    loop {
        on_main[a] = true;
        path.push(a);
        if parent[a] == u32::MAX {
            break;
        }
        a = parent[a] as usize;
    }
    path.reverse();
    // The path starts at the notch tip itself: its first chord joins the notch tip to the
    // path point k steps beyond the root instead of the root to that point (the root sits up
    // to ~2Δx ahead of a flat notch end, or half a spacing beside a tip between rows), and it
    // ends at the crack tip.
    let first = path[k.min(path.len() - 1)];
    let from_notch = (pos[first].0 - notch.0).hypot(pos[first].1 - notch.1);
    let to_tip = (pos[end].0 - crack_tip.0).hypot(pos[end].1 - crack_tip.1);
    let length = s[end] - s[first] + from_notch + to_tip;

    // First split: where a counted tip's path leaves the main path, at least `prune` before
    // that tip; the nearest such point to the root.
    let mut split: Option<usize> = None;
    for &t in &tips {
        let mut j = t;
        while !on_main[j] && parent[j] != u32::MAX {
            j = parent[j] as usize;
        }
        if on_main[j] && significant(j, t) && split.is_none_or(|f| s[j] < s[f]) {
            split = Some(j);
        }
    }
    let split_index = split.and_then(|f| path.iter().position(|&a| a == f));
    // Tree path from `t` up to `stop` (or the root), returned from `stop` to `t`.
    let up_to = |t: usize, stop: Option<usize>| {
        let mut out = vec![pos[t]];
        let mut a = t;
        while Some(a) != stop && parent[a] != u32::MAX {
            a = parent[a] as usize;
            out.push(pos[a]);
        }
        out.reverse();
        out
    };
    let branch_paths = if tips.len() >= 2 {
        counted
            .iter()
            .map(|&(j, t)| up_to(t, j.or(split)))
            .collect()
    } else {
        Vec::new()
    };
    Some(SkeletonBranches {
        length: if length.is_finite() { length } else { s[end] },
        count: tips.len(),
        branch_point: split.map(|f| pos[f]),
        tips: tips.iter().map(|&t| pos[t]).collect(),
        main_path: path.iter().map(|&a| pos[a]).collect(),
        split_index,
        branch_paths,
    })
}

/// Merges the farthest tip `incoming` of a sub-tree into the best tip `current` at node
/// `junction`; the loser (if any) becomes a secondary branch starting at `junction`.
fn merge(
    current: Option<usize>,
    incoming: Option<usize>,
    s: &[f64],
    junction: usize,
    secondary: &mut Vec<(usize, usize)>,
) -> Option<usize> {
    match (current, incoming) {
        (None, x) | (x, None) => x,
        (Some(c), Some(i)) => {
            // Farther tip wins; exact ties go to the lower index (deterministic).
            let i_wins = s[i] > s[c] || (s[i] == s[c] && i < c);
            let (win, lose) = if i_wins { (i, c) } else { (c, i) };
            secondary.push((junction, lose));
            Some(win)
        }
    }
}

/// Branching time of a series of (time, branch count) samples: the first sample time from
/// which the count stays ≥ 2 until the last sample; `None` when the last sample has fewer
/// than two branches (a run "has branched" exactly when this is `Some`).
///
/// Samples are taken in time order (a copy is sorted; samples with a non-finite time are
/// ignored). A count that rises to 2, drops back to 1 and rises again gives the last onset:
/// a transient split whose branch then stopped or fell below the pruning length does not
/// count as branching.
pub fn branching_time(series: &[(f64, usize)]) -> Option<f64> {
    let mut samples: Vec<(f64, usize)> =
        series.iter().copied().filter(|s| s.0.is_finite()).collect();
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut onset = None;
    for &(t, count) in samples.iter().rev() {
        if count >= 2 {
            onset = Some(t);
        } else {
            break;
        }
    }
    onset
}
