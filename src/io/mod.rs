//! Output: files checked before any work and written atomically, all or none, SVG plots of the analyses, and the MCAP and rerun flight
//! logs. Depends on every layer below; nothing below depends on it.

pub(crate) mod logs;
pub(crate) mod mcap_sink;
pub(crate) mod output;
pub(crate) mod plot;
#[cfg(feature = "rerun")]
pub(crate) mod rrd_sink;

pub use logs::{stage_flight_logs, write_flight_logs, LogRequest, RERUN_AVAILABLE};
pub use output::{
    check_outputs, check_writable, create_dir, temp_path, write_atomic, write_via_temp, OutputBatch,
};
pub use plot::{
    eigenvalue_plot_svg, histogram_svg, history_plot_svg, polar_plot_svg, polar_quantities,
    response_plot_svg, sweep_plot_svg, PolarQuantity,
};
