#!/usr/bin/env python3
"""Writes the seed corpus of controller_step_fuzz: a few sequences of the eleven EcuSignals floats
(boost request, air-flow request, achievable air-flow request, boost, turbo speed, air flow, fuel
flow, ambient pressure and temperature, raw position, engine speed), each after the byte that
picks the start state.
Run from this directory: python3 make_seeds.py"""
import math
import struct

healthy = [180e3, 0.08, 0.08, 170e3, 12000.0, 0.08, 0.08 / 14.7, 100e3, 298.0, 0.5, 314.0]
seeds = {
    "searching_healthy": (0, [healthy] * 20),
    "running_healthy": (1, [healthy] * 20),
    "fallback_healthy": (2, [healthy] * 20),
    "running_dropout": (1, [healthy[:4] + [0.0] + healthy[5:]] * 30),
    "running_nan_boost": (1, [healthy[:3] + [math.nan] + healthy[4:]] * 30),
    "running_extremes": (1, [[3.4e38, -3.4e38, math.nan, math.inf, -math.inf, 1e-45, 0.0, -0.0, math.nan, 5.0, 1e30]] * 10),
    "fallback_overboost": (2, [[260e3, 0.08, 0.08, 260e3, 15000.0, 0.08, 0.0054, 100e3, 298.0, 0.5, 314.0]] * 250),
}
for name, (start, steps) in seeds.items():
    with open(f"corpus/controller_step/{name}", "wb") as f:
        f.write(bytes([start]))
        for s in steps:
            f.write(struct.pack("<11f", *s))
