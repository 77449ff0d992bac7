//! Colour maps: perceptual sequential (turbo, viridis) and diverging (cool–warm).

/// Colour of points that exist but carry a non-finite value (NaN, ±∞).
pub const NAN_COLOR: [u8; 3] = [128, 128, 128];
/// Colour of cells without a point (e.g. a notch slot) and of the figure background.
pub const BACKGROUND_COLOR: [u8; 3] = [255, 255, 255];

/// Colour maps for nephograms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColorMap {
    /// Blue → green → yellow → red (Google's turbo): close to the paper's blue→red
    /// nephograms, but perceptually smoother than jet. Default for damage.
    #[default]
    Turbo,
    /// Matplotlib's viridis, perceptually uniform, dark purple → yellow.
    Viridis,
    /// Moreland's diverging cool–warm, blue → light grey → red: for signed fields
    /// (displacement) on a range symmetric about 0.
    CoolWarm,
}

const VIRIDIS: [[u8; 3]; 9] = [
    [0x44, 0x01, 0x54],
    [0x47, 0x2d, 0x7b],
    [0x3b, 0x52, 0x8b],
    [0x2c, 0x72, 0x8e],
    [0x21, 0x90, 0x8c],
    [0x27, 0xad, 0x81],
    [0x5d, 0xc8, 0x63],
    [0xaa, 0xdc, 0x32],
    [0xfd, 0xe7, 0x25],
];

const COOLWARM: [[u8; 3]; 9] = [
    [59, 76, 192],
    [98, 130, 234],
    [141, 176, 254],
    [184, 208, 249],
    [221, 221, 221],
    [245, 196, 173],
    [244, 154, 123],
    [222, 96, 77],
    [180, 4, 38],
];

/// Entries of the lookup table used when rendering (t = k / (LUT_SIZE - 1)).
pub(crate) const LUT_SIZE: usize = 1024;

impl ColorMap {
    /// RGB colour at `t` ∈ [0, 1] (clamped; NaN gives [`NAN_COLOR`]).
    pub fn rgb(self, t: f64) -> [u8; 3] {
        if t.is_nan() {
            return NAN_COLOR;
        }
        let t = t.clamp(0.0, 1.0);
        match self {
            ColorMap::Turbo => turbo(t),
            ColorMap::Viridis => interpolate(&VIRIDIS, t),
            ColorMap::CoolWarm => interpolate(&COOLWARM, t),
        }
    }

    /// The lookup table the renderer uses; entry 0 is `rgb(0)`, the last is `rgb(1)`.
    pub(crate) fn lut(self) -> Vec<[u8; 3]> {
        (0..LUT_SIZE)
            .map(|k| self.rgb(k as f64 / (LUT_SIZE - 1) as f64))
            .collect()
    }
}

/// Index into a [`ColorMap::lut`] for `t` ∈ [0, 1] (clamped).
pub(crate) fn lut_index(t: f64) -> usize {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    ((t * (LUT_SIZE - 1) as f64).round() as usize).min(LUT_SIZE - 1)
}

fn to_u8(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Polynomial approximation of turbo (A. Mikhailov, Google, 2019, Apache-2.0).
fn turbo(t: f64) -> [u8; 3] {
    let r = 0.135_721_38
        + t * (4.615_392_60
            + t * (-42.660_322_58
                + t * (132.131_082_34 + t * (-152.942_393_96 + t * 59.286_379_43))));
    let g = 0.091_402_61
        + t * (2.194_188_39
            + t * (4.842_966_58 + t * (-14.185_033_33 + t * (4.277_298_57 + t * 2.829_566_04))));
    let b = 0.106_673_30
        + t * (12.641_946_08
            + t * (-60.582_048_36
                + t * (110.362_767_71 + t * (-89.903_109_12 + t * 27.348_249_73))));
    [to_u8(r), to_u8(g), to_u8(b)]
}

fn interpolate(stops: &[[u8; 3]], t: f64) -> [u8; 3] {
    let n = stops.len();
    if n == 0 {
        return NAN_COLOR;
    }
    if n == 1 {
        return stops[0];
    }
    let x = t * (n - 1) as f64;
    let k = (x.floor() as usize).min(n - 2);
    let f = x - k as f64;
    let (a, b) = (stops[k], stops[k + 1]);
    let mut out = [0u8; 3];
    for c in 0..3 {
        out[c] = (a[c] as f64 + f * (b[c] as f64 - a[c] as f64)).round() as u8;
    }
    out
}
