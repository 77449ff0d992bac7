//! Vector operations of the solver over the padded lattice arrays: fixed-size chunks summed in
//! chunk order, so every reduction is the same on any number of threads.

use rayon::prelude::*;

/// Chunk length of the parallel reductions (independent of the thread count).
const CHUNK: usize = 1 << 14;

/// Σ a_i b_i over both components.
pub(crate) fn dot(a: [&[f64]; 2], b: [&[f64]; 2]) -> f64 {
    let part = |x: &[f64], y: &[f64]| -> f64 {
        let v: Vec<f64> = x
            .par_chunks(CHUNK)
            .zip(y.par_chunks(CHUNK))
            .map(|(x, y)| x.iter().zip(y).map(|(x, y)| x * y).sum::<f64>())
            .collect();
        v.iter().sum()
    };
    part(a[0], b[0]) + part(a[1], b[1])
}

/// Σ over points of f(x_i, y_i), in chunk order.
pub(crate) fn sum_points(a: [&[f64]; 2], f: impl Fn(f64, f64) -> f64 + Sync) -> f64 {
    let v: Vec<f64> = a[0]
        .par_chunks(CHUNK)
        .zip(a[1].par_chunks(CHUNK))
        .map(|(x, y)| x.iter().zip(y).map(|(x, y)| f(*x, *y)).sum::<f64>())
        .collect();
    v.iter().sum()
}

/// y ← y + α x, both components.
pub(crate) fn axpy(alpha: f64, x: [&[f64]; 2], y: [&mut [f64]; 2]) {
    for (x, y) in x.into_iter().zip(y) {
        y.par_chunks_mut(CHUNK)
            .zip(x.par_chunks(CHUNK))
            .for_each(|(y, x)| {
                for (y, x) in y.iter_mut().zip(x) {
                    *y += alpha * x;
                }
            });
    }
}

/// y ← x + β y, both components.
pub(crate) fn xpby(x: [&[f64]; 2], beta: f64, y: [&mut [f64]; 2]) {
    for (x, y) in x.into_iter().zip(y) {
        y.par_chunks_mut(CHUNK)
            .zip(x.par_chunks(CHUNK))
            .for_each(|(y, x)| {
                for (y, x) in y.iter_mut().zip(x) {
                    *y = x + beta * *y;
                }
            });
    }
}

/// Two padded component arrays.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Field {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

impl Field {
    pub fn zeros(n: usize) -> Field {
        Field {
            x: vec![0.0; n],
            y: vec![0.0; n],
        }
    }

    pub fn r(&self) -> [&[f64]; 2] {
        [&self.x, &self.y]
    }

    pub fn w(&mut self) -> [&mut [f64]; 2] {
        [&mut self.x, &mut self.y]
    }

    pub fn fill(&mut self, v: f64) {
        self.x.fill(v);
        self.y.fill(v);
    }
}
