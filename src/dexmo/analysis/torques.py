"""The joint torques that hold the robot still: :mod:`dexmo.ubot.statics` (an accessor of the
robot layer, so that the tour can read them at each phase's end), re-exported here."""

from dexmo.ubot.statics import applied_torques, static_torques

__all__ = ["applied_torques", "static_torques"]
