//! Line and scatter plots written as standalone SVG.
//!
//! A small, dependency-free plotter: linear or logarithmic axes with "nice" ticks (1-2-5 on
//! short logarithmic axes), several series with a legend, an optional second x axis on top
//! (a distance beside a time), shaded x intervals, vertical and horizontal reference lines
//! with tags, and point annotations (for marking PSD peaks).
//!
//! Layout rules: annotation labels and reference-line tags are placed so that no two overlap
//! and all stay inside the plot area (each label tries positions around its point, then
//! rises in rows above it with a leader line, preferring places where it covers no data);
//! the legend goes into a corner where it covers no data and no label, or below the plot
//! area when there is no such corner. Text is left to the SVG viewer's fonts, so no font
//! files are needed at build time; text widths are estimated from DejaVu Sans metrics.
//!
//! The only `id` in a document is that of the plot area's clip path, `plotclip`: a page that
//! inlines several plots renames it per plot.

use std::fmt::Write as _;
use std::path::Path;

use super::escape_markup;
use crate::diag::Error;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    #[default]
    Line,
    Dashed,
    Markers,
    LineMarkers,
}

/// One data series.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub style: Style,
    /// CSS colour; `None` picks from the palette.
    pub color: Option<String>,
}

impl Series {
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style: Style::Line,
            color: None,
        }
    }
    pub fn style(mut self, style: Style) -> Self {
        self.style = style;
        self
    }
    pub fn color(mut self, c: impl Into<String>) -> Self {
        self.color = Some(c.into());
        self
    }
}

/// A labelled point drawn on top of the series (e.g. a PSD peak).
#[derive(Debug, Clone)]
pub struct Annotation {
    pub x: f64,
    pub y: f64,
    pub text: String,
}

/// A dashed reference line across the plot area: vertical at x, or horizontal at y.
#[derive(Debug, Clone)]
pub struct RefLine {
    /// Position on its axis (x for a vertical line, y for a horizontal one).
    pub at: f64,
    /// Legend entry (empty: none; lines sharing a legend entry are listed once).
    pub label: String,
    /// Short text drawn at the line (a frequency, a limit); empty: none.
    pub tag: String,
    pub color: String,
    /// Dash pattern (SVG `stroke-dasharray`).
    pub dash: String,
}

/// A shaded interval of x (e.g. the run-in, or a band outside the analysed one).
#[derive(Debug, Clone)]
pub struct Shade {
    pub lo: f64,
    pub hi: f64,
    /// Text written at the top of the interval when it is wide enough (empty: none).
    pub text: String,
}

/// A second x axis drawn on top: `value = scale · x`.
#[derive(Debug, Clone)]
pub struct SecondaryAxis {
    pub label: String,
    pub scale: f64,
}

/// A single-panel plot.
#[derive(Debug, Clone)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_log: bool,
    pub y_log: bool,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    pub series: Vec<Series>,
    pub annotations: Vec<Annotation>,
    /// Vertical reference lines.
    pub vlines: Vec<RefLine>,
    /// Horizontal reference lines (their values are kept inside the automatic y range).
    pub hlines: Vec<RefLine>,
    /// Shaded x intervals, drawn under the series.
    pub shades: Vec<Shade>,
    /// A second x axis on top.
    pub x2: Option<SecondaryAxis>,
    /// Keep equal scales on both axes (for drawing profiles).
    pub equal_aspect: bool,
    pub width: f64,
    pub height: f64,
}

const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// Font sizes [px]: ticks and axis labels, annotations, title.
const FONT: f64 = 12.0;
const FONT_SMALL: f64 = 11.0;
const FONT_TITLE: f64 = 15.0;

