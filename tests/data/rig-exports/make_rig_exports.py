#!/usr/bin/env python3
"""Writes the rig-export fixtures of this folder (tests/data/README.md): files in the styles of
an MTS TestSuite CSV export (one dwell a file), an Instron WaveMatrix CSV export (a whole test),
an LMS Test.Lab FRF export (semicolons, decimal commas) and a headerless analyser text file
(tabs, a loss factor), each modelled on public descriptions of those exports, not copied from
one. The signals are exact sines of a stated K* = |K| e^(j phi), printed to fixed decimals, so
that a test knows what each dwell must reduce to. Run from this folder: python3 make_rig_exports.py
"""

import cmath
import math


def sine_dwell(amplitude_mm, frequency_hz, modulus_n_per_mm, loss_angle_deg, periods=32, per_period=32,
               t0=0.0):
    """(t s, x mm, F N) of a dwell: x = A sin(wt), F = |K| A sin(wt + phi)."""
    w = 2 * math.pi * frequency_hz
    phi = math.radians(loss_angle_deg)
    dt = 1.0 / (frequency_hz * per_period)
    rows = []
    for i in range(periods * per_period):
        t = i * dt
        rows.append((t0 + t, amplitude_mm * math.sin(w * t),
                     modulus_n_per_mm * amplitude_mm * math.sin(w * t + phi)))
    return rows


def mts_dwell(path, run, amplitude_mm, frequency_hz, modulus, loss):
    lines = [
        '"Test Name","HEM dynamic stiffness"',
        f'"Test Run Name","{run}"',
        '"Specimen Name","HEM-A12"',
        '"Station Name","Elastomer station 1"',
        '"Operator","K. Weber"',
        f'"Amplitude (mm)","{amplitude_mm:g}"',
        f'"Frequency (Hz)","{frequency_hz:g}"',
        '',
        '"Time","Axial Displacement","Axial Force"',
        '"sec","mm","kN"',
    ]
    for t, x, f in sine_dwell(amplitude_mm, frequency_hz, modulus, loss):
        lines.append(f'"{t:.7f}","{x:.6f}","{f / 1000:.6f}"')
    with open(path, 'w', newline='\r\n') as out:  # written on Windows
        out.write('\n'.join(lines) + '\n')


def wavematrix_test(path, steps):
    lines = [
        '"Test name","HEM-A12 sine dwells"',
        '"Specimen label","HEM-A12"',
        '"Method","HEM dwell sweep"',
        '"Operator","A. Schulz"',
        '"Start time","03/11/2026 09:14:55"',
        '',
        '"Total Time (s)","Total Cycles","Step","Position (mm)","Load (N)","Amplitude (mm)",'
        '"Frequency (Hz)"',
    ]
    t0 = 0.0
    cycles = 0
    for step, (amplitude_mm, frequency_hz, modulus, loss) in enumerate(steps, start=1):
        rows = sine_dwell(amplitude_mm, frequency_hz, modulus, loss, t0=t0)
        for i, (t, x, f) in enumerate(rows):
            lines.append(f'{t:.7f},{cycles + i // 32},{step},{x:.6f},{f:.4f},{amplitude_mm:g},'
                         f'{frequency_hz:g}')
        t0 = rows[-1][0] + 1.0
        cycles += len(rows) // 32
    with open(path, 'w', newline='\n') as out:
        out.write('\n'.join(lines) + '\n')


def mount_stiffness(frequency_hz, kh_n_per_mm):
    """A smooth K* in N/mm with its loss peak near 18 Hz (a standard linear solid):
    kr (1 + 0.05 j) + Kh s / (1 + s), s = j f / 18 Hz."""
    s = 1j * frequency_hz / 18.0
    return 220 * (1 + 0.05j) + kh_n_per_mm * s / (1 + s)


def comma(value, decimals):
    return f'{value:.{decimals}f}'.replace('.', ',')


def lms_frf(path):
    lines = [
        'Original project;HEM-2026-11',
        'Original section;Section 1',
        'Original run;Run 3',
        'Specimen;HEM-A12',
        'Preload [N];-500',
        'Temperature [\u00b0C];23,5',
        '',
        'Frequency [Hz];Amplitude [mm];Dynamic stiffness [N/mm];Loss angle [deg]',
    ]
    for amplitude_mm, kh in ((0.1, 800.0), (1.0, 600.0)):
        for frequency_hz in range(5, 55, 5):
            k = mount_stiffness(frequency_hz, kh)
            lines.append(f'{frequency_hz};{comma(amplitude_mm, 1)};{comma(abs(k), 3)};'
                         f'{comma(math.degrees(cmath.phase(k)), 2)}')
    with open(path, 'w', newline='\r\n') as out:
        out.write('\ufeff' + '\n'.join(lines) + '\n')  # a byte-order mark, as Windows tools write


def analyser_loss_factor(path):
    lines = []
    for frequency_hz in (10, 20, 30):
        k = mount_stiffness(frequency_hz, 800.0)
        tan_delta = k.imag / k.real
        lines.append(f'{frequency_hz}\t100\t{abs(k) / 1000:.6f}\t{tan_delta:.5f}')
    with open(path, 'w', newline='\n') as out:
        out.write('\n'.join(lines) + '\n')


mts_dwell('mts-testsuite-dwell-1.csv', 'Run 3 / dwell 1', 0.1, 20, 1200.0, 10.0)
mts_dwell('mts-testsuite-dwell-2.csv', 'Run 3 / dwell 2', 0.1, 25, 1350.0, 14.0)
wavematrix_test('instron-wavematrix-test.csv',
                [(0.1, 20, 1200.0, 10.0), (0.1, 30, 1500.0, 18.0), (0.5, 20, 1100.0, 8.0)])
lms_frf('lms-testlab-frf.csv')
analyser_loss_factor('analyser-loss-factor.txt')
