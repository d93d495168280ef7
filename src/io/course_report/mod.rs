//! The course report (handout IV.B, items 2-13) of a baseline and a new glider, rendered from
//! [`crate::tools::Report`] as one Markdown file, one self-contained HTML page (the figures
//! inlined) and the SVG figures beside them.
//!
//! Both documents are rendered from the same list of blocks (headings, paragraphs, tables,
//! figures), so they carry the same sections, tables and numbers. Every file written carries
//! [`REPORT_MARKER`]: an existing file in the output folder is replaced only when it is a
//! regular file with that marker (a previous report), never anything else.

mod aero;
mod doc;
mod files;
mod flights;
mod format;
mod geometry;
mod html;
mod markdown;
mod mass;
mod modes;

pub use files::{check_report_outputs, report_documents, write_report};

use crate::error::Result;
use crate::tools::Report;

use aero::{aero_center, performance, speeds, trim};
use doc::{Block, Doc};
use flights::{flights, sweeps};
use geometry::{geometry, overview, planform};
use html::html;
use markdown::markdown;
use mass::{mass, structure};
use modes::{cap, eigenvalues, handling};

/// The comment every file of a report carries (first line of the Markdown and the HTML, just
/// inside the root element of each SVG).
pub const REPORT_MARKER: &str = "<!-- written by glidersim report -->";

/// The Markdown and HTML file names in the report folder.
pub const REPORT_MARKDOWN: &str = "report.md";
pub const REPORT_HTML: &str = "report.html";

/// A rendered report: the two documents and the figures as (file name, SVG text).
#[derive(Debug, Clone)]
pub struct RenderedReport {
    pub markdown: String,
    pub html: String,
    pub figures: Vec<(String, String)>,
}

/// Render the report.
pub fn render_report(r: &Report) -> Result<RenderedReport> {
    let mut doc = Doc {
        blocks: Vec::new(),
        figures: Vec::new(),
    };
    doc.blocks.push(Block::Title(format!(
        "Glider report: {} against {}",
        r.baseline.glider.name, r.new_glider.glider.name
    )));
    doc.para(format!(
        "Written by glidersim {} (`glidersim report`) from {} (baseline) and {} (new glider), for the course report of handout IV.B, items 2 to 13. Each section below is one report item; an item the files do not support says so.",
        env!("CARGO_PKG_VERSION"),
        r.baseline.file.display(),
        r.new_glider.file.display()
    ));
    overview(&mut doc, r);
    geometry(&mut doc, r);
    mass(&mut doc, r);
    planform(&mut doc, r);
    structure(&mut doc, r);
    trim(&mut doc, r);
    doc.section("7. Design process");
    doc.para("Not in the files: describe the design process in the text (for example the design steps A4-A13 and the optimization that produced the design).");
    performance(&mut doc, r)?;
    aero_center(&mut doc, r)?;
    speeds(&mut doc, r);
    eigenvalues(&mut doc, r)?;
    cap(&mut doc, r);
    handling(&mut doc, r);
    flights(&mut doc, r)?;
    sweeps(&mut doc, r)?;
    Ok(RenderedReport {
        markdown: markdown(&doc.blocks),
        html: html(&doc.blocks, &doc.figures),
        figures: doc.figures,
    })
}
