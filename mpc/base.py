"""Compatibility re-export: the controller interface lives in :mod:`models.controller`."""
from gyrostab.models.controller import Controller, saturate

__all__ = ["Controller", "saturate"]
