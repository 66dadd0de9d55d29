"""Execution in simulation (extra ``ipack[sim]``: pybullet, ompl): a Franka Panda picks the
items from the table with friction grasps and places them as planned."""

from ipack.execute.items import sim_scene
from ipack.execute.results import EpisodeResult, ItemResult
from ipack.execute.task import Episode, EpisodeOptions, make_episode, run_episode

__all__ = [
    "Episode",
    "EpisodeOptions",
    "EpisodeResult",
    "ItemResult",
    "make_episode",
    "run_episode",
    "sim_scene",
]
