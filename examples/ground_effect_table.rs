//! Regenerates the universal ground-effect table, `src/model/ground_effect_ratios.bin`, from
//! glidersim's lifting line (run after any change to the lifting line):
//!
//!     cargo run --release --example ground_effect_table
//!
//! Prints the grid and the time taken; tests/ground_effect.rs checks the file against direct
//! solutions.

use glidersim::model::ground_effect_universal::{Grid, UniversalTable};

fn main() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/model/ground_effect_ratios.bin");
    let grid = Grid::SHIPPED;
    let start = std::time::Instant::now();
    let table = UniversalTable::generate(grid).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(&path, table.to_bytes()).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    println!(
        "{}: aspect ratio {:.3}..{:.3} ({} nodes in ln AR) x taper {}..{} ({} nodes in sqrt(taper)), {} elements per semispan, {:.1} s",
        path.display(),
        grid.aspect_ratio(0),
        grid.aspect_ratio(grid.log_aspect_ratio.count - 1),
        grid.log_aspect_ratio.count,
        grid.taper(0),
        grid.taper(grid.sqrt_taper.count - 1),
        grid.sqrt_taper.count,
        grid.elements,
        start.elapsed().as_secs_f64()
    );
}