impl Plot {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_log: false,
            y_log: false,
            x_range: None,
            y_range: None,
            series: Vec::new(),
            annotations: Vec::new(),
            vlines: Vec::new(),
            hlines: Vec::new(),
            shades: Vec::new(),
            x2: None,
            equal_aspect: false,
            width: 800.0,
            height: 500.0,
        }
    }
    pub fn log_x(mut self) -> Self {
        self.x_log = true;
        self
    }
    pub fn log_y(mut self) -> Self {
        self.y_log = true;
        self
    }
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    pub fn push(&mut self, s: Series) {
        self.series.push(s);
    }
    pub fn annotate(&mut self, x: f64, y: f64, text: impl Into<String>) {
        self.annotations.push(Annotation {
            x,
            y,
            text: text.into(),
        });
    }
    /// A dashed vertical line at `x`.
    pub fn vline(&mut self, x: f64, label: impl Into<String>, tag: impl Into<String>, color: &str) {
        self.vlines.push(RefLine {
            at: x,
            label: label.into(),
            tag: tag.into(),
            color: color.into(),
            dash: "7,4".into(),
        });
    }
    /// A dashed horizontal line at `y`.
    pub fn hline(&mut self, y: f64, label: impl Into<String>, tag: impl Into<String>, color: &str) {
        self.hlines.push(RefLine {
            at: y,
            label: label.into(),
            tag: tag.into(),
            color: color.into(),
            dash: "7,4".into(),
        });
    }
    /// A shaded x interval.
    pub fn shade(&mut self, lo: f64, hi: f64, text: impl Into<String>) {
        self.shades.push(Shade {
            lo,
            hi,
            text: text.into(),
        });
    }
    /// A second x axis on top, `value = scale · x`.
    pub fn secondary_x(mut self, label: impl Into<String>, scale: f64) -> Self {
        self.x2 = Some(SecondaryAxis {
            label: label.into(),
            scale,
        });
        self
    }

    /// Write the plot as an SVG file (atomically).
    pub fn write_svg(&self, path: &Path) -> Result<(), Error> {
        super::write_atomic(path, self.to_svg().as_bytes())
    }

    fn axes(&self, pw: f64, ph: f64) -> (Axis, Axis) {
        let mut xa = Axis::new(self.data_range(true), self.x_range, self.x_log);
        let mut ya = Axis::new(self.data_range(false), self.y_range, self.y_log);
        if self.equal_aspect && !self.x_log && !self.y_log {
            // widen the shorter range so one unit has the same length on both axes
            let sx = (xa.hi - xa.lo) / pw;
            let sy = (ya.hi - ya.lo) / ph;
            if sx > sy {
                let c = 0.5 * (ya.lo + ya.hi);
                let half = 0.5 * sx * ph;
                ya = Axis::new(
                    Some((c - half, c + half)),
                    Some((c - half, c + half)),
                    false,
                );
            } else {
                let c = 0.5 * (xa.lo + xa.hi);
                let half = 0.5 * sy * pw;
                xa = Axis::new(
                    Some((c - half, c + half)),
                    Some((c - half, c + half)),
                    false,
                );
            }
        }
        (xa, ya)
    }

    /// Render the plot to an SVG document.
    pub fn to_svg(&self) -> String {
        let w = self.width;
        // the left margin fits the widest y tick label (with a first guess of the axes)
        let (_, ya0) = self.axes(w - 100.0, self.height - 100.0);
        let y_tick_w = ya0
            .labelled_ticks()
            .iter()
            .map(|(_, t)| text_width(t, FONT))
            .fold(0.0, f64::max);
        let ml = (y_tick_w + 44.0).max(60.0);
        let mr = 24.0;
        let mt = if self.x2.is_some() { 76.0 } else { 44.0 };
        let mb = 56.0;
        let pw = w - ml - mr;
        let ph = self.height - mt - mb;
        let (xa, ya) = self.axes(pw, ph);
        let frame = Frame {
            ml,
            mt,
            pw,
            ph,
            xa,
            ya,
        };

        // the data as pixel polylines (for drawing and for collision tests)
        let paths: Vec<Vec<(f64, f64)>> = self
            .series
            .iter()
            .map(|ser| {
                ser.x
                    .iter()
                    .zip(&ser.y)
                    .filter(|(x, y)| frame.xa.valid(**x) && frame.ya.valid(**y))
                    .map(|(x, y)| (frame.px(*x), frame.py(*y)))
                    .collect()
            })
            .collect();
        let area = Rect {
            x: ml,
            y: mt,
            w: pw,
            h: ph,
        };
        let mut placed: Vec<Rect> = Vec::new();
        let tags = self.place_tags(&frame, &area, &paths, &mut placed);
        let labels = self.place_annotations(&frame, &area, &paths, &mut placed);
        let legend = self.legend_entries();
        let legend_box = legend_size(&legend);
        let corner = legend_box.and_then(|(lw, lh)| {
            corners(&area, lw, lh).into_iter().find(|r| {
                // a few pixels of air around the legend box
                let m = r.grown(4.0);
                !placed.iter().any(|p| p.overlaps(&m))
                    && !paths.iter().any(|pts| polyline_hits(pts, &m))
                    && !self.hline_hits(&frame, &m)
                    && !self.vline_hits(&frame, &m)
            })
        });
        // the shade texts last: they give way to the legend
        if let Some(r) = corner {
            placed.push(r);
        }
        let shade_texts = self.place_shade_texts(&frame, &area, &paths, &mut placed);
        // no free corner: the legend goes below the plot area, in rows
        let below: Vec<Vec<usize>> = match (legend_box, corner) {
            (Some(_), None) => legend_rows(&legend, w - 2.0 * 20.0),
            _ => Vec::new(),
        };
        let h = self.height + 20.0 * below.len() as f64 + if below.is_empty() { 0.0 } else { 6.0 };

        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Verdana, Arial, Helvetica, sans-serif" font-size="{FONT}">"#
        );
        let _ = write!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="22" text-anchor="middle" font-size="{FONT_TITLE}" font-weight="bold">{}</text>"#,
            ml + pw / 2.0,
            escape_markup(&self.title)
        );
        // shaded intervals under everything else
        for sh in &self.shades {
            let (a, b) = (
                frame.px_clamped(sh.lo.max(frame.xa.lo)),
                frame.px_clamped(sh.hi.min(frame.xa.hi)),
            );
            if b - a > 0.5 {
                let _ = write!(
                    s,
                    r##"<rect x="{a:.2}" y="{mt}" width="{:.2}" height="{ph}" fill="#f0f0f0"/>"##,
                    b - a
                );
            }
        }
        // grid and ticks
        let x_labels = frame.xa.labelled_ticks();
        for (v, major) in frame.xa.ticks() {
            let x = frame.px(v);
            let (stroke, len) = if major {
                ("#d0d0d0", 6.0)
            } else {
                ("#ececec", 3.0)
            };
            let _ = write!(
                s,
                r#"<line x1="{x:.2}" y1="{mt}" x2="{x:.2}" y2="{:.2}" stroke="{stroke}"/><line x1="{x:.2}" y1="{:.2}" x2="{x:.2}" y2="{:.2}" stroke="black"/>"#,
                mt + ph,
                mt + ph,
                mt + ph + len
            );
        }
        for (v, text) in &x_labels {
            let _ = write!(
                s,
                r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
                frame.px(*v),
                mt + ph + 20.0,
                escape_markup(text)
            );
        }
        for (v, major) in frame.ya.ticks() {
            let y = frame.py(v);
            let (stroke, len) = if major {
                ("#d0d0d0", 6.0)
            } else {
                ("#ececec", 3.0)
            };
            let _ = write!(
                s,
                r#"<line x1="{ml}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{stroke}"/><line x1="{:.2}" y1="{y:.2}" x2="{ml}" y2="{y:.2}" stroke="black"/>"#,
                ml + pw,
                ml - len
            );
        }
        for (v, text) in frame.ya.labelled_ticks() {
            let _ = write!(
                s,
                r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
                ml - 9.0,
                frame.py(v) + 4.0,
                escape_markup(&text)
            );
        }
        for (r, text) in &shade_texts {
            let _ = write!(
                s,
                r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#f0f0f0"/><text x="{:.2}" y="{:.2}" text-anchor="middle" font-size="{FONT_SMALL}" fill="#777">{}</text>"##,
                r.x,
                r.y,
                r.w,
                r.h,
                r.x + 0.5 * r.w,
                r.y + r.h - 3.5,
                escape_markup(text)
            );
        }
        // the second x axis on top
        if let Some(x2) = &self.x2
            && x2.scale > 0.0
            && !frame.xa.log
        {
            let a2 = Axis::new(
                Some((x2.scale * frame.xa.lo, x2.scale * frame.xa.hi)),
                Some((x2.scale * frame.xa.lo, x2.scale * frame.xa.hi)),
                false,
            );
            for (v, text) in a2.labelled_ticks() {
                let x = frame.px(v / x2.scale);
                let _ = write!(
                    s,
                    r#"<line x1="{x:.2}" y1="{mt}" x2="{x:.2}" y2="{:.2}" stroke="black"/><text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
                    mt - 6.0,
                    mt - 10.0,
                    escape_markup(&text)
                );
            }
            let _ = write!(
                s,
                r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
                ml + pw / 2.0,
                mt - 30.0,
                escape_markup(&x2.label)
            );
        }
        let _ = write!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            ml + pw / 2.0,
            mt + ph + 42.0,
            escape_markup(&self.x_label)
        );
        let _ = write!(
            s,
            r#"<text transform="translate(18,{:.2}) rotate(-90)" text-anchor="middle">{}</text>"#,
            mt + ph / 2.0,
            escape_markup(&self.y_label)
        );
        // series and reference lines, clipped to the plot area
        let _ = write!(
            s,
            r#"<clipPath id="plotclip"><rect x="{ml}" y="{mt}" width="{pw}" height="{ph}"/></clipPath><g clip-path="url(#plotclip)">"#
        );
        for (i, (ser, pts)) in self.series.iter().zip(&paths).enumerate() {
            let color = series_color(ser, i);
            if matches!(ser.style, Style::Line | Style::Dashed | Style::LineMarkers)
                && pts.len() > 1
            {
                let mut d = String::new();
                for (k, (x, y)) in pts.iter().enumerate() {
                    let _ = write!(d, "{}{x:.2},{y:.2}", if k == 0 { "M" } else { " L" });
                }
                let dash = if ser.style == Style::Dashed {
                    r#" stroke-dasharray="6,4""#
                } else {
                    ""
                };
                let _ = write!(
                    s,
                    r#"<path d="{d}" fill="none" stroke="{color}" stroke-width="1.3" stroke-linejoin="round"{dash}/>"#
                );
            }
            if matches!(ser.style, Style::Markers | Style::LineMarkers) {
                for (x, y) in pts {
                    let _ = write!(
                        s,
                        r#"<circle cx="{x:.2}" cy="{y:.2}" r="2.5" fill="{color}"/>"#
                    );
                }
            }
        }
        for l in &self.vlines {
            if frame.xa.contains(l.at) {
                let x = frame.px(l.at);
                let _ = write!(
                    s,
                    r#"<line x1="{x:.2}" y1="{mt}" x2="{x:.2}" y2="{:.2}" stroke="{}" stroke-width="1.4" stroke-dasharray="{}"/>"#,
                    mt + ph,
                    l.color,
                    l.dash
                );
            }
        }
        for l in &self.hlines {
            if frame.ya.contains(l.at) {
                let y = frame.py(l.at);
                let _ = write!(
                    s,
                    r#"<line x1="{ml}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{}" stroke-width="1.4" stroke-dasharray="{}"/>"#,
                    ml + pw,
                    l.color,
                    l.dash
                );
            }
        }
        s.push_str("</g>");
        let _ = write!(
            s,
            r#"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        // tags of the reference lines, then the annotations with their leaders
        for t in tags.iter().chain(&labels) {
            if let Some((lx, ly)) = t.leader {
                let _ = write!(
                    s,
                    r##"<line x1="{:.2}" y1="{:.2}" x2="{lx:.2}" y2="{ly:.2}" stroke="#333" stroke-width="1"/>"##,
                    t.anchor.0, t.anchor.1
                );
            }
            if t.marker {
                let _ = write!(
                    s,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="4" fill="none" stroke="black" stroke-width="1.2"/>"#,
                    t.anchor.0, t.anchor.1
                );
            }
            let _ = write!(
                s,
                r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="white" fill-opacity="0.8"/><text x="{:.2}" y="{:.2}" font-size="{FONT_SMALL}" fill="{}">{}</text>"#,
                t.rect.x,
                t.rect.y,
                t.rect.w,
                t.rect.h,
                t.rect.x + 2.0,
                t.rect.y + t.rect.h - 3.5,
                t.color,
                escape_markup(&t.text)
            );
        }
        // legend: in a free corner, else in rows below the plot
        if let (Some(r), false) = (corner, legend.is_empty()) {
            let _ = write!(
                s,
                r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="white" fill-opacity="0.9" stroke="#999"/>"##,
                r.x, r.y, r.w, r.h
            );
            for (k, e) in legend.iter().enumerate() {
                legend_entry(&mut s, e, r.x + 6.0, r.y + 16.0 + 18.0 * k as f64);
            }
        } else if !below.is_empty() {
            let y0 = self.height + 4.0;
            for (row, entries) in below.iter().enumerate() {
                let total: f64 = entries.iter().map(|&k| entry_width(&legend[k])).sum();
                let mut x = (0.5 * (w - total)).max(8.0);
                for &k in entries {
                    legend_entry(&mut s, &legend[k], x, y0 + 20.0 * row as f64);
                    x += entry_width(&legend[k]);
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }

    /// Legend entries: labelled series, then labelled reference lines (each label once).
    fn legend_entries(&self) -> Vec<LegendEntry> {
        let mut out: Vec<LegendEntry> = self
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.label.is_empty())
            .map(|(i, s)| LegendEntry {
                label: s.label.clone(),
                color: series_color(s, i),
                dash: match s.style {
                    Style::Dashed => Some("6,4".into()),
                    _ => None,
                },
                marker: matches!(s.style, Style::Markers | Style::LineMarkers),
            })
            .collect();
        for l in self.vlines.iter().chain(&self.hlines) {
            if !l.label.is_empty() && !out.iter().any(|e| e.label == l.label) {
                out.push(LegendEntry {
                    label: l.label.clone(),
                    color: l.color.clone(),
                    dash: Some(l.dash.clone()),
                    marker: false,
                });
            }
        }
        out
    }

    fn vline_hits(&self, frame: &Frame, r: &Rect) -> bool {
        self.vlines.iter().any(|l| {
            frame.xa.contains(l.at) && {
                let x = frame.px(l.at);
                x >= r.x && x <= r.x + r.w
            }
        })
    }

    /// The texts of the shaded intervals: at the bottom of the interval, else at its top,
    /// where they cover no data and nothing placed; left out where there is no such place.
    fn place_shade_texts(
        &self,
        frame: &Frame,
        area: &Rect,
        paths: &[Vec<(f64, f64)>],
        placed: &mut Vec<Rect>,
    ) -> Vec<(Rect, String)> {
        let mut out = Vec::new();
        let hgt = FONT_SMALL + 5.0;
        for sh in &self.shades {
            if sh.text.is_empty() {
                continue;
            }
            let a = frame.px_clamped(sh.lo.max(frame.xa.lo));
            let b = frame.px_clamped(sh.hi.min(frame.xa.hi));
            let tw = text_width(&sh.text, FONT_SMALL) + 4.0;
            if tw + 6.0 > b - a {
                continue;
            }
            let x = 0.5 * (a + b) - 0.5 * tw;
            let found = [area.y + area.h - hgt - 3.0, area.y + 3.0]
                .into_iter()
                .map(|y| Rect {
                    x,
                    y,
                    w: tw,
                    h: hgt,
                })
                .find(|r| {
                    !placed.iter().any(|p| p.overlaps(r))
                        && !paths.iter().any(|p| polyline_hits(p, r))
                });
            if let Some(r) = found {
                placed.push(r);
                out.push((r, sh.text.clone()));
            }
        }
        out
    }

    fn hline_hits(&self, frame: &Frame, r: &Rect) -> bool {
        self.hlines.iter().any(|l| {
            frame.ya.contains(l.at) && {
                let y = frame.py(l.at);
                y >= r.y && y <= r.y + r.h
            }
        })
    }

    /// Tags of the reference lines: vertical ones at the top of the plot area (stacked in
    /// rows when they would overlap), horizontal ones at the right end of their line.
    fn place_tags(
        &self,
        frame: &Frame,
        area: &Rect,
        paths: &[Vec<(f64, f64)>],
        placed: &mut Vec<Rect>,
    ) -> Vec<Label> {
        let mut out = Vec::new();
        let hgt = FONT_SMALL + 5.0;
        let mut vl: Vec<&RefLine> = self
            .vlines
            .iter()
            .filter(|l| !l.tag.is_empty() && frame.xa.contains(l.at))
            .collect();
        vl.sort_by(|a, b| a.at.total_cmp(&b.at));
        for l in vl {
            let x = frame.px(l.at);
            let tw = text_width(&l.tag, FONT_SMALL) + 4.0;
            let mut best: Option<Rect> = None;
            'rows: for row in 0..8 {
                let y = area.y + 3.0 + row as f64 * hgt;
                for xr in [x + 3.0, x - tw - 3.0] {
                    let r = Rect {
                        x: xr,
                        y,
                        w: tw,
                        h: hgt,
                    };
                    if area.contains(&r) && !placed.iter().any(|p| p.overlaps(&r)) {
                        best = Some(r);
                        break 'rows;
                    }
                }
            }
            let Some(r) = best else { continue };
            placed.push(r);
            out.push(Label {
                rect: r,
                text: l.tag.clone(),
                color: l.color.clone(),
                anchor: (x, r.y),
                leader: None,
                marker: false,
            });
        }
        for l in &self.hlines {
            if l.tag.is_empty() || !frame.ya.contains(l.at) {
                continue;
            }
            let y = frame.py(l.at);
            let tw = text_width(&l.tag, FONT_SMALL) + 4.0;
            let cands = [
                (area.x + area.w - tw - 4.0, y - hgt - 1.0),
                (area.x + area.w - tw - 4.0, y + 1.0),
                (area.x + 4.0, y - hgt - 1.0),
                (area.x + 4.0, y + 1.0),
            ];
            let free: Vec<Rect> = cands
                .iter()
                .map(|&(x, y)| Rect {
                    x,
                    y,
                    w: tw,
                    h: hgt,
                })
                .filter(|r| area.contains(r) && !placed.iter().any(|p| p.overlaps(r)))
                .collect();
            // a place that covers no curve, else the first free one
            let clear = free
                .iter()
                .find(|r| !paths.iter().any(|p| polyline_hits(p, r)))
                .or(free.first())
                .copied();
            if let Some(r) = clear {
                placed.push(r);
                out.push(Label {
                    rect: r,
                    text: l.tag.clone(),
                    color: l.color.clone(),
                    anchor: (r.x, y),
                    leader: None,
                    marker: false,
                });
            }
        }
        out
    }

    /// Annotation labels, in the order given (put the most important first): each takes the
    /// free position covering the least data, near its point, rising in rows if need be.
    fn place_annotations(
        &self,
        frame: &Frame,
        area: &Rect,
        paths: &[Vec<(f64, f64)>],
        placed: &mut Vec<Rect>,
    ) -> Vec<Label> {
        let mut out = Vec::new();
        let hgt = FONT_SMALL + 5.0;
        for a in &self.annotations {
            if !(frame.xa.contains(a.x) && frame.ya.contains(a.y)) {
                continue;
            }
            let (x, y) = (frame.px(a.x), frame.py(a.y));
            let tw = text_width(&a.text, FONT_SMALL) + 4.0;
            // candidates: (rect, leader end or None, distance penalty)
            let mut cands: Vec<(Rect, bool, f64)> = Vec::new();
            let near = [
                (x + 6.0, y - hgt - 4.0),
                (x - tw - 6.0, y - hgt - 4.0),
                (x - 0.5 * tw, y - hgt - 7.0),
                (x + 8.0, y - 0.5 * hgt),
                (x - tw - 8.0, y - 0.5 * hgt),
                (x + 6.0, y + 5.0),
                (x - tw - 6.0, y + 5.0),
                (x - 0.5 * tw, y + 8.0),
            ];
            for (k, &(rx, ry)) in near.iter().enumerate() {
                cands.push((
                    Rect {
                        x: rx,
                        y: ry,
                        w: tw,
                        h: hgt,
                    },
                    false,
                    k as f64,
                ));
            }
            for row in 1..12 {
                let dy = row as f64 * (hgt + 2.0);
                for (k, rx) in [x - 0.5 * tw, x + 4.0, x - tw - 4.0]
                    .into_iter()
                    .enumerate()
                {
                    for ry in [y - hgt - 7.0 - dy, y + 8.0 + dy] {
                        cands.push((
                            Rect {
                                x: rx,
                                y: ry,
                                w: tw,
                                h: hgt,
                            },
                            true,
                            10.0 + 3.0 * row as f64 + k as f64,
                        ));
                    }
                }
            }
            let marker = Rect {
                x: x - 4.0,
                y: y - 4.0,
                w: 8.0,
                h: 8.0,
            };
            let best = cands
                .into_iter()
                .filter(|(r, _, _)| {
                    area.contains(r)
                        && !placed.iter().any(|p| p.overlaps(r))
                        && !r.overlaps(&marker)
                })
                .map(|(r, leader, d)| {
                    let hits = paths.iter().filter(|p| polyline_hits(p, &r)).count();
                    (r, leader, d + 25.0 * hits as f64)
                })
                .min_by(|a, b| a.2.total_cmp(&b.2));
            placed.push(marker);
            let Some((r, leader, _)) = best else {
                // nowhere free: the marker alone
                out.push(Label {
                    rect: Rect {
                        x,
                        y,
                        w: 0.0,
                        h: 0.0,
                    },
                    text: String::new(),
                    color: "black".into(),
                    anchor: (x, y),
                    leader: None,
                    marker: true,
                });
                continue;
            };
            placed.push(r);
            let end = (
                (x).clamp(r.x, r.x + r.w),
                if r.y > y { r.y } else { r.y + r.h },
            );
            out.push(Label {
                rect: r,
                text: a.text.clone(),
                color: "black".into(),
                anchor: (x, y),
                leader: leader.then_some(end),
                marker: true,
            });
        }
        out
    }

    fn data_range(&self, x: bool) -> Option<(f64, f64)> {
        let log = if x { self.x_log } else { self.y_log };
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let mut take = |v: f64| {
            if v.is_finite() && (!log || v > 0.0) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        };
        for s in &self.series {
            for &v in if x { &s.x } else { &s.y } {
                take(v);
            }
        }
        if !x {
            for l in &self.hlines {
                take(l.at);
            }
        }
        (lo <= hi).then_some((lo, hi))
    }
}

