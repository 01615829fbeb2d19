"""Shared regularised functions: smooth replacements for kinks that would make solvers stiff or chatter.

Use these in components instead of Abs/sign/sqrt(|x|), which the compiler turns into events.
Each takes a small scale ``eps`` in the units of its argument: below it the function is smooth.
"""

from __future__ import annotations

import sympy as sp


def smooth_abs(x, eps):
    """|x| rounded within |x| < eps: sqrt(x^2 + eps^2) - eps (exact 0 at 0, slope sign(x) beyond)."""
    return sp.sqrt(x**2 + eps**2) - eps


def smooth_sign(x, eps):
    """sign(x) as a smooth step of width eps: x / sqrt(x^2 + eps^2)."""
    return x / sp.sqrt(x**2 + eps**2)


def smooth_root(x, eps):
    """sign(x)*sqrt(|x|) with a finite slope at 0: x / (x^2 + eps^2)^(1/4).

    For |x| >> eps it equals sign(x) sqrt(|x|) to relative error eps^2/(4 x^2); at 0 its slope is
    1/sqrt(eps) (a laminar branch), so orifice flow is smooth through zero pressure difference.
    """
    return x / (x**2 + eps**2) ** sp.Rational(1, 4)


def smooth_step(x, width):
    """0 for x <= 0, 1 for x >= width, a C1 cubic in between (valve openings, dead bands)."""
    s = x / width
    return sp.Piecewise((0, x <= 0), (1, x >= width), (3 * s**2 - 2 * s**3, True))


def smooth_max(a, b, eps):
    """max(a, b) rounded over |a - b| < eps."""
    return (a + b + sp.sqrt((a - b) ** 2 + eps**2)) / 2


def smooth_min(a, b, eps):
    """min(a, b) rounded over |a - b| < eps."""
    return (a + b - sp.sqrt((a - b) ** 2 + eps**2)) / 2


def tanh_step(x, eps):
    """Smooth sign through tanh(x/eps), e.g. for regularised Coulomb friction."""
    return sp.tanh(x / eps)
