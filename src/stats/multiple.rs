//! Multiple-comparison adjustment.

/// Holm step-down adjustment of a family of p-values.
///
/// With the m valid p-values sorted ascending p₍₁₎ ≤ … ≤ p₍ₘ₎, the adjusted value is
/// p̃₍ᵢ₎ = min(1, max_{j ≤ i} (m − j + 1)·p₍ⱼ₎) (as statsmodels'
/// `multipletests(p, method='holm')[1]`). Results are returned in the input order.
/// `None`, NaN and values outside [0, 1] are not part of the family (m counts only the
/// valid ones) and come back as `None`.
pub fn holm(p: &[Option<f64>]) -> Vec<Option<f64>> {
    let valid = |x: &Option<f64>| match *x {
        Some(v) if (0.0..=1.0).contains(&v) => Some(v),
        _ => None,
    };
    let mut idx: Vec<(usize, f64)> = p
        .iter()
        .enumerate()
        .filter_map(|(i, x)| valid(x).map(|v| (i, v)))
        .collect();
    idx.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    let m = idx.len();
    let mut out = vec![None; p.len()];
    let mut running: f64 = 0.0;
    for (rank, &(i, v)) in idx.iter().enumerate() {
        let adj = ((m - rank) as f64 * v).min(1.0);
        running = running.max(adj);
        out[i] = Some(running);
    }
    out
}