/// The plot area and its axes.
struct Frame {
    ml: f64,
    mt: f64,
    pw: f64,
    ph: f64,
    xa: Axis,
    ya: Axis,
}

impl Frame {
    fn px(&self, x: f64) -> f64 {
        self.ml + self.xa.frac(x) * self.pw
    }
    fn px_clamped(&self, x: f64) -> f64 {
        self.ml + self.xa.frac(x).clamp(0.0, 1.0) * self.pw
    }
    fn py(&self, y: f64) -> f64 {
        self.mt + (1.0 - self.ya.frac(y)) * self.ph
    }
}

/// A placed text: its box, the point it belongs to, and the end of its leader line.
struct Label {
    rect: Rect,
    text: String,
    color: String,
    anchor: (f64, f64),
    leader: Option<(f64, f64)>,
    marker: bool,
}

struct LegendEntry {
    label: String,
    color: String,
    dash: Option<String>,
    marker: bool,
}

fn series_color(s: &Series, i: usize) -> String {
    s.color
        .clone()
        .unwrap_or_else(|| PALETTE[i % PALETTE.len()].into())
}

fn entry_width(e: &LegendEntry) -> f64 {
    36.0 + text_width(&e.label, FONT) + 18.0
}

fn legend_size(entries: &[LegendEntry]) -> Option<(f64, f64)> {
    if entries.is_empty() {
        return None;
    }
    let w = 12.0
        + 30.0
        + entries
            .iter()
            .map(|e| text_width(&e.label, FONT))
            .fold(0.0, f64::max);
    Some((w, 8.0 + 18.0 * entries.len() as f64))
}

