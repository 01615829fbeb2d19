"""Maximum matching, structural diagnosis (Dulmage-Mendelsohn) and BLT ordering.

Equations and unknowns are integers 0..n-1 on each side; ``incidence[e]`` is the set of unknowns that
equation e contains.
"""

from __future__ import annotations

import networkx as nx


def maximum_matching(incidence, n_vars):
    """Return var_of_eq (list, -1 where unmatched) and eq_of_var (list)."""
    g = nx.Graph()
    n_eq = len(incidence)
    g.add_nodes_from(("e", i) for i in range(n_eq))
    g.add_nodes_from(("v", j) for j in range(n_vars))
    for i, vs in enumerate(incidence):
        g.add_edges_from((("e", i), ("v", j)) for j in vs)
    m = nx.bipartite.hopcroft_karp_matching(g, top_nodes=[("e", i) for i in range(n_eq)])
    var_of_eq = [-1] * n_eq
    eq_of_var = [-1] * n_vars
    for (kind, i), (_, j) in m.items():
        if kind == "e":
            var_of_eq[i] = j
            eq_of_var[j] = i
    return var_of_eq, eq_of_var


def dulmage_mendelsohn(incidence, n_vars, var_of_eq, eq_of_var):
    """Over-determined part (equations, variables) and under-determined part (equations, variables).

    Over-determined: everything reachable by alternating paths from an unmatched equation;
    under-determined: everything reachable from an unmatched variable.
    """
    vars_of = incidence
    eqs_of = [[] for _ in range(n_vars)]
    for i, vs in enumerate(incidence):
        for j in vs:
            eqs_of[j].append(i)
    over_e, over_v = set(), set()
    stack = [i for i, j in enumerate(var_of_eq) if j < 0]
    over_e.update(stack)
    while stack:
        i = stack.pop()
        for j in vars_of[i]:
            if j not in over_v:
                over_v.add(j)
                k = eq_of_var[j]
                if k >= 0 and k not in over_e:
                    over_e.add(k)
                    stack.append(k)
    under_e, under_v = set(), set()
    stack = [j for j, i in enumerate(eq_of_var) if i < 0]
    under_v.update(stack)
    while stack:
        j = stack.pop()
        for i in eqs_of[j]:
            if i not in under_e:
                under_e.add(i)
                k = var_of_eq[i]
                if k >= 0 and k not in under_v:
                    under_v.add(k)
                    stack.append(k)
    return (sorted(over_e), sorted(over_v)), (sorted(under_e), sorted(under_v))


def blt(incidence, var_of_eq):
    """Blocks (lists of equations) in an order where each block needs only earlier blocks' unknowns."""
    n = len(incidence)
    eq_of_var = {j: i for i, j in enumerate(var_of_eq)}
    g = nx.DiGraph()
    g.add_nodes_from(range(n))
    for i, vs in enumerate(incidence):
        for j in vs:
            k = eq_of_var[j]
            if k != i:
                g.add_edge(k, i)     # equation k computes j, which equation i needs
    cond = nx.condensation(g)
    order = nx.topological_sort(cond)
    return [sorted(cond.nodes[c]["members"]) for c in order]
