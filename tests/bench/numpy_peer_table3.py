#!/usr/bin/python3
"""The peer of `hem simulate --method time-domain` on the paper's Table 3: a vectorised NumPy RK4.

The paper's model, Eqs. (16)-(17) of Fan & Lu (2007) as docs/model.md and
core/src/model/time_domain.cpp write them for a mount without effects (sample 1):

    rho li y2'' = (p2 - p1) - rho li C y2' - rho li (Df xi_d / (2 li)) |y2'| y2'
    p1 = Ku (Ai y2 - Ap y1),  p2 = -Kl Ai y2,  C = 32 mu / (rho di^2)
    f1 = mr y1'' + kr y1 + br y1' - Ap p1,      y1 = Y1 sin(w t)

integrated as hem does by default: classic RK4 on a grid of N steps a period, N the least
multiple of 32 that is at least 256, 128 steps per period of the fluid's free oscillation and
the decay limit of time_domain.cpp; the periodic state found by Newton shooting on the period
map (finite-difference Jacobian, one period per state variable), then one settling period and
32 recorded periods of 32 samples, whose fundamental gives K* = F1 / Y1. Every dwell of a case
with the same N is one NumPy array: the work is vectorised across dwells, and across the
columns of the Jacobian while shooting.

usage: numpy_peer_table3.py --params P.json [--check CASE1.csv CASE2.csv] [--tolerance 1e-6]
                            [--repeat N]

Prints the wall time of both cases (the whole computation, not the interpreter's start-up)
and, with --check, the largest |K*peer - K*hem| / |K*hem| over the hem-frf files given (from
`hem simulate --method time-domain`), failing (exit 1) above the tolerance: the comparison of
times is fair only when both compute the same numbers.
"""

import argparse
import json
import math
import sys
import time

import numpy as np

CASES = {
    "case1": ([0.4, 0.6, 0.8, 1.0], [float(f) for f in range(2, 51, 2)]),
    "case2": ([0.05, 0.10], [float(f) for f in range(20, 201, 5)]),
}
SAMPLES_PER_PERIOD = 32
RECORDED_PERIODS = 32


def steps_per_period(p, f_hz, velocity):
    """time_domain.cpp's wanted_steps_per_period for a mount without effects."""
    bulk = p["Ku_n_per_m5"] + p["Kl_n_per_m5"]
    natural_hz = math.sqrt(p["Ai_m2"] * bulk / (p["rho_kg_per_m3"] * p["li_m"])) / (2 * math.pi)
    laminar = 32 * p["mu_pa_s"] / (p["rho_kg_per_m3"] * p["di_m"] ** 2)
    decay = laminar + 2 * p["Df"] * p["xi_d"] / (2 * p["li_m"]) * abs(velocity)
    wanted = math.ceil(max(256.0, 128 * natural_hz / f_hz, decay / (2.0 * f_hz)))
    return (wanted + SAMPLES_PER_PERIOD - 1) // SAMPLES_PER_PERIOD * SAMPLES_PER_PERIOD


