"""Shipped tuned settings (JSON, package data): one file per tuned case, each entry a tuning
result keyed as the cache keys it (made by ``python -m gyrostab.studies.tuning_ship``;
docs/controllers.md#tuning)."""
