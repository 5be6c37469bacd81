"""Figures from output directories (matplotlib, PNG): `python -m parsph.post WHAT DIR`."""
