"""Execution in simulation (extra ``ipack[sim]``: pybullet, ompl): a Franka Panda picks the
items from the table with friction grasps and places them as planned."""

from ipack.execute.task import EpisodeResult, ItemResult, run_episode, sim_scene

__all__ = ["EpisodeResult", "ItemResult", "run_episode", "sim_scene"]
