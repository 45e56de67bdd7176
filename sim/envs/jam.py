"""ToolHandling/FruitJam-v2: scoop jam from the jar and spread it on the toast (section 4.4)."""

from __future__ import annotations

from typing import Any

import numpy as np

from sim.envs.actions import ActionType
from sim.envs.assessment import Assessment
from sim.envs.base import ToolHandlingEnv
from sim.envs.docs import documented
from sim.task import scoring


@documented(objects="(2, 4)", names="the jar and the toast",
            min_coverage=f"{scoring.JAM_MIN_COVERAGE:.0%}")
class FruitJamEnv(ToolHandlingEnv):
    """The RV-2A holds a knife, dips it into the jam jar and spreads the jam on the toast.

    ## Description
    Section 4.4 of the dissertation: the knife's resting place, the jar and the toast (its
    yaw within 20 degrees) are sampled as the jam demonstrator does
    (``sim.demonstrators.sample_jam_environment``). The jam is not simulated as a fluid: the
    blade is loaded once it dips into the jar's jam volume, and a loaded blade covers the
    cells of the toast's top that its underside sweeps within the jam layer
    (``sim.task.scoring.JamMonitor``).

    ## Action Space
    {action_space}

    ## Observation Space
    A ``Dict`` of float64 arrays (float32 with ``observation_dtype="float32"``):

    | Key | Shape | Description |
    |-----|-------|-------------|
    {observation_rows}
    | `progress` | (2,) | blade dipped into the jam (0 or 1), share of the toast's top covered |

    {image_observation}

    ## Rewards
    The reward of a step is the change of a potential computed from the physical scoring,
    plus ``success_reward`` on the step that succeeds. Its terms are ``info["reward_terms"]``:

    - ``dipped``: 0.5 on the step the blade first dips into the jam;
    - ``spread``: change of 0.5 times min(coverage / ``JAM_MIN_COVERAGE``, 1);
    - ``success``: ``success_reward`` when the task succeeds, else 0.

    ## Success
    The blade dipped into the jam and then covered at least ``JAM_MIN_COVERAGE``
    ({min_coverage}) of the toast's top (``sim.task.scoring``).

    ## Starting State
    ``reset(seed=...)`` samples a new table from the environment's generator; the robot holds
    the knife at its resting pose (blade tip on the table, by inverse kinematics nearest the
    ``home`` keyframe). Tables where the arm cannot reach the resting tool, or would stand
    inside a prop, are redrawn (``sim.envs.start``). The same seed gives the same episode.
    ``reset(options={{"environment": table}})`` starts on a given ``sim.demonstrators`` table.

    ## Episode End
    {episode_end}

    ## Arguments
    | Parameter | Type | Default | Description |
    |-----------|------|---------|-------------|
    {common_arguments}
    """

    task = "jam"
    progress_names = ("dipped", "coverage")

    def __init__(self, action_type: ActionType = "joint_position", joint_speed_limit: bool = True,
                 success_reward: float = 1.0, render_mode: str | None = None, width: int = 640,
                 height: int = 480, camera: str = "overview", frame_skip: int = 1,
                 observation_dtype: str = "float64",
                 image_size: tuple[int, int] | None = None) -> None:
        super().__init__(action_type=action_type, joint_speed_limit=joint_speed_limit,
                         success_reward=success_reward, render_mode=render_mode, width=width,
                         height=height, camera=camera, frame_skip=frame_skip,
                         observation_dtype=observation_dtype, image_size=image_size)

    def _assess(self, outcome: scoring.TaskOutcome) -> Assessment:
        scores: dict[str, Any] = dict(outcome.scores)
        dipped = 1.0 if scores["dipped"] else 0.0
        coverage = float(scores["coverage"])
        potential = {"dipped": 0.5 * dipped,
                     "spread": 0.5 * min(coverage / scoring.JAM_MIN_COVERAGE, 1.0)}
        progress = np.clip([dipped, coverage], 0.0, 1.0)
        return Assessment(progress, potential, bool(outcome.success), scores)
