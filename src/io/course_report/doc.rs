//! The report as a list of blocks (headings, paragraphs, tables, figures) that both
//! documents are rendered from, and the two-glider table rows.

use super::REPORT_MARKER;
use crate::tools::{GliderData, Report};

/// One table: caption, header and rows of already formatted cells.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Table {
    pub(super) caption: String,
    pub(super) header: Vec<String>,
    pub(super) rows: Vec<Vec<String>>,
}

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Block {
    Title(String),
    Section(String),
    Subsection(String),
    Paragraph(String),
    Table(Table),
    /// A figure file of the report and its caption.
    Figure {
        file: String,
        caption: String,
    },
}

/// The SVG with the report marker just inside its root element.
fn mark_svg(svg: &str) -> String {
    match svg
        .find("<svg")
        .and_then(|i| svg[i..].find('>').map(|j| i + j + 1))
    {
        Some(k) => format!("{}\n{REPORT_MARKER}{}", &svg[..k], &svg[k..]),
        None => svg.to_string(),
    }
}

pub(super) struct Doc {
    pub(super) blocks: Vec<Block>,
    pub(super) figures: Vec<(String, String)>,
}

impl Doc {
    pub(super) fn section(&mut self, title: &str) {
        self.blocks.push(Block::Section(title.into()));
    }
    pub(super) fn subsection(&mut self, title: &str) {
        self.blocks.push(Block::Subsection(title.into()));
    }
    pub(super) fn para(&mut self, text: impl Into<String>) {
        self.blocks.push(Block::Paragraph(text.into()));
    }
    pub(super) fn table(&mut self, caption: &str, header: &[&str], rows: Vec<Vec<String>>) {
        self.blocks.push(Block::Table(Table {
            caption: caption.into(),
            header: header.iter().map(|h| h.to_string()).collect(),
            rows,
        }));
    }
    pub(super) fn figure(&mut self, file: &str, svg: String, caption: &str) {
        self.figures.push((file.to_string(), mark_svg(&svg)));
        self.blocks.push(Block::Figure {
            file: file.to_string(),
            caption: caption.into(),
        });
    }
}

/// One row of a two-glider table: its label and how to print a glider's cell.
pub(super) type Row<'a> = (&'a str, &'a dyn Fn(&GliderData) -> String);

/// Two-glider table rows: a label and one cell per glider.
pub(super) fn rows2(r: &Report, items: &[Row]) -> Vec<Vec<String>> {
    items
        .iter()
        .map(|(label, f)| {
            let mut row = vec![label.to_string()];
            row.extend(r.gliders().iter().map(|g| f(g)));
            row
        })
        .collect()
}

pub(super) fn header2<'a>(first: &'a str, r: &'a Report) -> Vec<&'a str> {
    let mut h = vec![first];
    h.extend(r.gliders().iter().map(|g| g.role.label()));
    h
}
