//! `report.html`: the markdown report as one self-contained HTML page.
//!
//! What it does: renders the markdown that [`super::report`] writes (headings, paragraphs,
//! lists, tables, fenced code, images, `code`, **bold** and links) as HTML with its style
//! sheet in the page, a table of contents of the sections, and every SVG figure inline
//! (each figure's clip-path id renamed so that the figures do not share one). The page loads
//! nothing: no script, no font, no style sheet, no image from elsewhere; it opens in any
//! browser from the file system.
//!
//! What it does not do: general markdown. It knows the subset the report is written in; other
//! text comes out as paragraphs, escaped.

use std::fmt::Write as _;

use crate::output::escape_markup;

/// The page of `md`; `figure(src)` gives the SVG text of an image's source, or `None` (the
/// image is then named in the page, not linked: the page loads nothing).
pub fn render(md: &str, figure: &dyn Fn(&str) -> Option<String>) -> String {
    let title = md
        .lines()
        .find_map(|l| l.strip_prefix("# "))
        .unwrap_or("Report")
        .trim()
        .to_string();
    let mut body = String::new();
    let mut toc: Vec<(String, String)> = Vec::new();
    let mut figures = 0usize;
    let lines: Vec<&str> = md.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let t = line.trim();
        if t.is_empty() {
            i += 1;
            continue;
        }
        if let Some(lang) = t.strip_prefix("```") {
            let mut code = String::new();
            i += 1;
            while i < lines.len() && !lines[i].trim_start().starts_with("```") {
                code.push_str(lines[i]);
                code.push('\n');
                i += 1;
            }
            i += 1;
            let _ = writeln!(
                body,
                "<pre class=\"{}\"><code>{}</code></pre>",
                escape_markup(lang.trim()),
                escape_markup(&code)
            );
            continue;
        }
        if let Some((level, text)) = heading(t) {
            let id = format!("s{}", toc.len() + 1);
            if level == 2 {
                toc.push((id.clone(), text.to_string()));
            }
            let _ = writeln!(body, "<h{level} id=\"{id}\">{}</h{level}>", inline(text));
            i += 1;
            continue;
        }
        if let Some((alt, src)) = image(t) {
            figures += 1;
            match figure(src) {
                Some(svg) => {
                    let _ = writeln!(
                        body,
                        "<figure>{}<figcaption>{}</figcaption></figure>",
                        unique_ids(&svg, figures),
                        escape_markup(alt)
                    );
                }
                None => {
                    let _ = writeln!(
                        body,
                        "<p class=\"missing\">Figure not available: {} ({})</p>",
                        escape_markup(alt),
                        escape_markup(src)
                    );
                }
            }
            i += 1;
            continue;
        }
        if t.starts_with('|') {
            let mut rows: Vec<&str> = Vec::new();
            while i < lines.len() && lines[i].trim().starts_with('|') {
                rows.push(lines[i].trim());
                i += 1;
            }
            body.push_str(&table(&rows));
            continue;
        }
        if t.starts_with("- ") || t.starts_with("* ") {
            body.push_str("<ul>\n");
            while i < lines.len() {
                let l = lines[i].trim();
                let Some(item) = l.strip_prefix("- ").or_else(|| l.strip_prefix("* ")) else {
                    break;
                };
                let mut text = item.to_string();
                i += 1;
                // continuation lines: indented, not a new item
                while i < lines.len()
                    && lines[i].starts_with("  ")
                    && !lines[i].trim().is_empty()
                    && !lines[i].trim().starts_with("- ")
                {
                    text.push(' ');
                    text.push_str(lines[i].trim());
                    i += 1;
                }
                let _ = writeln!(body, "<li>{}</li>", inline(&text));
            }
            body.push_str("</ul>\n");
            continue;
        }
        // a paragraph: up to a blank line or another block
        let mut text = String::new();
        while i < lines.len() {
            let l = lines[i].trim();
            if l.is_empty()
                || heading(l).is_some()
                || image(l).is_some()
                || l.starts_with('|')
                || l.starts_with("```")
                || (!text.is_empty() && (l.starts_with("- ") || l.starts_with("* ")))
            {
                break;
            }
            if !text.is_empty() {
                text.push(' ');
            }
            text.push_str(l);
            i += 1;
        }
        let _ = writeln!(body, "<p>{}</p>", inline(&text));
    }

    let mut page = String::new();
    let _ = write!(
        page,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n",
        escape_markup(&title)
    );
    // the contents of the sections after the title (before everything if there is none)
    let mut nav = String::new();
    if toc.len() > 1 {
        nav.push_str("<nav><strong>Contents</strong><ol>\n");
        for (id, text) in &toc {
            let _ = writeln!(nav, "<li><a href=\"#{id}\">{}</a></li>", inline(text));
        }
        nav.push_str("</ol></nav>\n");
    }
    let at = body.find("</h1>\n").map_or(0, |i| i + "</h1>\n".len());
    body.insert_str(at, &nav);
    page.push_str("<main>\n");
    page.push_str(&body);
    page.push_str("</main>\n</body>\n</html>\n");
    page
}