/// The legend entries in rows no wider than `width`.
fn legend_rows(entries: &[LegendEntry], width: f64) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = f64::INFINITY;
    for (k, e) in entries.iter().enumerate() {
        let ew = entry_width(e);
        if used + ew > width {
            rows.push(Vec::new());
            used = 0.0;
        }
        rows.last_mut().expect("a row was pushed").push(k);
        used += ew;
    }
    rows
}

/// One legend entry with its line sample at (x, baseline y).
fn legend_entry(s: &mut String, e: &LegendEntry, x: f64, y: f64) {
    let dash = e
        .dash
        .as_ref()
        .map_or_else(String::new, |d| format!(r#" stroke-dasharray="{d}""#));
    let _ = write!(
        s,
        r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="2"{dash}/>"#,
        x,
        y - 4.0,
        x + 26.0,
        y - 4.0,
        e.color
    );
    if e.marker {
        let _ = write!(
            s,
            r#"<circle cx="{:.2}" cy="{:.2}" r="2.5" fill="{}"/>"#,
            x + 13.0,
            y - 4.0,
            e.color
        );
    }
    let _ = write!(
        s,
        r#"<text x="{:.2}" y="{y:.2}">{}</text>"#,
        x + 32.0,
        escape_markup(&e.label)
    );
}

/// An axis-aligned rectangle in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

impl Rect {
    fn grown(&self, m: f64) -> Rect {
        Rect {
            x: self.x - m,
            y: self.y - m,
            w: self.w + 2.0 * m,
            h: self.h + 2.0 * m,
        }
    }
    fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }
    fn contains(&self, o: &Rect) -> bool {
        o.x >= self.x
            && o.y >= self.y
            && o.x + o.w <= self.x + self.w
            && o.y + o.h <= self.y + self.h
    }
    fn contains_point(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x && x <= self.x + self.w && y >= self.y && y <= self.y + self.h
    }
}

/// The four inner corners of the plot area for a box of `w` × `h`, top first.
fn corners(area: &Rect, w: f64, h: f64) -> [Rect; 4] {
    let (l, r) = (area.x + 8.0, area.x + area.w - w - 8.0);
    let (t, b) = (area.y + 8.0, area.y + area.h - h - 8.0);
    [(r, t), (l, t), (r, b), (l, b)].map(|(x, y)| Rect { x, y, w, h })
}

/// Whether a polyline passes through a rectangle (a vertex inside it, or a segment crossing).
fn polyline_hits(pts: &[(f64, f64)], r: &Rect) -> bool {
    if pts.len() == 1 {
        return r.contains_point(pts[0]);
    }
    pts.windows(2).any(|s| segment_hits(s[0], s[1], r))
}

/// Liang–Barsky clipping of the segment a–b against `r`.
fn segment_hits(a: (f64, f64), b: (f64, f64), r: &Rect) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x),
        (dx, r.x + r.w - a.0),
        (-dy, a.1 - r.y),
        (dy, r.y + r.h - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Estimated advance width of `s` at font size `size` [px] (DejaVu Sans proportions).
pub fn text_width(s: &str, size: f64) -> f64 {
    s.chars()
        .map(|c| match c {
            'i' | 'l' | 'j' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' => 0.32,
            ' ' | 'f' | 't' | 'r' | '(' | ')' | '[' | ']' | '-' | 'I' => 0.40,
            'm' | 'w' | 'M' | 'W' | '%' | '—' => 0.92,
            'A'..='Z' | '±' | '∠' | '²' | '⁻' | '¹' | '³' | '⁰'..='⁹' => 0.72,
            _ => 0.64,
        })
        .sum::<f64>()
        * size
}

/// An axis mapping data values to [0, 1].
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
    step: f64,
}

