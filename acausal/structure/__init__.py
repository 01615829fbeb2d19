"""Graph algorithms on the equation/variable incidence structure (networkx and union-find)."""
