//! Output: files checked before any work and written atomically, all or none, SVG plots of the analyses, trajectory CSV tables, the
//! course report (Markdown and HTML), and the MCAP and rerun flight logs. Depends on every layer below; nothing below depends on it.

pub(crate) mod course_report;
pub(crate) mod figure;
pub(crate) mod log_scene;
pub(crate) mod logs;
pub(crate) mod mcap_sink;
pub(crate) mod output;
pub(crate) mod plot;
#[cfg(feature = "rerun")]
pub(crate) mod rrd_sink;
pub(crate) mod trajectory;

pub use course_report::{
    check_report_outputs, render_report, report_documents, write_report, RenderedReport,
    REPORT_HTML, REPORT_MARKDOWN, REPORT_MARKER,
};
pub use logs::{write_flight_logs, LogRequest, RERUN_AVAILABLE};
pub use output::{
    abandon_outputs, check_outputs, create_dir, io_reason, temp_path, write_atomic, write_via_temp,
    AbandonedOutputs, OutputBatch, OWNED_RECORD,
};
pub use plot::{
    aero_center_plot_svg, eigenvalue_plot_svg, histogram_svg, history_plot_svg, polar_plot_svg,
    polar_quantities, response_plot_svg, sweep_plot_svg, trajectory_plots_svg, PolarAxis,
    PolarMark, PolarQuantity, TrajectoryRun, TRAJECTORY_FIGURES,
};
pub use trajectory::{trajectory_csv, trajectory_row, TRAJECTORY_COLUMNS};

pub(crate) use logs::stage_flight_logs;
pub(crate) use output::{check_owned, check_writable};