impl Axis {
    fn new(data: Option<(f64, f64)>, fixed: Option<(f64, f64)>, log: bool) -> Self {
        let (mut lo, mut hi) = fixed
            .or(data)
            .unwrap_or(if log { (1.0, 10.0) } else { (0.0, 1.0) });
        if log {
            lo = lo.max(f64::MIN_POSITIVE);
            hi = hi.max(lo);
            let (mut a, mut b) = (lo.log10(), hi.log10());
            if fixed.is_none() {
                a = a.floor();
                b = b.ceil();
            }
            if b - a < 1e-12 {
                a -= 1.0;
                b += 1.0;
            }
            return Self {
                lo: 10f64.powf(a),
                hi: 10f64.powf(b),
                log,
                step: 1.0,
            };
        }
        if (hi - lo).abs() < 1e-300 {
            let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            lo -= d;
            hi += d;
        }
        let step = nice_step((hi - lo) / 6.0);
        if fixed.is_none() {
            lo = (lo / step).floor() * step;
            hi = (hi / step).ceil() * step;
        }
        Self { lo, hi, log, step }
    }
    fn frac(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }
    fn valid(&self, v: f64) -> bool {
        v.is_finite() && (!self.log || v > 0.0)
    }
    /// Whether `v` lies on the axis (within its range).
    fn contains(&self, v: f64) -> bool {
        self.valid(v) && {
            let f = self.frac(v);
            (-1e-9..=1.0 + 1e-9).contains(&f)
        }
    }
    /// Number of decades of a logarithmic axis.
    fn decades(&self) -> f64 {
        self.hi.log10() - self.lo.log10()
    }
    /// Tick positions with a flag for major ticks (grid lines).
    fn ticks(&self) -> Vec<(f64, bool)> {
        let mut out = Vec::new();
        if self.log {
            let a = self.lo.log10().floor() as i32;
            let b = self.hi.log10().ceil() as i32;
            let decades = b - a;
            let every = (decades / 8 + 1).max(1);
            for e in a..=b {
                let base = 10f64.powi(e);
                if self.contains(base) {
                    out.push((base, (e - a) % every == 0));
                }
                if decades <= 8 {
                    for m in 2..10 {
                        let v = base * f64::from(m);
                        if v > self.lo && v < self.hi {
                            out.push((v, false));
                        }
                    }
                }
            }
        } else {
            let first = (self.lo / self.step - 1e-9).ceil() as i64;
            let last = (self.hi / self.step + 1e-9).floor() as i64;
            for k in first..=last {
                let v = k as f64 * self.step;
                out.push((if v.abs() < 1e-12 * self.step { 0.0 } else { v }, true));
            }
        }
        out
    }
    /// The ticks that carry a label, with the label: every major tick of a linear axis; the
    /// decades of a logarithmic one (1, 2 and 5 in each decade too when it spans at most
    /// three decades; every other or fewer decades when it spans many).
    fn labelled_ticks(&self) -> Vec<(f64, String)> {
        if !self.log {
            return self
                .ticks()
                .into_iter()
                .map(|(v, _)| (v, fmt_tick(v)))
                .collect();
        }
        let a = self.lo.log10().floor() as i32;
        let b = self.hi.log10().ceil() as i32;
        let every = ((b - a) / 8 + 1).max(1);
        let mults: &[f64] = if self.decades() <= 3.0 + 1e-9 {
            &[1.0, 2.0, 5.0]
        } else {
            &[1.0]
        };
        let mut out = Vec::new();
        for e in a..=b {
            if (e - a) % every != 0 {
                continue;
            }
            for &m in mults {
                let v = m * 10f64.powi(e);
                if self.contains(v) {
                    out.push((v, fmt_log_tick(m, e)));
                }
            }
        }
        out
    }
}

