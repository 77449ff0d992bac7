//! Fragments held by nothing: the points whose intact bonds do not connect them, through any
//! chain of bonds, to a prescribed point (a support or the load patch).
//!
//! Why: on such a fragment the stiffness K has the fragment's rigid-body motions in its null
//! space, so its equilibrium position is undetermined, and whatever the preconditioner puts
//! into those motions (the coarse correction's hats straddle the fragment's edge) stays in
//! the Newton correction and moves the fragment, with nothing to bring it back. Pre-broken
//! clusters cut such pieces off the beam (38 points of the correlated λ = 12 mm beam of
//! `studies/correlation-beam.toml`, seed 0: single points whose bonds all broke and small
//! islands), and the crack cuts off more. A fragment carries no load in quasi-static
//! equilibrium (no force reaches it from the body), so the driver holds its points where they
//! are: they leave the free set, as a point whose bonds are all broken is a fragment of one
//! point. Their bonds keep whatever energy they hold; nothing does work on them.
//!
//! Cost: one union–find pass over the bonds, run when the bond set changes (at the start and
//! after each round of breaking), about one force pass.

use crate::solver::PdSystem;

/// `true` for each padded cell that is a present point held by nothing.
pub(crate) fn unheld(sys: &PdSystem, prescribed: &[usize]) -> Vec<bool> {
    let g = sys.grid;
    let l = &sys.lattice;
    let (nx, ny) = (g.nx, g.ny);
    let mut parent: Vec<u32> = (0..(nx * ny) as u32).collect();
    for band in &sys.bands {
        for (k, c) in sys.pairs.iter().enumerate() {
            for row in 0..band.rows {
                let j = band.j0 + row;
                let s0 = (k * band.rows + row) * nx;
                for i in 0..nx {
                    if band.state[s0 + i] == 0 {
                        continue;
                    }
                    // An intact bond has both ends inside the lattice (absent ends are state 0).
                    let p = j * nx + i;
                    let q = (j + c.b) * nx + (i as isize + c.a) as usize;
                    union(&mut parent, p as u32, q as u32);
                }
            }
        }
    }
    let mut held = vec![false; nx * ny];
    for &pad in prescribed {
        if let Some((i, j)) = l.cell_of(pad) {
            let r = find(&mut parent, (j * nx + i) as u32);
            held[r as usize] = true;
        }
    }
    let mut out = vec![false; l.cells()];
    let present = l.presence();
    for j in 0..ny {
        for i in 0..nx {
            let pad = l.index(i, j);
            if present[pad] {
                let r = find(&mut parent, (j * nx + i) as u32);
                out[pad] = !held[r as usize];
            }
        }
    }
    out
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let up = parent[parent[x as usize] as usize];
        parent[x as usize] = up;
        x = up;
    }
    x
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    // The smaller index becomes the root, so the result does not depend on the bond order.
    match ra.cmp(&rb) {
        std::cmp::Ordering::Less => parent[rb as usize] = ra,
        std::cmp::Ordering::Greater => parent[ra as usize] = rb,
        std::cmp::Ordering::Equal => {}
    }
}
