//! Text shared by every figure: number formatting for ticks, legends and time lines, the
//! superscript digits of powers of ten, text measurement with the embedded font, and
//! shortening of texts too long for their place.

use plotters::prelude::*;

use super::font::FAMILY;

/// A black text style of `size` px in the embedded font.
pub(crate) fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

/// `e` in superscript digits ("⁻³").
pub(crate) fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// "10⁻³".
pub(crate) fn pow10_label(e: i32) -> String {
    format!("10{}", superscript(e))
}

/// A tick label for `v` on an axis whose tick spacing is about `step`.
pub(crate) fn fmt_tick(v: f64, step: f64) -> String {
    let step = if step.is_finite() && step > 0.0 {
        step
    } else {
        1.0
    };
    if !v.is_finite() {
        return String::new();
    }
    if v.abs() < step * 1e-6 {
        return "0".into();
    }
    let mag = v.abs().max(step);
    let fine = (step / 2.0).log10().floor();
    if !(1e-3..1e5).contains(&mag) {
        let prec = (mag.log10().floor() - fine).clamp(0.0, 6.0) as usize;
        let s = format!("{v:.prec$e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        }
    } else {
        let dec = (-fine).clamp(0.0, 8.0) as usize;
        trim_zeros(&format!("{v:.dec$}")).to_string()
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// Seconds with an SI prefix and 3 significant digits: "41.3 µs".
pub(crate) fn fmt_seconds(s: f64) -> String {
    let a = s.abs();
    let (scale, unit) = if a == 0.0 || a >= 1.0 {
        (1.0, "s")
    } else if a < 1e-6 {
        (1e9, "ns")
    } else if a < 1e-3 {
        (1e6, "µs")
    } else {
        (1e3, "ms")
    };
    let v = s * scale;
    let prec = if v != 0.0 {
        (2 - v.abs().log10().floor() as i32).clamp(0, 3) as usize
    } else {
        0
    };
    format!("{v:.prec$} {unit}")
}

/// Width and height (px) of `text` at `size` px in the embedded font (an estimate from the
/// character count if the font cannot measure it).
pub(crate) fn text_size(text: &str, size: f64) -> (i32, i32) {
    (FAMILY, size)
        .into_font()
        .box_size(text)
        .map(|(w, h)| (w as i32, h as i32))
        .unwrap_or_else(|_| {
            (
                (0.6 * size * text.chars().count() as f64) as i32,
                size as i32,
            )
        })
}

/// `text`, shortened with "…" to at most `max_w` px.
pub(crate) fn ellipsize(text: &str, size: f64, max_w: i32) -> String {
    if text_size(text, size).0 <= max_w {
        return text.to_string();
    }
    // Measuring is per character: cut absurdly long texts first.
    let chars: Vec<char> = text.chars().take(400).collect();
    let mut n = chars.len();
    while n > 0 {
        n -= 1;
        let s: String = chars[..n].iter().collect::<String>() + "…";
        if text_size(&s, size).0 <= max_w {
            return s;
        }
    }
    "…".into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels() {
        assert_eq!(fmt_tick(0.2, 0.2), "0.2");
        assert_eq!(fmt_tick(1.0, 0.2), "1");
        assert_eq!(fmt_tick(-0.0, 0.2), "0");
        assert_eq!(fmt_tick(100.0, 20.0), "100");
        assert_eq!(fmt_tick(1.5e-5, 5e-6), "1.5e-5");
        assert_eq!(fmt_seconds(41.3e-6), "41.3 µs");
        assert_eq!(fmt_seconds(2.5e-3), "2.50 ms");
        assert_eq!(pow10_label(-3), "10⁻³");
    }
}