fn nice_step(raw: f64) -> f64 {
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let nice = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * p
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        if (m.abs() - 1.0).abs() < 1e-9 {
            return format!("{}1e{e}", if v < 0.0 { "-" } else { "" });
        }
        return format!("{m:.1}e{e}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    // a minus sign, not a hyphen
    s.replacen('-', "−", 1)
}

/// A logarithmic tick m·10^e: plain decimals from 0.001 to 10 000, else m·10ᵉ with a
/// superscript exponent.
fn fmt_log_tick(m: f64, e: i32) -> String {
    if (-3..=4).contains(&e) {
        return fmt_tick(m * 10f64.powi(e));
    }
    let sup: String = e
        .to_string()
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
        .collect();
    if m == 1.0 {
        format!("10{sup}")
    } else {
        format!("{m}·10{sup}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rectangles of an SVG whose tag contains `marker`.
    fn rects(svg: &str, marker: &str) -> Vec<Rect> {
        let num = |tag: &str, key: &str| -> f64 {
            let k = format!(" {key}=\"");
            let i = tag.find(&k).unwrap() + k.len();
            tag[i..].split('"').next().unwrap().parse().unwrap()
        };
        svg.split("<rect")
            .skip(1)
            .map(|t| t.split("/>").next().unwrap())
            .filter(|t| t.contains(marker))
            .map(|t| Rect {
                x: num(t, "x"),
                y: num(t, "y"),
                w: num(t, "width"),
                h: num(t, "height"),
            })
            .collect()
    }

    /// The text boxes (label backgrounds) of an SVG.
    fn label_boxes(svg: &str) -> Vec<Rect> {
        rects(svg, "fill-opacity=\"0.8\"")
    }

    #[test]
    fn renders_series_legend_and_annotations() {
        let mut p = Plot::new("PSD", "f [Hz]", "S [m²/Hz]").log_x().log_y();
        p.push(Series::new(
            "wheelset",
            vec![0.1, 1.0, 10.0],
            vec![1e-6, 1e-4, 1e-8],
        ));
        p.annotate(1.0, 1e-4, "1.00 Hz");
        let svg = p.to_svg();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("wheelset"));
        assert!(svg.contains("1.00 Hz"));
        assert!(svg.contains("<path"));
        assert!(svg.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn nice_ticks() {
        assert_eq!(nice_step(0.17), 0.2);
        assert_eq!(nice_step(4.0), 5.0);
        let a = Axis::new(Some((-0.3, 2.7)), None, false);
        let t: Vec<f64> = a.ticks().into_iter().map(|(v, _)| v).collect();
        assert_eq!(t.first().copied(), Some(-0.5));
        assert!(t.contains(&0.0));
        assert_eq!(fmt_tick(0.001), "0.001");
        assert_eq!(fmt_tick(1e-6), "1e-6");
        assert_eq!(fmt_tick(-2.5), "−2.5");
        // a short logarithmic axis is labelled 1-2-5, a long one at the decades
        let f = Axis::new(None, Some((0.1, 20.0)), true);
        let l: Vec<String> = f.labelled_ticks().into_iter().map(|(_, t)| t).collect();
        assert_eq!(l, ["0.1", "0.2", "0.5", "1", "2", "5", "10", "20"]);
        let s = Axis::new(None, Some((1e-9, 1e-2)), true);
        let l: Vec<String> = s.labelled_ticks().into_iter().map(|(_, t)| t).collect();
        assert_eq!(l.first().map(String::as_str), Some("10⁻⁹"));
        assert_eq!(l.last().map(String::as_str), Some("0.01"));
    }

    /// A fixed x range (a time axis) ends where the data end: no tick beyond it.
    #[test]
    fn a_fixed_range_has_no_ticks_past_its_end() {
        let a = Axis::new(None, Some((0.0, 57.52)), false);
        let t: Vec<f64> = a.ticks().into_iter().map(|(v, _)| v).collect();
        assert_eq!(t, [0.0, 10.0, 20.0, 30.0, 40.0, 50.0]);
        assert_eq!(a.hi, 57.52);
    }

    #[test]
    fn empty_and_degenerate_plots_do_not_panic() {
        let p = Plot::new("", "", "");
        assert!(p.to_svg().contains("</svg>"));
        let p =
            Plot::new("", "", "")
                .log_y()
                .with(Series::new("c", vec![1.0, 2.0], vec![0.0, -1.0]));
        assert!(p.to_svg().contains("</svg>"));
        let p = Plot::new("", "", "").with(Series::new("c", vec![1.0, 1.0], vec![2.0, 2.0]));
        assert!(p.to_svg().contains("</svg>"));
    }

    #[test]
    fn segment_rectangle_intersection() {
        let r = Rect {
            x: 0.0,
            y: 0.0,
            w: 10.0,
            h: 10.0,
        };
        assert!(segment_hits((-5.0, 5.0), (15.0, 5.0), &r));
        assert!(segment_hits((2.0, 2.0), (3.0, 3.0), &r));
        assert!(!segment_hits((-5.0, -1.0), (15.0, -1.0), &r));
        assert!(!segment_hits((11.0, 0.0), (20.0, 10.0), &r));
        assert!(segment_hits((-5.0, 15.0), (15.0, -5.0), &r));
    }

    /// Peak labels crowded at nearly the same frequency, and reference tags close together,
    /// get boxes that do not overlap each other, stay inside the plot and do not sit under
    /// the legend.
    #[test]
    fn crowded_labels_do_not_overlap_each_other_or_the_legend() {
        let f: Vec<f64> = (1..400).map(|k| 0.05 * f64::from(k)).collect();
        let s: Vec<f64> = f
            .iter()
            .map(|f| 1e-2 / (1.0 + ((f - 3.0) / 0.4).powi(2)) + 1e-5)
            .collect();
        let mut p = Plot::new("crowded", "frequency [Hz]", "PSD")
            .log_x()
            .log_y()
            .with(Series::new(
                "a channel with a long name",
                f.clone(),
                s.clone(),
            ));
        for (k, fk) in [2.9, 3.0, 3.1, 3.2, 2.8].iter().enumerate() {
            p.annotate(*fk, 1e-2 * (1.0 - 0.05 * k as f64), format!("{fk:.2} Hz"));
        }
        p.vline(4.30, "model reference", "4.30", "#555");
        p.vline(4.38, "model reference", "4.38", "#555");
        p.vline(4.67, "measured reference", "4.67", "#900");
        let svg = p.to_svg();
        let boxes = label_boxes(&svg);
        assert_eq!(boxes.len(), 8, "{svg}");
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                assert!(!a.overlaps(b), "{a:?} overlaps {b:?}");
            }
        }
        // the legend: the rect with fill-opacity 0.9, or else rows below the plot area
        for legend in rects(&svg, "fill-opacity=\"0.9\"") {
            for b in &boxes {
                assert!(!legend.overlaps(b), "{b:?} under the legend");
            }
        }
        for l in [
            "3.00 Hz",
            "2.80 Hz",
            "4.30",
            "4.38",
            "4.67",
            "model reference",
        ] {
            assert!(svg.contains(l), "{l} missing");
        }
        assert_eq!(svg.matches(">model reference<").count(), 1);
    }

    /// Data that fill every corner push the legend out below the plot area (the SVG grows),
    /// and a horizontal reference line is drawn and enters the automatic y range.
    #[test]
    fn legend_moves_below_when_no_corner_is_free() {
        let t: Vec<f64> = (0..2000).map(|k| f64::from(k) * 0.01).collect();
        let y: Vec<f64> = t.iter().map(|t| (40.0 * t).sin()).collect();
        let mut p = Plot::new("dense", "time [s]", "y [mm]")
            .x_range(0.0, 19.99)
            .with(Series::new("signal", t.clone(), y));
        p.hline(0.5, "limit", "+0.5", "#900");
        let svg = p.to_svg();
        assert!(svg.contains(r#"height="526""#), "{}", &svg[..200]);
        assert!(svg.contains(">signal<") && svg.contains(">limit<"));
        // a line beyond the data: the y axis reaches it
        p.hline(3.0, "", "", "#900");
        let (_, ya) = p.axes(700.0, 400.0);
        assert!(ya.hi >= 3.0);
        // a sparse series leaves a corner free: the legend stays inside
        let q =
            Plot::new("sparse", "x", "y").with(Series::new("s", vec![0.0, 1.0], vec![0.0, 1.0]));
        assert!(q.to_svg().contains(r#"height="500""#));
    }

    #[test]
    fn secondary_axis_ticks_and_shades() {
        let mut p = Plot::new("t", "time [s]", "y")
            .x_range(0.0, 50.0)
            .secondary_x("distance [m]", 31.6)
            .with(Series::new("s", vec![0.0, 50.0], vec![0.0, 1.0]));
        p.shade(0.0, 10.0, "run-in");
        let svg = p.to_svg();
        assert!(svg.contains(">distance [m]<"));
        // nice distance ticks: 0, 200, …, 1400
        assert!(svg.contains(">1400<") && svg.contains(">200<"), "{svg}");
        assert!(svg.contains(">run-in<"));
    }
}
