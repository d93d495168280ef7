//! The HTML document: one self-contained page with the figures inlined.

use super::doc::Block;
use super::REPORT_MARKER;

fn html_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// The SVG element alone, for inlining in HTML (no XML declaration or doctype).
fn inline_svg(svg: &str) -> &str {
    svg.find("<svg").map_or(svg, |i| &svg[i..])
}

fn html_paragraph(t: &str) -> String {
    t.split('`')
        .enumerate()
        .map(|(i, part)| {
            if i % 2 == 1 {
                format!("<code>{}</code>", html_escape(part))
            } else {
                html_escape(part)
            }
        })
        .collect()
}

const CSS: &str = "body{font-family:sans-serif;max-width:72em;margin:2em auto;padding:0 1em;color:#222;line-height:1.4}\
h1{font-size:1.6em}h2{font-size:1.3em;border-bottom:1px solid #ccc;margin-top:2em}h3{font-size:1.1em}\
table{border-collapse:collapse;margin:0.5em 0 1.5em}caption{text-align:left;font-style:italic;padding:0.3em 0}\
th,td{border:1px solid #bbb;padding:0.25em 0.6em;vertical-align:top}th{background:#f0f0f0}\
td.num{text-align:right;font-variant-numeric:tabular-nums}\
figure{margin:1em 0 2em}figure svg{max-width:100%;height:auto}figcaption{font-style:italic}";

fn is_number(s: &str) -> bool {
    s.parse::<f64>().is_ok()
}

pub(super) fn html(blocks: &[Block], figures: &[(String, String)]) -> String {
    let title = blocks
        .iter()
        .find_map(|b| match b {
            Block::Title(t) => Some(t.as_str()),
            _ => None,
        })
        .unwrap_or("glidersim report");
    let mut s = format!(
        "<!DOCTYPE html>\n{REPORT_MARKER}\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n",
        html_escape(title)
    );
    for b in blocks {
        match b {
            Block::Title(t) => s += &format!("<h1>{}</h1>\n", html_escape(t)),
            Block::Section(t) => s += &format!("<h2>{}</h2>\n", html_escape(t)),
            Block::Subsection(t) => s += &format!("<h3>{}</h3>\n", html_escape(t)),
            Block::Paragraph(t) => s += &format!("<p>{}</p>\n", html_paragraph(t)),
            Block::Table(t) => {
                s += &format!(
                    "<table>\n<caption>{}</caption>\n<thead><tr>",
                    html_escape(&t.caption)
                );
                for h in &t.header {
                    s += &format!("<th>{}</th>", html_escape(h));
                }
                s += "</tr></thead>\n<tbody>\n";
                for r in &t.rows {
                    s += "<tr>";
                    for c in r {
                        if is_number(c) {
                            s += &format!("<td class=\"num\">{}</td>", html_escape(c));
                        } else {
                            s += &format!("<td>{}</td>", html_escape(c));
                        }
                    }
                    s += "</tr>\n";
                }
                s += "</tbody>\n</table>\n";
            }
            Block::Figure { file, caption } => {
                let svg = figures
                    .iter()
                    .find(|(f, _)| f == file)
                    .map(|(_, svg)| inline_svg(svg))
                    .unwrap_or("");
                s += &format!(
                    "<figure data-file=\"{}\">\n{svg}\n<figcaption>{}</figcaption>\n</figure>\n",
                    html_escape(file),
                    html_escape(caption)
                );
            }
        }
    }
    s += "</body>\n</html>\n";
    s
}
