//! Markdown tables and number formatting for the generated documentation
//! (`docs/reference.md`, `docs/metrics.md`).

/// A Markdown table of `header` and `rows`; cells have their `|` escaped and line breaks
/// turned into spaces, so that any text fits in a cell.
pub(crate) fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut out = String::new();
    let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
    out += &line(&header.iter().map(|h| h.to_string()).collect::<Vec<_>>());
    out += &line(&header.iter().map(|_| "---".to_string()).collect::<Vec<_>>());
    for r in rows {
        out += &line(&r.iter().map(|c| cell(c)).collect::<Vec<_>>());
    }
    out
}

fn cell(text: &str) -> String {
    let t = text.replace('|', "\\|").replace('\n', " ");
    if t.is_empty() { "—".into() } else { t }
}

/// A number as a reader writes it: at most six significant digits, an exponent outside
/// [10⁻³, 10⁵) (`2e6`, `7.5e-4`), ∞ for the infinite.
pub(crate) fn number(x: f64) -> String {
    if x.is_infinite() {
        return if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        trim(&format!("{x:.6}"))
    } else {
        let s = format!("{x:.5e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exp}", trim(mantissa))
    }
}

fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_written() {
        assert_eq!(number(2e6), "2e6");
        assert_eq!(number(7.5e-4), "7.5e-4");
        assert_eq!(number(1.0 / 3.0), "0.333333");
        assert_eq!(number(0.7), "0.7");
        assert_eq!(number(16.0), "16");
        assert_eq!(number(f64::INFINITY), "∞");
        assert_eq!(number(0.0), "0");
    }

    #[test]
    fn cells_escape_pipes_and_fill_empties() {
        let t = table(&["a", "b"], &[vec!["|x|".into(), String::new()]]);
        assert_eq!(t, "| a | b |\n| --- | --- |\n| \\|x\\| | — |\n");
    }
}
