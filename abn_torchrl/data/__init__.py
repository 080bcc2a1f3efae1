"""Replay components that torchrl's installed build cannot provide here."""

from abn_torchrl.data.samplers import ProportionalSampler

__all__ = ["ProportionalSampler"]