class Dwells:
    """Dwells sharing one grid of n steps a period; arrays over dwells (and Jacobian columns)."""

    def __init__(self, p, amplitudes_m, freqs_hz, n):
        self.p = p
        self.n = n
        self.a = np.asarray(amplitudes_m)
        self.w = 2 * np.pi * np.asarray(freqs_hz)
        self.h = 2 * np.pi / self.w / n
        phase = np.pi * np.arange(2 * n + 1) / n  # the half-step grid of one period
        self.sin, self.cos = np.sin(phase), np.cos(phase)
        self.rho_li = p["rho_kg_per_m3"] * p["li_m"]
        self.laminar = 32 * p["mu_pa_s"] / (p["rho_kg_per_m3"] * p["di_m"] ** 2)
        self.local = p["Df"] * p["xi_d"] / (2 * p["li_m"])
        # (p2 - p1) / (rho li) = -spring y2 + drive, the drive tabulated on the half-step grid
        # (as hem's tables of sin): the least work a step, for a fair peer.
        self.spring = (p["Ku_n_per_m5"] + p["Kl_n_per_m5"]) * p["Ai_m2"] / self.rho_li
        self.drive_per_m = p["Ku_n_per_m5"] * p["Ap_m2"] / self.rho_li
        self.tables = {}

    def drive(self, a):
        key = a.tobytes()
        if key not in self.tables:
            self.tables[key] = self.drive_per_m * self.sin[:, None] * a[None, :]
        return self.tables[key]

    def acceleration(self, y2, v, drive_j):
        return drive_j - self.spring * y2 - (self.laminar + self.local * np.abs(v)) * v

    def period(self, y2, v, a, h, record=None):
        """One period of RK4 from (y2, v); with `record`, the state at every sample."""
        every = self.n // SAMPLES_PER_PERIOD
        drive = self.drive(a)
        half, sixth = 0.5 * h, h / 6
        for k in range(self.n):
            if record is not None and k % every == 0:
                record.append(y2.copy())
            j = 2 * k
            k1y, k1v = v, self.acceleration(y2, v, drive[j])
            k2y = v + half * k1v
            k2v = self.acceleration(y2 + half * k1y, k2y, drive[j + 1])
            k3y = v + half * k2v
            k3v = self.acceleration(y2 + half * k2y, k3y, drive[j + 1])
            k4y = v + h * k3v
            k4v = self.acceleration(y2 + h * k3y, k4y, drive[j + 2])
            y2 = y2 + sixth * (k1y + 2 * k2y + 2 * k3y + k4y)
            v = v + sixth * (k1v + 2 * k2v + 2 * k3v + k4v)
        return y2, v

    def start(self):
        """The linear steady state (laminar loss only): where shooting starts."""
        p = self.p
        w = self.w
        bulk = (p["Ku_n_per_m5"] + p["Kl_n_per_m5"]) * p["Ai_m2"]
        y2 = p["Ku_n_per_m5"] * p["Ap_m2"] * self.a / (
            -self.rho_li * w**2 + 1j * w * self.rho_li * self.laminar + bulk)
        return y2.imag, w * y2.real, np.abs(y2)

    def periodic_state(self):
        y2, v, scale_y = self.start()
        scale_v = self.w * scale_y
        a2, h2 = np.concatenate([self.a] * 3), np.concatenate([self.h] * 3)
        for _ in range(30):
            # Residual and the two Jacobian columns in one vectorised period.
            dy, dv = 1e-7 * scale_y, 1e-7 * scale_v
            ys = np.concatenate([y2, y2 + dy, y2])
            vs = np.concatenate([v, v, v + dv])
            py, pv = self.period(ys, vs, a2, h2)
            m = len(y2)
            ry, rv = py[:m] - y2, pv[:m] - v
            j11 = (py[m:2 * m] - py[:m]) / dy - 1
            j21 = (pv[m:2 * m] - pv[:m]) / dy
            j12 = (py[2 * m:] - py[:m]) / dv
            j22 = (pv[2 * m:] - pv[:m]) / dv - 1
            det = j11 * j22 - j12 * j21
            step_y = (j22 * ry - j12 * rv) / det
            step_v = (j11 * rv - j21 * ry) / det
            y2, v = y2 - step_y, v - step_v
            if np.all(np.abs(step_y) < 1e-10 * scale_y) and np.all(np.abs(step_v) < 1e-10 * scale_v):
                break
        return y2, v

    def stiffness(self):
        p = self.p
        y2, v = self.periodic_state()
        y2, v = self.period(y2, v, self.a, self.h)  # settling
        record = []
        for _ in range(RECORDED_PERIODS):
            y2, v = self.period(y2, v, self.a, self.h, record)
        y2s = np.array(record)  # samples x dwells
        phase = np.pi * np.arange(len(record)) * 2 / SAMPLES_PER_PERIOD
        y1 = self.a * np.sin(phase)[:, None]
        rate = self.a * self.w * np.cos(phase)[:, None]
        p1 = p["Ku_n_per_m5"] * (p["Ai_m2"] * y2s - p["Ap_m2"] * y1)
        force = -p["mr_kg"] * self.w**2 * y1 + p["kr_n_per_m"] * y1 + p["br_ns_per_m"] * rate \
            - p["Ap_m2"] * p1
        basis = np.exp(-1j * phase)[:, None]
        return (force * basis).sum(axis=0) / (y1 * basis).sum(axis=0)


