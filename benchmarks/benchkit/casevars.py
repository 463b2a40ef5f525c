"""Moved: the cases' variables are read by studies.casevars (studies/studies/casevars.py)."""

raise ImportError("benchmarks/benchkit/casevars.py moved: import studies.casevars")
