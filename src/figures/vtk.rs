//! Legacy VTK output (binary, big-endian, as the format requires) for ParaView.
//!
//! Binary rather than ASCII because VTK's legacy ASCII reader cannot read NaN.

use std::path::Path;

use super::{FigureError, validate_grid, write_atomic};

/// Which legacy VTK dataset [`write_vtk`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VtkLayout {
    /// `STRUCTURED_POINTS` (image data) over the whole lattice; absent points carry NaN
    /// and an extra scalar `present` (unsigned char, 1 = point, 0 = none), so that
    /// ParaView's Threshold on `present` removes e.g. a notch slot.
    #[default]
    StructuredPoints,
    /// `POLYDATA` of the present points only, one vertex cell each.
    PolyData,
}

/// Fields of one lattice state for [`write_vtk`]. Arrays are row-major (`j * nx + i`),
/// one entry per lattice cell (absent cells included; their entries are ignored).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VtkFields {
    /// Title line of the file (one line, at most 255 characters kept).
    pub title: String,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Lattice spacing (m).
    pub dx: f64,
    /// x of the centre of cell (0, 0) (m).
    pub x0: f64,
    /// y of the centre of cell (0, 0) (m).
    pub y0: f64,
    /// `false` where there is no point; empty means all present.
    pub present: Vec<bool>,
    /// Named scalar point data, e.g. `("damage", …)`, `("load_damage", …)`.
    pub scalars: Vec<(String, Vec<f64>)>,
    /// Named 2D vector point data, e.g. `("displacement", …)`; written with z = 0.
    pub vectors: Vec<(String, Vec<[f64; 2]>)>,
    /// Dataset kind.
    pub layout: VtkLayout,
}

impl VtkFields {
    fn is_present(&self, k: usize) -> bool {
        self.present
            .get(k)
            .copied()
            .unwrap_or(self.present.is_empty())
    }
}

/// Writes `fields` as a legacy VTK file (version 3.0, BINARY), atomically
/// (to `path.tmp`, then renamed). Array names have whitespace replaced by `_`.
pub fn write_vtk(fields: &VtkFields, path: &Path) -> Result<(), FigureError> {
    let bytes = encode(fields)?;
    write_atomic(path, &bytes)
}

fn invalid(msg: String) -> FigureError {
    FigureError::InvalidField(msg)
}

fn clean_name(name: &str) -> Result<String, FigureError> {
    let s: String = name
        .trim()
        .chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect();
    if s.is_empty() {
        Err(invalid("empty VTK array name".into()))
    } else {
        Ok(s)
    }
}

fn push_f64s(out: &mut Vec<u8>, vals: impl Iterator<Item = f64>) {
    for v in vals {
        out.extend_from_slice(&v.to_be_bytes());
    }
    out.push(b'\n');
}

fn encode(f: &VtkFields) -> Result<Vec<u8>, FigureError> {
    let n = validate_grid(f.nx, f.ny, f.dx, f.x0, f.y0, f.present.len())?;
    let mut names: Vec<String> = Vec::new();
    if f.layout == VtkLayout::StructuredPoints {
        names.push("present".into());
    }
    for (name, v) in &f.scalars {
        if v.len() != n {
            return Err(invalid(format!(
                "scalar {name:?}: {} values for {n} cells",
                v.len()
            )));
        }
        names.push(clean_name(name)?);
    }
    for (name, v) in &f.vectors {
        if v.len() != n {
            return Err(invalid(format!(
                "vector {name:?}: {} values for {n} cells",
                v.len()
            )));
        }
        names.push(clean_name(name)?);
    }
    for (k, a) in names.iter().enumerate() {
        if names[..k].contains(a) {
            return Err(invalid(format!("VTK array name {a:?} used twice")));
        }
    }
    let mut title: String = f
        .title
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .take(255)
        .collect();
    if title.trim().is_empty() {
        title = "pdstudy lattice field".into();
    }

    // Points written: all cells (structured) or the present ones (polydata).
    let idx: Vec<usize> = match f.layout {
        VtkLayout::StructuredPoints => (0..n).collect(),
        VtkLayout::PolyData => (0..n).filter(|&k| f.is_present(k)).collect(),
    };
    let m = idx.len();
    let mut out = Vec::with_capacity(64 + m * 8 * (3 + f.scalars.len() + 3 * f.vectors.len()));
    out.extend_from_slice(format!("# vtk DataFile Version 3.0\n{title}\nBINARY\n").as_bytes());
    match f.layout {
        VtkLayout::StructuredPoints => {
            out.extend_from_slice(
                format!(
                    "DATASET STRUCTURED_POINTS\nDIMENSIONS {} {} 1\nORIGIN {:e} {:e} 0\nSPACING {:e} {:e} {:e}\n",
                    f.nx, f.ny, f.x0, f.y0, f.dx, f.dx, f.dx
                )
                .as_bytes(),
            );
        }
        VtkLayout::PolyData => {
            let cells = i32::try_from(m)
                .ok()
                .and_then(|c| c.checked_mul(2).map(|s| (c, s)))
                .ok_or_else(|| invalid(format!("{m} points are too many for VTK")))?;
            out.extend_from_slice(format!("DATASET POLYDATA\nPOINTS {m} double\n").as_bytes());
            push_f64s(
                &mut out,
                idx.iter().flat_map(|&k| {
                    let (i, j) = (k % f.nx, k / f.nx);
                    [f.x0 + i as f64 * f.dx, f.y0 + j as f64 * f.dx, 0.0]
                }),
            );
            out.extend_from_slice(format!("VERTICES {} {}\n", cells.0, cells.1).as_bytes());
            for c in 0..cells.0 {
                out.extend_from_slice(&1i32.to_be_bytes());
                out.extend_from_slice(&c.to_be_bytes());
            }
            out.push(b'\n');
        }
    }
    out.extend_from_slice(format!("POINT_DATA {m}\n").as_bytes());
    let masked = f.layout == VtkLayout::StructuredPoints;
    if masked {
        out.extend_from_slice(b"SCALARS present unsigned_char 1\nLOOKUP_TABLE default\n");
        out.extend(idx.iter().map(|&k| u8::from(f.is_present(k))));
        out.push(b'\n');
    }
    let value = |k: usize, v: f64| {
        if masked && !f.is_present(k) {
            f64::NAN
        } else {
            v
        }
    };
    for (name, v) in &f.scalars {
        let name = clean_name(name)?;
        out.extend_from_slice(
            format!("SCALARS {name} double 1\nLOOKUP_TABLE default\n").as_bytes(),
        );
        push_f64s(&mut out, idx.iter().map(|&k| value(k, v[k])));
    }
    for (name, v) in &f.vectors {
        let name = clean_name(name)?;
        out.extend_from_slice(format!("VECTORS {name} double\n").as_bytes());
        push_f64s(
            &mut out,
            idx.iter()
                .flat_map(|&k| [value(k, v[k][0]), value(k, v[k][1]), 0.0]),
        );
    }
    Ok(out)
}
