"""Benchmark of the air-spring rigs: the full stiffness sequence and one frequency sweep.

Run:  ACAUSAL_CACHE_DIR=/tmp/acache python benchmarks/bench_rigs.py

Prints compile time (first compile in this process; the disk cache may make it a load), wall time,
simulated time and the real-time factor (simulated seconds per wall second) of:
  * the stiffness sequence: vertical and lateral, AW0 and AW3 (4 tests x 3 cycles at 0.02 Hz = 600 s),
  * the levelling and deflation rigs (60 s + 20 s),
  * one frequency sweep: 16 frequencies 0.1-20 Hz x 3 orifice diameters, 3 cycles each, 2.5 mm.
"""

import time

import numpy as np

from vehicles import rigs


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def main():
    _, tc = timed(lambda: rigs.compiled_rig("stiffness"))
    _, tl = timed(lambda: rigs.compiled_rig("levelling"))
    print(f"compile/load: stiffness rig {tc:.2f} s, levelling rig {tl:.2f} s")
    seq, wall = timed(rigs.stiffness_sequence)
    span = sum(r.sim_span for r in seq)
    print(f"stiffness sequence (4 tests): {wall:.2f} s wall for {span:.0f} s simulated -> "
          f"real-time factor {span / wall:.0f}x")
    for r in seq:
        print(f"   {r.direction:<8} {r.load / 1e3:6.1f} kN  K = {r.stiffness / 1e3:7.2f} kN/m "
              f"({r.error_pct:+.3f} %)  {r.sim_time:.2f} s wall")
    _, wl = timed(lambda: (rigs.levelling_test(60.0), rigs.deflation_test(20.0)))
    print(f"levelling + deflation: {wl:.2f} s wall for 80 s simulated -> real-time factor {80 / wl:.0f}x")
    freqs = np.geomspace(0.1, 20.0, 16)
    sweep, ws = timed(lambda: rigs.frequency_sweep(freqs, amplitude=0.0025))
    span = sum(3.0 / f for f in freqs) * len(sweep)
    print(f"frequency sweep ({len(freqs)} freqs x {len(sweep)} orifices): {ws:.2f} s wall for {span:.0f} s "
          f"simulated -> real-time factor {span / ws:.0f}x")
    total = wall + wl + ws
    print(f"total {total:.2f} s")


if __name__ == "__main__":
    main()
