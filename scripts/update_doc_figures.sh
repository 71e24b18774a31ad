#!/usr/bin/env bash
# Regenerate the figures that the documentation shows (docs/figures/) from a full
# `undex reproduce` (a few minutes on 2 cores), the r–z TNT sphere's field map (under a
# minute) and the L/D = 3 cylinder's field map and directivity (1–3 minutes): nothing in
# docs/figures is drawn by hand.
#
#     scripts/update_doc_figures.sh            # reproduce into runs/reproduce, then copy
#     scripts/update_doc_figures.sh DIR        # copy from an existing full reproduce in DIR
set -euo pipefail
cd "$(dirname "$0")/.."
FIGURES=(fig1_pressure fig4_slab_peak_pressure fig6_sphere_peak_pressure fig_ratio_real_artificial fig_taylor_wave)
if [ $# -ge 1 ]; then
    src="$1"
else
    src=runs/reproduce
    cargo run --release --locked -- reproduce --out "$src" --force
fi
if grep -q "Quick mode" "$src/report.md"; then
    echo "$src is a --quick reproduce: the documentation shows the full-resolution figures" >&2
    exit 2
fi
for f in "${FIGURES[@]}"; do
    cp "$src/figures/$f.png" "docs/figures/$f.png"
done
echo "docs/figures: ${#FIGURES[@]} figures copied from $src"
rz=runs/doc_figures/tnt_sphere_137kg_rz
cargo run --release --locked -- run cases/verification/tnt_sphere_137kg_rz/case.toml --out "$rz" --force --quiet
cp "$rz/figures/field_map_0002.png" docs/figures/field_map_tnt_sphere_rz_300us.png
echo "docs/figures: the r–z field map at 300 µs copied from $rz"
cyl=runs/doc_figures/tnt_137kg_cylinder_ld3_rz
cargo run --release --locked -- run cases/underwater/tnt_137kg_cylinder_ld3_rz/case.toml --out "$cyl" --force --quiet
cp "$cyl/figures/field_map_0003.png" docs/figures/field_map_tnt_cylinder_ld3_rz_400us.png
cp "$cyl/figures/directivity.png" docs/figures/directivity_tnt_cylinder_ld3_rz.png
echo "docs/figures: the L/D = 3 cylinder's field map at 400 µs and directivity copied from $cyl"
