//! Output: files written atomically, SVG plots of the analyses, and the MCAP and rerun flight
//! logs. Depends on every layer below; nothing below depends on it.

pub(crate) mod logs;
pub(crate) mod mcap_sink;
pub(crate) mod output;
pub(crate) mod plot;
#[cfg(feature = "rerun")]
pub(crate) mod rrd_sink;

pub use logs::{write_flight_logs, LogRequest, RERUN_AVAILABLE};
pub use output::{check_writable, create_dir, write_atomic, write_via_temp};
pub use plot::{
    eigenvalue_plot_svg, histogram_svg, polar_plot_svg, polar_quantities, response_plot_svg,
    sweep_plot_svg, PolarQuantity,
};
