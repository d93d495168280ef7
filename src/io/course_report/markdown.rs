//! The Markdown document.

use super::doc::Block;
use super::REPORT_MARKER;

/// Markdown text: characters that would start markup inside a line are escaped (`|` of a
/// table cell, emphasis, code, an HTML tag); brackets without a link target stay literal.
fn md_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        let tag = c == '<'
            && chars
                .peek()
                .is_some_and(|n| n.is_ascii_alphabetic() || matches!(n, '/' | '!' | '?'));
        if matches!(c, '\\' | '|' | '*' | '`') || tag {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

pub(super) fn markdown(blocks: &[Block]) -> String {
    let mut s = format!("{REPORT_MARKER}\n\n");
    for b in blocks {
        match b {
            Block::Title(t) => s += &format!("# {}\n\n", md_escape(t)),
            Block::Section(t) => s += &format!("## {}\n\n", md_escape(t)),
            Block::Subsection(t) => s += &format!("### {}\n\n", md_escape(t)),
            Block::Paragraph(t) => s += &format!("{}\n\n", md_paragraph(t)),
            Block::Table(t) => {
                s += &format!("*{}*\n\n", md_escape(&t.caption));
                let row = |cells: &[String]| {
                    let c: Vec<String> = cells.iter().map(|c| md_escape(c)).collect();
                    format!("| {} |\n", c.join(" | "))
                };
                s += &row(&t.header);
                s += &format!("|{}\n", "---|".repeat(t.header.len()));
                for r in &t.rows {
                    s += &row(r);
                }
                s += "\n";
            }
            Block::Figure { file, caption } => {
                s += &format!(
                    "![{}]({file})\n\n*{}*\n\n",
                    // Brackets in the alt text would end it.
                    md_escape(caption).replace('[', "\\[").replace(']', "\\]"),
                    md_escape(caption)
                );
            }
        }
    }
    s
}

/// A paragraph's text with `code` spans kept as code.
fn md_paragraph(t: &str) -> String {
    t.split('`')
        .enumerate()
        .map(|(i, part)| {
            if i % 2 == 1 {
                format!("`{part}`")
            } else {
                md_escape(part)
            }
        })
        .collect()
}
