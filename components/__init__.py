"""Reusable physical components built on acausal, one module per domain."""
