"""Tearing of algebraic loops: choose few iteration variables so the rest follow explicitly.

Greedy (in the spirit of Cellier's heuristic): repeatedly solve any equation that has exactly one
unknown left in which that unknown appears linearly; when stuck, tear the unknown that appears in the
most unsolved equations.
"""

from __future__ import annotations


def tear(eqs, vars_, incidence, solvable):
    """eqs, vars_: indices of one block; incidence[e]: set of vars; solvable(e, v) -> bool.

    Returns (assignments [(eq, var)] in causal order, tear_vars, residual_eqs).
    """
    unknown = set(vars_)
    unsolved = list(eqs)
    assignments, tears = [], []
    while unknown:
        progress = True
        while progress:
            progress = False
            for e in list(unsolved):
                left = incidence[e] & unknown
                if len(left) == 1:
                    (v,) = left
                    if solvable(e, v):
                        assignments.append((e, v))
                        unknown.discard(v)
                        unsolved.remove(e)
                        progress = True
        if not unknown:
            break
        counts = {v: sum(1 for e in unsolved if v in incidence[e]) for v in unknown}
        v = max(sorted(unknown), key=lambda u: counts[u])
        tears.append(v)
        unknown.discard(v)
    return assignments, tears, unsolved