def simulate_case(p, amplitudes_mm, freqs_hz):
    """K* (N/m) by (amplitude mm, frequency Hz) of one Table 3 case."""
    dwells = [(a, f) for a in amplitudes_mm for f in freqs_hz]
    groups = {}
    for a, f in dwells:
        bulk = (p["Ku_n_per_m5"] + p["Kl_n_per_m5"]) * p["Ai_m2"]
        rho_li = p["rho_kg_per_m3"] * p["li_m"]
        w = 2 * math.pi * f
        laminar = 32 * p["mu_pa_s"] / (p["rho_kg_per_m3"] * p["di_m"] ** 2)
        hf = p["Ku_n_per_m5"] * p["Ap_m2"] / complex(-rho_li * w * w + bulk, w * rho_li * laminar)
        n = steps_per_period(p, f, w * abs(hf) * a * 1e-3)
        groups.setdefault(n, []).append((a, f))
    out = {}
    for n, members in groups.items():
        k = Dwells(p, [a * 1e-3 for a, _ in members], [f for _, f in members], n).stiffness()
        for (a, f), value in zip(members, k):
            out[(a, f)] = value
    return out


def read_frf(path):
    """(amplitude mm, frequency Hz) -> K* (N/m) of a hem-frf v1 file."""
    out = {}
    with open(path, encoding="utf-8") as lines:
        header = None
        for line in lines:
            if line.startswith("#") or not line.strip():
                continue
            cells = line.strip().split(",")
            if header is None:
                header = cells
                continue
            row = dict(zip(header, cells))
            key = (round(float(row["amplitude_mm"]), 6), round(float(row["frequency_hz"]), 6))
            out[key] = complex(float(row["k_n_per_mm"]), float(row["k2_n_per_mm"])) * 1e3
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--params", required=True, help="hem-params JSON (hem presets sample1)")
    parser.add_argument("--check", nargs="*", default=[], help="hem-frf files of hem's run")
    parser.add_argument("--tolerance", type=float, default=1e-6)
    parser.add_argument("--repeat", type=int, default=1, help="runs; the fastest is printed")
    args = parser.parse_args()
    with open(args.params, encoding="utf-8") as f:
        params = json.load(f)
    if params.get("effects"):
        sys.exit("numpy_peer_table3.py: the peer models the paper's equations only (no effects)")
    p = {key: float(params.get(key, 0.0)) for key in (
        "kr_n_per_m", "br_ns_per_m", "mr_kg", "Ap_m2", "Ku_n_per_m5", "Kl_n_per_m5", "Ai_m2",
        "li_m", "di_m", "rho_kg_per_m3", "mu_pa_s", "Df", "xi_d")}
    if "xi_d" not in params:
        p["xi_d"] = 1.5
    if "Df" not in params:
        p["Df"] = 1.0

    seconds = cpu = math.inf
    for _ in range(max(1, args.repeat)):
        started, cpu_started = time.perf_counter(), time.process_time()
        results = {}
        for amplitudes, freqs in CASES.values():
            for (a, f), k in simulate_case(p, amplitudes, freqs).items():
                results[(round(a, 6), round(f, 6))] = k
        wall = time.perf_counter() - started
        if wall < seconds:
            seconds, cpu = wall, time.process_time() - cpu_started
    print(f"numpy peer: Table 3 (Cases 1 and 2, {len(results)} dwells) in {seconds:.3f} s, "
          f"{cpu:.3f} s CPU (best of {max(1, args.repeat)}, NumPy {np.__version__})")

    if args.check:
        hem = {}
        for path in args.check:
            hem.update(read_frf(path))
        worst, at = 0.0, None
        for key, k in results.items():
            if key not in hem:
                sys.exit(f"numpy_peer_table3.py: hem's files have no dwell at {key[0]} mm, {key[1]} Hz")
            error = abs(k - hem[key]) / abs(hem[key])
            if error > worst:
                worst, at = error, key
        print(f"numpy peer: largest |K*peer - K*hem| / |K*hem| = {worst:.2e} at {at[0]} mm, "
              f"{at[1]} Hz over {len(results)} dwells (tolerance {args.tolerance:g})")
        if not worst <= args.tolerance:
            sys.exit(1)
    print(f"peer_seconds={seconds:.6f}")


if __name__ == "__main__":
    main()