const STYLE: &str = "body { font-family: 'DejaVu Sans', Verdana, Arial, sans-serif; font-size: 14px; line-height: 1.45; color: #222; margin: 0 auto; padding: 16px 28px 40px; max-width: 1260px; }
h1 { font-size: 24px; border-bottom: 2px solid #333; padding-bottom: 6px; }
h2 { font-size: 19px; border-bottom: 1px solid #bbb; padding-bottom: 3px; margin-top: 34px; }
h3 { font-size: 16px; margin-top: 26px; }
nav { background: #f6f6f6; border: 1px solid #ddd; padding: 8px 16px; margin: 12px 0 20px; }
nav ol { margin: 4px 0; columns: 2; }
table { border-collapse: collapse; margin: 10px 0 16px; font-size: 13px; }
th, td { border: 1px solid #ccc; padding: 3px 8px; vertical-align: top; }
th { background: #eef1f5; text-align: left; }
tr:nth-child(even) td { background: #fafafa; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
code { background: #f2f2f2; padding: 0 3px; border-radius: 3px; font-size: 12.5px; }
pre { background: #f6f6f6; border: 1px solid #ddd; padding: 8px 12px; overflow-x: auto; }
pre code { background: none; padding: 0; }
figure { margin: 18px 0 26px; }
figure svg { max-width: 100%; height: auto; display: block; }
figcaption { font-size: 13px; color: #555; margin-top: 4px; }
p.missing { color: #a33; font-style: italic; }
";

/// `## Text` → (2, "Text").
fn heading(t: &str) -> Option<(usize, &str)> {
    let level = t.chars().take_while(|&c| c == '#').count();
    (1..=6)
        .contains(&level)
        .then(|| t[level..].strip_prefix(' '))
        .flatten()
        .map(|text| (level, text.trim()))
}

/// A line that is one image: `![alt](src)`.
fn image(t: &str) -> Option<(&str, &str)> {
    let rest = t.strip_prefix("![")?;
    let (alt, rest) = rest.split_once("](")?;
    let src = rest.strip_suffix(')')?;
    (!src.contains(' ')).then_some((alt, src))
}

/// A markdown table (header, separator, rows) as HTML; cells holding a number are aligned
/// right.
fn table(rows: &[&str]) -> String {
    let cells = |r: &str| -> Vec<String> {
        let r = r.trim().trim_start_matches('|').trim_end_matches('|');
        r.split('|').map(|c| c.trim().to_string()).collect()
    };
    let mut s = String::from("<table>\n");
    let mut body_rows = rows.iter();
    if let Some(h) = body_rows.next() {
        s.push_str("<thead><tr>");
        for c in cells(h) {
            let _ = write!(s, "<th>{}</th>", inline(&c));
        }
        s.push_str("</tr></thead>\n<tbody>\n");
    }
    for r in body_rows {
        let cs = cells(r);
        if cs
            .iter()
            .all(|c| !c.is_empty() && c.chars().all(|ch| matches!(ch, '-' | ':')))
        {
            continue;
        }
        s.push_str("<tr>");
        for c in cs {
            if is_number(&c) {
                let _ = write!(s, "<td class=\"num\">{}</td>", inline(&c));
            } else {
                let _ = write!(s, "<td>{}</td>", inline(&c));
            }
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody>\n</table>\n");
    s
}

/// A cell that reads as a number (with a sign, a unit-free exponent or a percentage).
fn is_number(c: &str) -> bool {
    let t = c
        .trim()
        .trim_end_matches('%')
        .trim()
        .replace('−', "-")
        .replace(' ', "");
    !t.is_empty() && t.parse::<f64>().is_ok()
}

/// Inline markdown: `code`, **bold**, [text](link); everything else escaped.
fn inline(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix('`')
            && let Some((code, after)) = r.split_once('`')
        {
            let _ = write!(out, "<code>{}</code>", escape_markup(code));
            rest = after;
            continue;
        }
        if let Some(r) = rest.strip_prefix("**")
            && let Some((bold, after)) = r.split_once("**")
        {
            let _ = write!(out, "<strong>{}</strong>", inline(bold));
            rest = after;
            continue;
        }
        if let Some(r) = rest.strip_prefix('[')
            && let Some((text, after)) = r.split_once("](")
            && let Some((href, after)) = after.split_once(')')
            && !text.contains('[')
            && !href.contains(' ')
        {
            let _ = write!(
                out,
                "<a href=\"{}\">{}</a>",
                escape_markup(href).replace('"', "&quot;"),
                inline(text)
            );
            rest = after;
            continue;
        }
        let c = rest.chars().next().expect("rest is not empty");
        out.push_str(&escape_markup(&c.to_string()));
        rest = &rest[c.len_utf8()..];
    }
    out
}

/// Rename the SVG's clip-path id (`plotclip`, the plotter's only id) for the `k`-th figure of
/// the page, and drop an XML declaration if there is one.
fn unique_ids(svg: &str, k: usize) -> String {
    let svg = match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    };
    svg.replace("id=\"plotclip\"", &format!("id=\"plotclip{k}\""))
        .replace("url(#plotclip)", &format!("url(#plotclip{k})"))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SVG: &str = r#"<svg xmlns="http://www.w3.org/2000/svg"><clipPath id="plotclip"><rect/></clipPath><g clip-path="url(#plotclip)"></g></svg>"#;

    #[test]
    fn renders_the_report_subset_with_figures_inline() {
        let md = "# corail — simulation report\n\nA coach, `models/corail.yaml`,\non **Y 32** bogies.\n\n## Model\n\n- file: `a.yaml`\n- 7 bodies\n  and more\n\n| body | mass [kg] |\n|---|---|\n| carbody | 32000 |\n| a<b | −1.5 % |\n\n```text\nfailed at t = 1 s\n```\n\n## Figures\n\n![PSD of y](psd_y.svg)\n\n![Second](psd_y.svg)\n\n![Gone](nothing.svg)\n";
        let html = render(md, &|src| (src == "psd_y.svg").then(|| SVG.to_string()));
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.contains("<title>corail — simulation report</title>"));
        assert!(
            html.contains(
                "<p>A coach, <code>models/corail.yaml</code>, on <strong>Y 32</strong> bogies.</p>"
            ),
            "{html}"
        );
        assert!(html.contains("<li>7 bodies and more</li>"), "{html}");
        assert!(html.contains("<th>mass [kg]</th>"));
        assert!(html.contains("<td class=\"num\">32000</td>"));
        assert!(
            html.contains("<td>a&lt;b</td><td class=\"num\">−1.5 %</td>"),
            "{html}"
        );
        assert!(html.contains("<pre class=\"text\"><code>failed at t = 1 s\n</code></pre>"));
        // a table of contents of the sections, after the title
        assert!(html.find("<nav>").unwrap() > html.find("</h1>").unwrap());
        assert!(
            html.contains("<a href=\"#s1\">Model</a>")
                && html.contains("<a href=\"#s2\">Figures</a>"),
            "{html}"
        );
        // both figures inline, each with its own clip path
        assert!(html.contains("id=\"plotclip1\"") && html.contains("url(#plotclip1)"));
        assert!(html.contains("id=\"plotclip2\"") && html.contains("url(#plotclip2)"));
        assert!(!html.contains("id=\"plotclip\""));
        assert!(html.contains("<figcaption>PSD of y</figcaption>"));
        // a missing figure is named, not linked: the page loads nothing
        assert!(html.contains("Figure not available: Gone (nothing.svg)"));
        assert!(
            !html.contains("<img")
                && !html.contains("src=")
                && !html.contains("<link")
                && !html.contains("<script")
        );
    }

    #[test]
    fn inline_markup_and_numbers() {
        assert_eq!(
            inline("a `b<c` **d** [e](f.md)"),
            "a <code>b&lt;c</code> <strong>d</strong> <a href=\"f.md\">e</a>"
        );
        assert_eq!(
            inline("unclosed `tick and **star"),
            "unclosed `tick and **star"
        );
        assert!(is_number("−0.25") && is_number("+4.5 %") && is_number("1.2e-3"));
        assert!(!is_number("no peak") && !is_number("") && !is_number("0.5, 1.2"));
        assert_eq!(heading("### PSD peaks"), Some((3, "PSD peaks")));
        assert_eq!(heading("#no"), None);
        assert_eq!(image("![a b](c.svg)"), Some(("a b", "c.svg")));
    }
}
