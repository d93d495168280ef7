"""A small design study with glidersim: load the course's baseline design, sweep the launch
energy, move the horizontal tail aft, sweep again, compare the ranges and plot both sweeps.

    python python/examples/design_study.py [--output DIR]

Writes DIR/design_study.png (range against launch energy), DIR/variant-design.json (the
changed design file, which the CLI reads too) and DIR/design_study.json (the numbers printed).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt

import glidersim

REPO = Path(__file__).resolve().parents[2]
GRID = (1.0, 20.0, 0.5)  # launch energies [ft-lbf]: min, max, step
TAIL_SHIFT_FT = -0.6  # the horizontal tail's move along x [ft] (negative: aft)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=Path("design-study"))
    args = parser.parse_args()
    args.output.mkdir(parents=True, exist_ok=True)

    # 1. The baseline design (geometry and materials; derived by the lifting line on load).
    baseline = glidersim.load(REPO / "scenarios" / "baseline-design.json")
    base_sweep = glidersim.sweep(baseline, energy=GRID)

    # 2. The variant: the same design as a dict, with the horizontal tail moved aft.
    doc = baseline.to_dict()
    tail = next(s for s in doc["surfaces"] if s["name"] == "horizontal tail")
    tail["root_quarter_chord[ft]"][0] += TAIL_SHIFT_FT
    doc["name"] = "baseline, tail 0.6 ft aft"
    variant_file = args.output / "variant-design.json"
    variant_file.write_text(json.dumps(doc, indent=2) + "\n")
    variant = glidersim.load(variant_file)
    derived = glidersim.design(variant)
    if derived.broken_rules:
        raise SystemExit(f"the variant breaks the rules: {derived.broken_rules}")
    var_sweep = glidersim.sweep(variant, energy=GRID)

    # 3. Compare the best range of each, and its energy.
    rows = []
    for label, glider, sw in [("baseline", baseline, base_sweep), ("variant", variant, var_sweep)]:
        rows.append(
            {
                "glider": label,
                "best_energy_ft_lbf": sw.best["energy_ft_lbf"],
                "best_range_ft": sw.best["range_ft"],
                # None when no energy of the grid flies clean (then there is no robust energy).
                "robust_energy_ft_lbf": sw.robust["energy_ft_lbf"] if sw.robust else None,
                "robust_range_ft": sw.robust["range_ft"] if sw.robust else None,
                "weight_lbf": glider.weight,
            }
        )
    for r in rows:
        robust = (
            f"robust {r['robust_range_ft']:8.2f} ft at {r['robust_energy_ft_lbf']:.3f} ft-lbf"
            if r["robust_range_ft"] is not None
            else "no robust energy (nothing flies clean)"
        )
        print(
            f"{r['glider']:>9}: best range {r['best_range_ft']:8.2f} ft at {r['best_energy_ft_lbf']:.3f} ft-lbf, "
            + robust
        )
    change = rows[1]["best_range_ft"] - rows[0]["best_range_ft"]
    print(f"moving the tail {abs(TAIL_SHIFT_FT)} ft aft changes the best range by {change:+.2f} ft")
    (args.output / "design_study.json").write_text(json.dumps(rows, indent=2) + "\n")

    # 4. The plot: range against launch energy, best points marked.
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, sw in [("baseline", base_sweep), ("tail 0.6 ft aft", var_sweep)]:
        line, = ax.plot(sw.energy, sw.range, marker=".", label=label)
        ax.plot([sw.best["energy_ft_lbf"]], [sw.best["range_ft"]], "*", ms=12, color=line.get_color())
    ax.set_xlabel("launch energy [ft-lbf]")
    ax.set_ylabel("range [ft]")
    ax.set_title("Competition range against launch energy")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    png = args.output / "design_study.png"
    fig.savefig(png, dpi=120)
    print(f"plot written to {png}")


if __name__ == "__main__":
    main()
