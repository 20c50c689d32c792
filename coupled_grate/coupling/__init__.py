"""Bed-freeboard coupling: the exchange contract (exchange.py), its conservative remap (remap.py,
flows.py), how it travels (transport.py), the loop (loop.py: CoupledModel) and the air ratio by
the element balance (stoichiometry.py)."""
