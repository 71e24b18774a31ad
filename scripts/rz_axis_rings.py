#!/usr/bin/env python3
"""The r–z product–water interface next to the axis (docs/validation.md §14): a reduced
reproduction of the 137 kg TNT sphere at a/40 and a count of the water rings with negative
specific internal energy.

    python3 scripts/rz_axis_rings.py case OUT.toml      # write the reduced case
    undex run OUT.toml --out runs/rz_axis --no-figures  # ~20-60 s on 2 cores
    python3 scripts/rz_axis_rings.py count runs/rz_axis # per output time

The reduced case is cases/verification/tnt_sphere_137kg_rz at one spacing a/40 =
6.7934 mm with the water to 4 a instead of 8 a (1.087 m: the rarefaction from the free
outer surface reaches the interface, at R ≈ 0.5 m, only after the end), ending at 0.35 ms
with profiles at 0.2, 0.25 and 0.3 ms; only the R/a = 2.5 gauges (the R/a = 5 ones lie
outside the smaller ball). Up to 0.35 ms its rings follow the full case's.

`count` prints, per profile, the water rings with u < 0 within 3 spacings of the axis
(r < 3 Δ) and beyond, the minimum u and p of the water in both zones, and the gauges'
peaks. `--spacing` sets Δ [m]; `--planar` counts distances to either symmetry axis (for
the same case run with geometry = "planar"). Standard library only; SI units.
"""
import argparse
import csv
import glob
import os
import sys

CASE = os.path.join(os.path.dirname(__file__), "..", "cases", "verification", "tnt_sphere_137kg_rz", "case.toml")
A40 = 0.0067934


def write_case(out):
    s = open(CASE).read()
    s = s[: s.index('[[gauge]]\nname = "Ra5_theta0"')]
    for old, new in [
        ("radius_m = 2.173896", "radius_m = 1.086948"),
        ("spacing_m = 0.013586850", "spacing_m = %.7f" % A40),
        ("end_s = 7.0e-4", "end_s = 3.5e-4"),
        ("output_times_s = [1.0e-4, 3.0e-4, 7.0e-4]", "output_times_s = [2.0e-4, 2.5e-4, 3.0e-4]"),
        ('figures = ["gauges", "field_maps"]', "snapshots = false"),
    ]:
        if old not in s:
            sys.exit("the case file has changed: %r not found" % old)
        s = s.replace(old, new)
    open(out, "w").write(s)


def summary(zone):
    if not zone:
        return "-"
    neg = sum(1 for u, _ in zone if u < 0)
    return "%d rings, %d with u < 0, u_min %.3g J/kg, p_min %.3g Pa" % (
        len(zone), neg, min(u for u, _ in zone), min(p for _, p in zone))


def count(run, spacing, planar):
    for f in sorted(glob.glob(os.path.join(run, "profiles", "profile_*.csv"))):
        near, far, t = [], [], 0.0
        for row in csv.DictReader(open(f)):
            t = float(row["time_s"])
            if not row["material"].startswith("water"):
                continue
            x, y = float(row["x_m"]), float(row["y_m"])
            d = min(x, y) if planar else x
            (near if d < 3.0 * spacing else far).append(
                (float(row["specific_energy_j_kg"]), float(row["pressure_pa"])))
        print("t = %.3e s | r < 3 Δ: %s | beyond: %s" % (t, summary(near), summary(far)))
    gauges = os.path.join(run, "gauges.csv")
    if os.path.exists(gauges):
        rows = list(csv.reader(open(gauges)))
        data = [[float(v) for v in r] for r in rows[1:]]
        for k, name in enumerate(rows[0][1:], start=1):
            peak = max(data, key=lambda r: r[k])
            print("gauge %s: peak %.1f MPa at %.4f ms" % (name, peak[k] / 1e6, peak[0] * 1e3))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    c = sub.add_parser("case", help="write the reduced case")
    c.add_argument("out")
    n = sub.add_parser("count", help="count the water rings with u < 0 in a run's profiles")
    n.add_argument("run")
    n.add_argument("--spacing", type=float, default=A40)
    n.add_argument("--planar", action="store_true")
    a = ap.parse_args()
    if a.what == "case":
        write_case(a.out)
    else:
        count(a.run, a.spacing, a.planar)


if __name__ == "__main__":
    main()
