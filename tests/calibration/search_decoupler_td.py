#!/usr/bin/python3
"""Search of the decoupler membrane for the paper's type 2 and 3 numbers, on the time-domain
model itself, for hem's rigid membrane (run once offline; not a test; the presets are now
compliant membranes, search_compliant_membrane.py). A fit with the one-harmonic balance corrected
by the time domain went wrong where the membrane strikes its cage (several periodic branches,
where the two models disagree). This one drives
`hem simulate --method time-domain` (the model the rig and the dashboard's Fig. 5 use) and scores
its K* exactly as tests/support/decoupler_case2.hpp does: the modulus averaged over the two
Case 2 amplitudes (0.05, 0.1 mm) on 20-205 Hz in 5 Hz steps; the second minimum over
100-160 Hz, the second peak over 100-200 Hz (a peak at the grid's end is penalised), the mean
below 160 Hz (type 2) or over 20-200 Hz (type 3); each miss in units of the issue's tolerance
(4 % in value, 6 Hz in frequency), squared, plus a wall beyond it. A request that needs more
than 4e7 RK4 steps (a membrane that rattles and never settles) is refused and scores 1e9.

The membrane is searched in scaled coordinates, each in its logarithm: the area Ad, the fluid
resonance fp = sqrt((kd + Ku Ad^2) / (rho ld Ad)) / 2 pi, the half-gap h, r = Ku Ad^2 / kd (how
far the membrane short-circuits the chamber: the level below the dip is kr + Ku Ap^2 / (1 + r)),
kc / (Ku Ad^2), the loss xi, and a factor on the chamber's Ku (the type 1 mount's 40.1 GN/m^5).

  /usr/bin/python3 tests/calibration/search_decoupler_td.py type2|type3 START.json ITERATIONS \
      [FREE] [--hem build/release/hem] [--step 0.2] [--margin 1.0]

START.json: a list of starts, each [Ad_m2, fp_hz, gap_m, r, kc_over_KuAd2, xi, Ku_factor] and
optionally kr_factor (the sample's own rubber, against type 1's 217.84 N/mm);
FREE: the indices moved (a JSON list; default all). Nelder-Mead from each start; every
improvement is printed with its decoupler as JSON and the four numbers
((min K, f), (peak K, f), mean, peak inside the grid). What it found is in docs/decoupler.md.
"""
import argparse
import csv
import json
import math
import subprocess
import tempfile

import numpy as np

TARGETS = {
    "type2": dict(minK=209.29, minf=132, peakK=789.11, peakf=180, mean=260.00),
    "type3": dict(minK=316.03, minf=132, peakK=402.38, peakf=170, mean=341.57),
}


