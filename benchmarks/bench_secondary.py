"""Benchmark of the secondary-suspension rig (vehicles/secondary.py) and of recording it.

Run:  ACAUSAL_CACHE_DIR=/tmp/acache python benchmarks/bench_secondary.py [--fresh] [--jit-all]

The run: 10 s of the four-air-spring rig with pneumatics (bellows, orifice, reservoir per spring), four
levelling valves with lag, two differential valves, emergency springs and balloon friction: the car
starts 10 % under-filled and levels, and bogie 1 rolls by 2 deg from 4 s (the levelling valves pump
diagonally until a differential valve opens). Prints, all measured in this one process:

  * compile (or disk-cache load with the default cache; ``--fresh`` uses an empty cache folder), and
    the first short run (for numba the JIT compile of the generated module, or loading numba's cache),
  * wall time and real-time factor (simulated s / wall s) per backend and solver,
  * the cost of writing the recording (.viser + self-contained .html at 30 frames per simulated
    second) as wall seconds per simulated second and as a ratio to the simulation's wall time.
"""

import math
import os
import sys
import tempfile
import time


def main():
    if "--fresh" in sys.argv:
        os.environ["ACAUSAL_CACHE_DIR"] = tempfile.mkdtemp(prefix="acausal_bench_")
    from vehicles import secondary

    t_end = 10.0
    run = dict(t_end=t_end, fill=0.9, roll=math.radians(2.0), t_roll=4.0, T_roll=2.0)
    rows = []
    variants = [("python", "BDF", "auto"), ("numba", "BDF", "auto"), ("numba", "CVODE", "auto")]
    if "--jit-all" in sys.argv:     # numba compiles the large Jacobian too: about a minute the first time
        variants.append(("numba", "CVODE", "all"))
    for backend, method, jit in variants:
        t0 = time.perf_counter()
        try:
            cm = secondary.compiled_secondary_rig(backend, jit)
        except ImportError as exc:          # numba or scikit-sundae absent: say so and go on
            print(f"{backend}: skipped ({exc})")
            continue
        t_compile = time.perf_counter() - t0
        t0 = time.perf_counter()
        secondary.run_secondary(backend=backend, method=method, jit=jit, **dict(run, t_end=0.5))   # JIT
        t_warm = time.perf_counter() - t0
        t0 = time.perf_counter()
        try:
            res = secondary.run_secondary(backend=backend, method=method, jit=jit, **run)
        except ImportError as exc:
            print(f"{backend} + {method}: skipped ({exc})")
            continue
        wall = time.perf_counter() - t0
        rows.append((backend, method, t_compile, wall, res))
        label = f"{backend}{'(jit all)' if jit == 'all' else ''}"
        print(f"{label:>15} + {method:<5}: compile/load {t_compile:5.2f} s, first 0.5 s run {t_warm:6.2f} s "
              f"(numba: JIT, or its disk cache), {t_end:g} s simulated in "
              f"{wall:5.2f} s -> real-time factor {t_end / wall:5.1f}x  ({cm.n_states} states, "
              f"{len(res.events)} events)")
    if not rows:
        return 1
    backend, method, _, wall, res = rows[0]
    print(f"result of {backend} + {method}:")
    print(secondary.summary(res))
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        secondary.write_recordings(res, secondary.compiled_secondary_rig(backend),
                                   viser_path=os.path.join(d, "rig.viser"), html_path=os.path.join(d, "rig.html"))
        t_rec = time.perf_counter() - t0
        sizes = [os.path.getsize(os.path.join(d, f)) for f in ("rig.viser", "rig.html")]
    print(f"recording ({int(t_end * 30) + 1} frames): {t_rec:.2f} s wall = {t_rec / t_end:.3f} s per simulated s "
          f"= {t_rec / wall:.2f}x the {backend} + {method} simulation; .viser {sizes[0] / 1e3:.0f} kB, "
          f".html {sizes[1] / 1e6:.2f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
