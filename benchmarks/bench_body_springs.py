"""Benchmark: a rigid body hanging on four point spring-dampers (13 states).

Prints the compile time (no disk cache: flatten + symbolic pipeline + code generation) and the
real-time factor (simulated seconds per wall-clock second) of a 10 s run from a displaced, rotated start,
for the implicit (BDF, Radau) and explicit (DOP853) methods.

    ACAUSAL_CACHE_DIR=/tmp/acache_3d /work/venv/bin/python benchmarks/bench_body_springs.py [--backend numba]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from acausal import Component  # noqa: E402
from components.mechanics3d import FixedFrame, PointSpringDamper, RigidBody, World  # noqa: E402

M, I, A, B, C, D, L0, H = 1000.0, (300.0, 500.0, 700.0), 1.2, 0.8, 2.0e5, 2.0e3, 0.5, 1.0
CORNERS = [(1, 1), (1, -1), (-1, 1), (-1, -1)]


def model():
    m = Component(name="bench_body_springs")
    m.add("world", World())
    body = m.add("body", RigidBody(m=M, I=list(I),
                                   markers={f"c{i}": (sx * A, sy * B, 0.0) for i, (sx, sy) in enumerate(CORNERS)},
                                   shape=("box", (2 * A, 2 * B, 0.3), (0.7, 0.2, 0.2))))
    for i, (sx, sy) in enumerate(CORNERS):
        anchor = m.add(f"anchor{i}", FixedFrame(r0=[sx * A, sy * B, H]))
        spring = m.add(f"spring{i}", PointSpringDamper(c=C, d=D, L0=L0))
        m.connect(anchor.frame, spring.a)
        m.connect(spring.b, getattr(body, f"c{i}"))
    return m


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backend", default="python", choices=["python", "numba"])
    ap.add_argument("--t-end", type=float, default=10.0)
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    cm = model().compile(cache=False, backend=args.backend)
    t_compile = time.perf_counter() - t0
    timing = cm.stats["timing"]
    print(f"{cm}")
    print(f"compile (no cache, backend={args.backend}): {t_compile:.2f} s  (flatten {timing['flatten']:.2f}, "
          f"symbolic {timing['symbolic']:.2f}, codegen {timing['codegen']:.2f})")
    z_eq = H - (L0 + M * 9.81 / 4 / C)
    start = {"body.r[2]": z_eq + 0.02, "body.r[0]": 0.01, "body.w[0]": 0.2, "body.w[1]": -0.1, "body.w[2]": 0.05}
    cm.simulate(0.1, start=start)   # warm-up (numba compiles on first call)
    for method in ("BDF", "Radau", "DOP853"):
        t0 = time.perf_counter()
        res = cm.simulate(args.t_end, start=start, method=method, rtol=1e-6, atol=1e-8)
        wall = time.perf_counter() - t0
        print(f"{method:7s} {args.t_end:.0f} s simulated in {wall:.3f} s wall: real-time factor "
              f"{args.t_end / wall:8.1f}x   (final z = {res['body.r[2]'][-1]:.6f} m, settled "
              f"{np.isclose(res['body.r[2]'][-1], z_eq, atol=1e-4)})")


if __name__ == "__main__":
    main()
