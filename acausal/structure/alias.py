"""Alias and constant elimination in near-linear time.

Equations ``a = b``, ``a = -b`` and ``a = k`` (k known: parameters, inputs, time) are collected into
groups with a union-find that tracks signs; each group keeps one representative and every other member
becomes ``+-representative`` (or ``+-k``). The substitution is then applied once per equation, so the
cost is linear in the model size (no repeated global substitution).
"""

from __future__ import annotations

import sympy as sp


class _SignedUnionFind:
    """parent[a] = (b, s) means a = s * b."""

    def __init__(self):
        self.parent: dict = {}

    def find(self, a):
        path = []
        sign = 1
        node = a
        while True:
            p, s = self.parent.get(node, (node, 1))
            if p == node:
                break
            path.append((node, s))
            sign *= s
            node = p
        root = node
        # path compression: every node on the path points to the root with its accumulated sign
        acc = sign
        for n, s in path:
            self.parent[n] = (root, acc)
            acc *= s  # sign of the rest of the path below n
        return root, sign

    def union(self, a, b, s):
        """Record a = s * b; return False if it contradicts (or repeats) what is known."""
        ra, sa = self.find(a)
        rb, sb = self.find(b)
        if ra == rb:
            return False
        # a = sa*ra, b = sb*rb, a = s*b  =>  ra = sa*s*sb*rb
        self.parent[ra] = (rb, sa * s * sb)
        return True


def _split(expr, candidates):
    """expr as [(coeff, var)], known part; None if some term is not coeff*var with a number coeff."""
    terms = expr.args if expr.is_Add else (expr,)
    var_terms, known = [], []
    for term in terms:
        coeff, rest = term.as_coeff_Mul()
        if rest in candidates:
            var_terms.append((coeff, rest))
        elif term.free_symbols & candidates:
            return None, None
        else:
            known.append(term)
    return var_terms, sp.Add(*known)


def eliminate_aliases(equations, candidates, priority, is_known_expr):
    """Find alias groups.

    equations: list of (expr, origin); candidates: set of eliminable variable symbols;
    priority(sym) -> sortable key, the smallest becomes a group's representative;
    is_known_expr(expr) -> True when expr holds only parameters, inputs and time.
    Returns (subs, kept, removed): subs maps each eliminated symbol to its expression, kept are the
    remaining equations (not yet substituted), removed the origins of equations used as aliases.
    """
    uf = _SignedUnionFind()
    bound: dict = {}          # root -> (known expr, origin): root = expr
    kept, removed = [], []
    for expr, origin in equations:
        var_terms, known = _split(expr, candidates)
        if var_terms is None or not is_known_expr(known):
            kept.append((expr, origin))
            continue
        if len(var_terms) == 2 and known == 0:
            (c1, a), (c2, b) = var_terms
            if a != b and abs(c1) == abs(c2):
                s = -1 if c1 == c2 else 1          # c1 a + c2 b = 0  =>  a = -(c2/c1) b
                ra, sa = uf.find(a)
                rb, sb = uf.find(b)
                if ra != rb and not (ra in bound and rb in bound):
                    uf.union(a, b, s)
                    rnew, _ = uf.find(a)
                    for old in (ra, rb):
                        if old in bound and old != rnew:
                            val, org = bound.pop(old)
                            _, s_old = uf.find(old)   # old = s_old * rnew
                            bound[rnew] = (s_old * val, org)
                    removed.append(origin)
                    continue
        elif len(var_terms) == 1:
            c, a = var_terms[0]
            ra, sa = uf.find(a)
            if ra not in bound:
                bound[ra] = (sa * (-known / c), origin)   # a = -known/c and a = sa*ra
                removed.append(origin)
                continue
        kept.append((expr, origin))

    groups: dict = {}
    for sym in list(uf.parent):
        root, sign = uf.find(sym)
        groups.setdefault(root, []).append((sym, sign))
    for root in bound:
        groups.setdefault(root, [(root, 1)])
    subs = {}
    for root, members in groups.items():
        if all(m != root for m, _ in members):
            members.append((root, 1))
        if root in bound:
            val = bound[root][0]
            for m, s in members:
                subs[m] = s * val
            continue
        rep, srep = min(members, key=lambda ms: priority(ms[0]))
        for m, s in members:
            if m != rep:
                subs[m] = s * srep * rep      # m = s*root, rep = srep*root
    return subs, kept, removed
