"""Replication of the thesis (Zhang 2014): each module gives rows of thesis value against ours.

``SECTIONS`` lists the modules (each with ``rows() -> list[ReplicationRow]``) in report order.
"""

SECTIONS = ("chapter4", "sizing", "chapter5", "wave_moment")