class Search:
    def __init__(self, hem, kind, margin=1.0):
        # margin < 1 aims inside the tolerances (0.75: 3 % and 4.5 Hz), so that the
        # result still meets them after rounding or a small change of the model.
        self.hem, self.kind, self.margin = hem, kind, margin
        out = subprocess.run([hem, "presets", "track-decoupler"], capture_output=True, text=True,
                             check=True)
        self.base = json.loads(out.stdout)
        self.best = (math.inf, None)

    def params(self, Ad, fp, gap, r, kc_ratio, xi, ku_factor=1.0, kr_factor=1.0):
        p = json.loads(json.dumps(self.base))
        Ku = p["Ku_n_per_m5"] * ku_factor
        p["kr_n_per_m"] *= kr_factor
        kd = Ku * Ad * Ad / r
        mass = (kd + Ku * Ad * Ad) / (2 * math.pi * fp) ** 2
        p["Ku_n_per_m5"] = Ku
        p["effects"]["decoupler"] = dict(Ad_m2=Ad, ld_m=mass / (p["rho_kg_per_m3"] * Ad),
                                         gap_m=gap, kd_n_per_m=kd,
                                         kc_n_per_m=kc_ratio * Ku * Ad * Ad, xi=xi)
        return p

    def modulus(self, p):
        with tempfile.NamedTemporaryFile("w", suffix=".json") as f:
            json.dump(p, f)
            f.flush()
            r = subprocess.run([self.hem, "simulate", "--params", f.name, "--amplitude-mm",
                                "0.05,0.1", "--freq-hz", "20:205:5", "--method", "time-domain",
                                "--max-steps", "4e7"], capture_output=True, text=True)
        if r.returncode != 0:
            return None
        rows = csv.DictReader(l for l in r.stdout.splitlines() if not l.startswith("#"))
        by = {}
        for row in rows:
            by.setdefault(float(row["frequency_hz"]), []).append(float(row["modulus_n_per_mm"]))
        f = sorted(by)
        return f, [sum(by[x]) / len(by[x]) for x in f]

    def cost(self, p):
        curve = self.modulus(p)
        if curve is None:
            return 1e9, None
        f, k = curve
        mi = min((k[i], f[i]) for i in range(len(f)) if 100 <= f[i] <= 160)
        pk = max((k[i], f[i], i) for i in range(len(f)) if 100 <= f[i] <= 200)
        inside = k[pk[2]] > k[pk[2] + 1]
        band = [i for i in range(len(f)) if (f[i] < 160 if self.kind == "type2" else f[i] <= 200)]
        mean = sum(k[i] for i in band) / len(band)
        t = TARGETS[self.kind]
        value, hz = 0.04 * self.margin, 6 * self.margin
        misses = [(mi[0] - t["minK"]) / (value * t["minK"]), (mi[1] - t["minf"]) / hz,
                  (pk[0] - t["peakK"]) / (value * t["peakK"]), (pk[1] - t["peakf"]) / hz,
                  (mean - t["mean"]) / (value * t["mean"])]
        c = sum(m * m + (10 * (abs(m) - 1) if abs(m) > 1 else 0) for m in misses)
        return c + (0 if inside else 50), (mi, pk[:2], mean, inside)

    def __call__(self, full, free, z):
        x = full.copy()
        x[free] = z
        p = self.params(*np.exp(x))
        c, numbers = self.cost(p)
        if c < self.best[0]:
            self.best = (c, p)
            print("%.4g" % c, " ".join("%.4g" % v for v in np.exp(x)),
                  json.dumps(p["effects"]["decoupler"]), "Ku", p["Ku_n_per_m5"], numbers,
                  flush=True)
        return c


def nelder_mead(f, x0, step, iterations):
    n = len(x0)
    simplex = [np.array(x0, float)] + [np.array(x0, float) + step * np.eye(n)[i] for i in range(n)]
    values = [f(s) for s in simplex]
    for _ in range(iterations):
        order = np.argsort(values)
        simplex, values = [simplex[i] for i in order], [values[i] for i in order]
        centre = np.mean(simplex[:-1], axis=0)
        reflected = centre + (centre - simplex[-1])
        fr = f(reflected)
        if fr < values[0]:
            expanded = centre + 2 * (centre - simplex[-1])
            fe = f(expanded)
            simplex[-1], values[-1] = (expanded, fe) if fe < fr else (reflected, fr)
        elif fr < values[-2]:
            simplex[-1], values[-1] = reflected, fr
        else:
            inner = centre + 0.5 * ((simplex[-1] if fr >= values[-1] else reflected) - centre)
            fc = f(inner)
            if fc < min(fr, values[-1]):
                simplex[-1], values[-1] = inner, fc
            else:
                for i in range(1, n + 1):
                    simplex[i] = simplex[0] + 0.5 * (simplex[i] - simplex[0])
                    values[i] = f(simplex[i])
    return simplex[int(np.argmin(values))]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("kind", choices=sorted(TARGETS))
    parser.add_argument("starts")
    parser.add_argument("iterations", type=int)
    parser.add_argument("free", nargs="?", default=None, help="default: every coordinate")
    parser.add_argument("--hem", default="build/release/hem")
    parser.add_argument("--step", type=float, default=0.2, help="the first simplex, in the logs")
    parser.add_argument("--margin", type=float, default=1.0, help="aim within this x the tolerances")
    a = parser.parse_args()
    search = Search(a.hem, a.kind, a.margin)
    with open(a.starts) as f:
        starts = json.load(f)
    for start in starts:
        free = json.loads(a.free) if a.free else list(range(len(start)))
        print("START", start, flush=True)
        full = np.log(np.array(start, float))
        nelder_mead(lambda z: search(full, free, z), full[free], a.step, a.iterations)


if __name__ == "__main__":
    main()
