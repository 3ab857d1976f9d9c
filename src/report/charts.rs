//! The small inline SVG charts of a report: the reward histogram and the bars of why runs ended.

use super::escape;
use std::fmt::Write as _;

/// Counts of `values` in `bins` equal bins over their range (one bin when they are all equal):
/// `(low, high, count)` each, the last bin closed.
pub fn histogram(values: &[f64], bins: usize) -> Vec<(f64, f64, usize)> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let (Some(lo), Some(hi)) = (
        finite.iter().copied().reduce(f64::min),
        finite.iter().copied().reduce(f64::max),
    ) else {
        return Vec::new();
    };
    if hi - lo < 1e-12 {
        return vec![(lo, hi, finite.len())];
    }
    let bins = bins.max(1);
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for v in &finite {
        let k = (((v - lo) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    counts
        .into_iter()
        .enumerate()
        .map(|(k, c)| (lo + width * k as f64, lo + width * (k + 1) as f64, c))
        .collect()
}

fn num(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".into()
    } else {
        s.into()
    }
}

/// The histogram as a bar chart; every bar has a `<title>` with its range and count.
pub fn histogram_svg(bins: &[(f64, f64, usize)]) -> String {
    const W: f64 = 560.0;
    const H: f64 = 220.0;
    const LEFT: f64 = 48.0;
    const BOTTOM: f64 = 40.0;
    const TOP: f64 = 12.0;
    let pw = W - LEFT - 12.0;
    let ph = H - TOP - BOTTOM;
    let max = bins.iter().map(|b| b.2).max().unwrap_or(0).max(1) as f64;
    let mut s = format!(
        r##"<svg class="chart" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="11" role="img" aria-label="reward histogram">"##
    );
    let _ = write!(
        s,
        r##"<line x1="{LEFT}" y1="{TOP}" x2="{LEFT}" y2="{yb}" stroke="#555"/><line x1="{LEFT}" y1="{yb}" x2="{xr}" y2="{yb}" stroke="#555"/>"##,
        yb = TOP + ph,
        xr = LEFT + pw
    );
    let _ = write!(
        s,
        r##"<text x="{}" y="{}" text-anchor="end">{}</text><text x="{}" y="{}" text-anchor="end">0</text>"##,
        LEFT - 4.0,
        TOP + 10.0,
        max as usize,
        LEFT - 4.0,
        TOP + ph
    );
    let n = bins.len().max(1) as f64;
    let bw = pw / n;
    for (k, (lo, hi, c)) in bins.iter().enumerate() {
        let h = ph * *c as f64 / max;
        let x = LEFT + bw * k as f64;
        let _ = write!(
            s,
            r##"<rect class="bar" x="{:.1}" y="{:.1}" width="{:.1}" height="{h:.1}" fill="#4a7fc1"><title>{} to {}: {c}</title></rect>"##,
            x + 1.0,
            TOP + ph - h,
            (bw - 2.0).max(1.0),
            num(*lo),
            num(*hi),
        );
    }
    // Labels at the ends and the middle of the range.
    if let (Some(first), Some(last)) = (bins.first(), bins.last()) {
        let mid = (first.0 + last.1) / 2.0;
        let ends = [
            (LEFT, first.0, "start"),
            (LEFT + pw / 2.0, mid, "middle"),
            (LEFT + pw, last.1, "end"),
        ];
        // One value only: one label, under its bar.
        let labels = if last.1 - first.0 < 1e-12 {
            &ends[1..2]
        } else {
            &ends[..]
        };
        for &(x, v, anchor) in labels {
            let _ = write!(
                s,
                r##"<text x="{x:.1}" y="{:.1}" text-anchor="{anchor}">{}</text>"##,
                TOP + ph + 14.0,
                num(v)
            );
        }
    }
    let _ = write!(
        s,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">reward</text></svg>"##,
        LEFT + pw / 2.0,
        H - 6.0
    );
    s
}

/// Horizontal bars, one per `(label, count)`.
pub fn bars_svg(rows: &[(String, usize)], total: usize) -> String {
    const W: f64 = 420.0;
    const ROW: f64 = 22.0;
    const LEFT: f64 = 90.0;
    let h = ROW * rows.len().max(1) as f64 + 8.0;
    let pw = W - LEFT - 90.0;
    let max = rows.iter().map(|r| r.1).max().unwrap_or(0).max(1) as f64;
    let mut s = format!(
        r##"<svg class="chart" width="{W}" height="{h}" viewBox="0 0 {W} {h}" font-family="sans-serif" font-size="12" role="img" aria-label="why runs ended">"##
    );
    for (k, (label, c)) in rows.iter().enumerate() {
        let y = 4.0 + ROW * k as f64;
        let w = pw * *c as f64 / max;
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text><rect x="{LEFT}" y="{:.1}" width="{w:.1}" height="{:.1}" fill="#7a9a4a"/><text x="{:.1}" y="{:.1}">{c} ({:.1}%)</text>"##,
            LEFT - 6.0,
            y + 15.0,
            escape(label),
            y + 3.0,
            ROW - 6.0,
            LEFT + w + 6.0,
            y + 15.0,
            100.0 * *c as f64 / total.max(1) as f64
        );
    }
    s.push_str("</svg>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_cover_the_range_and_count_everything() {
        let b = histogram(&[0.0, 0.5, 1.0, 1.0, -1.0], 4);
        assert_eq!(b.len(), 4);
        assert_eq!(b.iter().map(|x| x.2).sum::<usize>(), 5);
        assert_eq!((b[0].0, b[3].1), (-1.0, 1.0));
        // Bins are half-open but for the last, which holds 0.5 and both 1.0s.
        assert_eq!((b[1].2, b[2].2, b[3].2), (0, 1, 3), "{b:?}");
        assert_eq!(histogram(&[1.0, 1.0], 10), vec![(1.0, 1.0, 2)]);
        assert!(histogram(&[], 10).is_empty());
    }

    #[test]
    fn a_bar_per_bin_with_its_count() {
        let svg = histogram_svg(&histogram(&[0.0, 1.0, 1.0], 2));
        assert_eq!(svg.matches("class=\"bar\"").count(), 2);
        assert!(svg.contains("<title>0.5 to 1: 2</title>"), "{svg}");
        let bars = bars_svg(&[("goal".into(), 3), ("fuel".into(), 1)], 4);
        assert!(bars.contains("3 (75.0%)") && bars.contains("fuel"));
    }
}
