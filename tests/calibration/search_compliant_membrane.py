#!/usr/bin/python3
"""A compliant membrane for the paper's type 2 and 3 numbers: a study of the linear model (run
once offline; not a test). What it found is in docs/decoupler.md ("A compliant membrane").

The decoupler path is written as the pressure it needs per volume it passes, Zd(w), so that
(track and chamber as in hem's one-harmonic balance, the track's local loss left out: it is
blocked at 100-200 Hz)

    K* = kr + j w br + Ap^2 Ku / (1 + Ku/Zt + Ku/Zd),   Zt = rho li (-w^2 + j w 32 mu/(rho di^2)) / Ai.

  one-dof   Zd = Zs - M w^2 + j w R: hem's membrane (a fluid slug on the membrane's stiffness) with
            a viscous loss; coordinates Zs/Ku, its resonance on Zs alone (Hz), damping ratio.
  two-dof   Zd = -M1 w^2 + j w R1 + Kc Zm / (Kc + Zm),  Zm = Zs - Mm w^2 + j w Rm: the fluid in the
            cage's holes (M1, R1), a compliance Kc between it and the membrane (the membrane's
            bulging, the fluid between), the membrane on its stiffness (Zs, Mm, Rm); coordinates
            Zs/Ku, Kc/Ku, sqrt(Ku/M1)/2pi, sqrt(Zs/Mm)/2pi (Hz), the two damping ratios.

Linear, so both Case 2 amplitudes give one curve. Scored on 20-205 Hz in 2 Hz steps (the paper's
132 Hz is not on a 5 Hz grid), each extremum placed by a parabola through its three points, so
that the cost is smooth in the parameters (on the 5 Hz grid's points it is flat between steps,
and Nelder-Mead stalls); each miss in units of the issue's tolerance (4 %, 6 Hz), squared, with a
wall beyond it, a peak at the grid's end penalised. Checked against hem's equivalent-linear
model: the one-dof path with the preset's membrane (its loss and contact off) equals it within
3e-6 at 60-180 Hz (the track's local loss, left out here, is the difference).

With --max-stroke V (mm^3) a two-dof membrane whose surface sweeps more than V at 0.1 mm (the
larger Case 2 amplitude; the volume through the cage's holes, which hem's cage limits) is
penalised, so that it stays off a cage of that volume (Ad h) and the linear result holds in the
time domain; with --max-f1 F the holes' fluid resonance (sqrt(Ku/M1)/2 pi)
is kept below F Hz (a faster one makes the time domain's steps smaller). With --area-mm2 and
--gap-mm each two-dof result is also printed as hem's compliant decoupler (effects.hpp), and with
--check scored on hem's time-domain model as search_decoupler_td.py scores it (5 Hz grid).

  /usr/bin/python3 tests/calibration/search_compliant_membrane.py type2|type3 one-dof|two-dof \
      [--starts 8] [--seed 1] [--hem build/release/hem] [--max-stroke V] [--max-f1 F] \
      [--area-mm2 A --gap-mm H [--kc-n-per-mm K] [--check]]
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

# The targets and the Nelder-Mead of the time-domain search, beside this file.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from search_decoupler_td import TARGETS, Search, nelder_mead  # noqa: E402

GRID = np.arange(20, 206, 2.0)


def stiffness(p, f, Zd):
    w = 2 * math.pi * f
    rho, Ku, Ai, Ap = p["rho_kg_per_m3"], p["Ku_n_per_m5"], p["Ai_m2"], p["Ap_m2"]
    friction = 32 * p["mu_pa_s"] / (rho * p["di_m"] ** 2)
    Zt = rho * p["li_m"] * (-w * w + 1j * w * friction) / Ai
    return p["kr_n_per_m"] + 1j * w * p["br_ns_per_m"] + Ap * Ap * Ku / (1 + Ku / Zt + Ku / Zd(w))


def one_dof(Ku, x):
    s, f0, zeta = np.exp(x)
    Zs = s * Ku
    M = Zs / (2 * math.pi * f0) ** 2
    R = 2 * zeta * math.sqrt(Zs * M)
    return lambda w: Zs - M * w * w + 1j * w * R


def two_dof_coefficients(Ku, x):
    """(M1, R1, Kc, Zs, Mm, Rm) of the coordinates."""
    s, c, f1, fm, zeta1, zetam = np.exp(x)
    Zs, Kc = s * Ku, c * Ku
    M1, Mm = Ku / (2 * math.pi * f1) ** 2, Zs / (2 * math.pi * fm) ** 2
    R1, Rm = 2 * zeta1 * math.sqrt(Ku * M1), 2 * zetam * math.sqrt(Zs * Mm)
    return M1, R1, Kc, Zs, Mm, Rm


def two_dof(Ku, x):
    M1, R1, Kc, Zs, Mm, Rm = two_dof_coefficients(Ku, x)

    def Zd(w):
        Zm = Zs - Mm * w * w + 1j * w * Rm
        return -M1 * w * w + 1j * w * R1 + Kc * Zm / (Kc + Zm)

    return Zd


def membrane_stroke_mm3(p, x, amplitude_m=0.1e-3, grid=None):
    """The largest volume the two-dof membrane's surface sweeps (the flow through the cage's
    holes, q1; hem's cage stops it there) on the grid at the given drive amplitude:
    p1 = Ku Ap Y1 / (1 + Ku/Zt + Ku/Zd), q1 = p1 / Zd."""
    Ku = p["Ku_n_per_m5"]
    M1, R1, Kc, Zs, Mm, Rm = two_dof_coefficients(Ku, x)
    rho = p["rho_kg_per_m3"]
    friction = 32 * p["mu_pa_s"] / (rho * p["di_m"] ** 2)
    largest = 0.0
    for f in GRID if grid is None else grid:
        w = 2 * math.pi * f
        Zt = rho * p["li_m"] * (-w * w + 1j * w * friction) / p["Ai_m2"]
        Zm = Zs - Mm * w * w + 1j * w * Rm
        Zd = -M1 * w * w + 1j * w * R1 + Kc * Zm / (Kc + Zm)
        p1 = Ku * p["Ap_m2"] * amplitude_m / (1 + Ku / Zt + Ku / Zd)
        largest = max(largest, abs(p1 / Zd))
    return largest * 1e9


def hem_decoupler(p, x, area_m2, gap_m, kc_n_per_m):
    """The two-dof path as hem's compliant decoupler (effects.hpp) of area Ad: M1 = rho ld / Ad,
    R1 = cf / Ad^2, Kc = 1 / (cb Ad^2), Zs = kd / Ad^2, Mm = mm / Ad^2, Rm = cm / Ad^2."""
    M1, R1, Kc, Zs, Mm, Rm = two_dof_coefficients(p["Ku_n_per_m5"], x)
    A2 = area_m2 * area_m2
    return dict(Ad_m2=area_m2, ld_m=M1 * area_m2 / p["rho_kg_per_m3"], gap_m=gap_m,
                kd_n_per_m=Zs * A2, kc_n_per_m=kc_n_per_m, xi=0.0, cb_m_per_n=1 / (Kc * A2),
                mm_kg=Mm * A2, cf_ns_per_m=R1 * A2, cm_ns_per_m=Rm * A2)


def numbers(K, kind):
    """(min K, its f, peak K, its f, mean, peak inside the grid), the extrema by a parabola."""
    def vertex(i):
        if not 0 < i < len(GRID) - 1:
            return GRID[i], K[i]
        y0, y1, y2 = K[i - 1 : i + 2]
        den = y0 - 2 * y1 + y2
        d = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        return GRID[i] + d * (GRID[1] - GRID[0]), y1 - 0.25 * (y0 - y2) * d

    low = (GRID >= 100) & (GRID <= 160)
    band = (GRID >= 100) & (GRID <= 200)
    i = int(np.argmin(np.where(low, K, np.inf)))
    j = int(np.argmax(np.where(band, K, -np.inf)))
    (mf, mK), (pf, pK) = vertex(i), vertex(j)
    mean = K[GRID < 160].mean() if kind == "type2" else K[GRID <= 200].mean()
    return mK, mf, pK, pf, mean, GRID[j] < 200 and K[j] > K[j + 1]


def cost(p, path, x, kind, margin=1.0, max_stroke=None, max_f1=None):
    Zd = path(p["Ku_n_per_m5"], x)
    K = np.array([abs(stiffness(p, f, Zd)) / 1e3 for f in GRID])
    mK, mf, pK, pf, mean, inside = numbers(K, kind)
    t = TARGETS[kind]
    e = [(mK / t["minK"] - 1) / 0.04, (mf - t["minf"]) / 6, (pK / t["peakK"] - 1) / 0.04,
         (pf - t["peakf"]) / 6, (mean / t["mean"] - 1) / 0.04]
    e = [v / margin for v in e]
    value = sum(v * v for v in e) + sum(100 * (abs(v) - 1) ** 2 for v in e if abs(v) > 1)
    if max_stroke:
        value += 100 * max(0.0, membrane_stroke_mm3(p, x) / max_stroke - 1) ** 2
    if max_f1:
        value += 100 * max(0.0, math.exp(x[2]) / max_f1 - 1) ** 2
    return value + (0 if inside else 50), (mK, mf, pK, pf, mean)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("kind", choices=TARGETS)
    parser.add_argument("path", choices=["one-dof", "two-dof"])
    parser.add_argument("--starts", type=int, default=8)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--hem", default="build/release/hem")
    parser.add_argument("--max-stroke", type=float, help="mm^3 the membrane may sweep at 0.1 mm")
    parser.add_argument("--max-f1", type=float, help="Hz: the holes' fluid resonance at most")
    parser.add_argument("--area-mm2", type=float, help="print each result as hem's decoupler")
    parser.add_argument("--gap-mm", type=float, default=1.0)
    parser.add_argument("--kc-n-per-mm", type=float, default=392.7, help="the cage's stiffness")
    parser.add_argument("--check", action="store_true", help="score it on hem's time domain")
    a = parser.parse_args()
    out = subprocess.run([a.hem, "presets", "inertia-track-216"], capture_output=True, text=True,
                         check=True)
    p = json.loads(out.stdout)  # type 1's chamber, track and rubber
    rng = np.random.default_rng(a.seed)
    path = one_dof if a.path == "one-dof" else two_dof
    for start in range(a.starts):
        if a.path == "one-dof":
            x0 = [rng.uniform(0.05, 0.4), rng.uniform(40, 120), rng.uniform(0.02, 0.4)]
        else:
            x0 = [rng.uniform(0.05, 0.4), rng.uniform(0.3, 5), rng.uniform(60, 200),
                  rng.uniform(150, 400), rng.uniform(0.02, 0.3), rng.uniform(0.02, 0.3)]
        # Aimed within 0.75 x the tolerances, reported against them.
        x = nelder_mead(lambda x: cost(p, path, x, a.kind, 0.75, a.max_stroke, a.max_f1)[0],
                        np.log(x0), 0.3, 800)
        value, (mK, mf, pK, pf, mean) = cost(p, path, x, a.kind, 1.0, a.max_stroke, a.max_f1)
        print(f"start {start}: cost {value:.3g}  min {mK:.1f} N/mm at {mf:.1f} Hz, "
              f"peak {pK:.1f} at {pf:.1f}, mean {mean:.1f};  coordinates "
              f"{[round(v, 4) for v in np.exp(x)]}", flush=True)
        if a.path == "two-dof":
            case1 = membrane_stroke_mm3(p, x, 0.4e-3, np.arange(30, 51, 2.0))
            print(f"    swept at 0.1 mm {membrane_stroke_mm3(p, x):.0f} mm^3 (Case 2), at 0.4 mm "
                  f"over 30-50 Hz {case1:.0f} mm^3 (Case 1)")
            if a.area_mm2:
                q = json.loads(json.dumps(p))
                q["effects"] = {"decoupler": hem_decoupler(p, x, a.area_mm2 * 1e-6,
                                                           a.gap_mm * 1e-3,
                                                           a.kc_n_per_mm * 1e3)}
                print("    " + json.dumps(q["effects"]["decoupler"]), flush=True)
                if a.check:
                    print("    time domain:", Search(a.hem, a.kind).cost(q), flush=True)


if __name__ == "__main__":
    main()
