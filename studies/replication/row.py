"""One row of the replication table: a thesis quantity beside ours."""
from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class ReplicationRow:
    """A published quantity and our value of it.

    ``thesis`` and ``ours`` are numbers or short strings; ``agrees`` says whether they agree
    within the tolerance stated in ``note``; ``note`` explains every disagreement.
    """

    case: str
    quantity: str
    unit: str
    thesis: float | str | None
    ours: float | str | None
    agrees: bool
    note: str = ""

    def to_dict(self) -> dict:
        """The row as a dict of its fields."""
        return asdict(self)
