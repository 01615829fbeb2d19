"""Assemblies built from the components: air-spring test rigs, the metro car, studies and the CLI."""
