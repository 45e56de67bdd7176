"""ToolHandling/Coffee-v2: scoop coffee, sugar and creamer into cup B and stir (section 4.3)."""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from sim.demonstrators import TASK_SCOOPS
from sim.envs.actions import ActionType
from sim.envs.assessment import Assessment
from sim.envs.base import ToolHandlingEnv
from sim.envs.docs import documented
from sim.task import scoring
from sim.task.replay import fixed_props
from sim.world import props
from sim.world import scene as scenes

CoffeeTask = Literal[1, 2]
# Per granule of an unintended kind in B: COFFEE_MIN_GRANULES (2) of them cost half a kind.
_STRAY_PENALTY = 0.25


@documented(objects="(1, 4)", names="cup B", min_granules=str(scoring.COFFEE_MIN_GRANULES),
            max_stray=str(scoring.COFFEE_MAX_STRAY),
            radius=f"{props.COFFEE_GRANULE.radius * 1000:g} mm")
class CoffeeEnv(ToolHandlingEnv):
    """The RV-2A holds spoon A, scoops from the jars into cup B and stirs.

    ## Description
    Section 4.3 of the dissertation: cup B and the spoon's resting place are sampled in a
    0.21 m x 0.21 m area as the coffee demonstrator does
    (``sim.demonstrators.sample_coffee_environment``); jars C (coffee), D (sugar) and E
    (creamer) stand at fixed places, each holding ``granules_per_jar`` granules of radius
    {radius}.
    Task 1 scoops from C, D and E, task 2 from C, C and D; then the spoon stirs inside B.

    ## Action Space
    {action_space}

    ## Observation Space
    A ``Dict`` of float64 arrays (float32 with ``observation_dtype="float32"``):

    | Key | Shape | Description |
    |-----|-------|-------------|
    {observation_rows}
    | `progress` | (4,) | shares of the C, D, E granules now in B; stir: min(angle / turn, 1) |

    {image_observation}

    ## Rewards
    The reward of a step is the change of a potential computed from the physical scoring
    (``sim.task.scoring.CoffeeMonitor``), plus ``success_reward`` on the step that succeeds. Its
    terms are ``info["reward_terms"]``:

    - ``scooped``: change of 0.5 times the mean over the intended kinds of
      min(granules in B / (``COFFEE_MIN_GRANULES`` times the kind's scoops), 1);
    - ``stirred``: change of 0.5 times min(stir angle / ``STIR_MIN_ANGLE``, 1);
    - ``stray``: minus 0.25 per granule of an unintended kind that enters B (task 2: E);
    - ``success``: ``success_reward`` when the task succeeds, else 0.

    With ``granules_per_jar=0`` only the stir can be scored; the task never succeeds.

    ## Success
    Every scoop arrives, in order (task 2: two arrivals of C, then D): at least
    ``COFFEE_MIN_GRANULES`` ({min_granules}) grains of each spoonful end in B; at most
    ``COFFEE_MAX_STRAY`` ({max_stray}) of any other kind; and the bowl circled once inside B
    below its rim (``sim.task.scoring``, the reasons there).

    ## Starting State
    ``reset(seed=...)`` samples a new table from the environment's generator; the robot holds
    the spoon at its resting pose (bowl down on the table, by inverse kinematics nearest the
    ``home`` keyframe); the granules settle in the jars for ``sim.task.replay.SETTLE_BEFORE``
    seconds. Tables where the arm cannot reach the resting tool, or would stand
    inside a prop, are redrawn (``sim.envs.start``). The same seed gives the same episode.
    ``reset(options={{"environment": table}})`` starts on a given ``sim.demonstrators`` table.

    ## Episode End
    {episode_end}

    ## Arguments
    | Parameter | Type | Default | Description |
    |-----------|------|---------|-------------|
    | `coffee_task` | `CoffeeTask` | `1` | 1: scoop from C, D, E; 2: from C, C, D (section 4.3) |
    | `granules_per_jar` | `int` | `15` | granules in each of C, D, E (0: none, stirring only) |
    {common_arguments}
    """

    task = "coffee"
    progress_names = ("C_in_B", "D_in_B", "E_in_B", "stir")

    def __init__(self, coffee_task: CoffeeTask = 1,
                 granules_per_jar: int = scenes.COFFEE_GRANULES_PER_JAR,
                 action_type: ActionType = "joint_position", joint_speed_limit: bool = True,
                 success_reward: float = 1.0, render_mode: str | None = None, width: int = 640,
                 height: int = 480, camera: str = "overview", frame_skip: int = 1,
                 observation_dtype: str = "float64",
                 image_size: tuple[int, int] | None = None) -> None:
        if (isinstance(coffee_task, bool | np.bool_)
                or not isinstance(coffee_task, int | np.integer) or coffee_task not in TASK_SCOOPS):
            raise ValueError(f"coffee_task must be one of {sorted(TASK_SCOOPS)}; "
                             f"got {coffee_task!r}")
        if (isinstance(granules_per_jar, bool | np.bool_)
                or not isinstance(granules_per_jar, int | np.integer) or granules_per_jar < 0):
            raise ValueError(f"granules_per_jar must be a non-negative int; "
                             f"got {granules_per_jar!r}")
        self.coffee_task, self.granules_per_jar = int(coffee_task), int(granules_per_jar)
        self.scoops: tuple[str, ...] = TASK_SCOOPS[self.coffee_task]
        self.kinds: tuple[str, ...] = tuple(dict.fromkeys(self.scoops))
        super().__init__(action_type=action_type, joint_speed_limit=joint_speed_limit,
                         success_reward=success_reward, render_mode=render_mode, width=width,
                         height=height, camera=camera, frame_skip=frame_skip,
                         observation_dtype=observation_dtype, image_size=image_size)

    def _build(self, objects: dict[str, tuple[float, ...]]) -> scenes.Scene:
        return scenes.build_scene(self.task, objects, fixed=fixed_props(self.task),
                                  granules=self.granules_per_jar > 0,
                                  coffee_granules_per_jar=max(self.granules_per_jar, 1))

    def _begin_episode(self, scene: scenes.Scene) -> scoring.Monitor:
        return scoring.CoffeeMonitor(scene, self.scoops)

    def _assess(self, outcome: scoring.TaskOutcome) -> Assessment:
        scores: dict[str, Any] = dict(outcome.scores)
        carried = scores["carried_into_B"]
        per_jar = max(self.granules_per_jar, 1)
        stir = min(scores["stir_turns"] * 2.0 * np.pi / scoring.STIR_MIN_ANGLE, 1.0)
        progress = np.clip([carried[k] / per_jar for k in props.COFFEE_JARS] + [stir], 0.0, 1.0)
        scooped = np.mean([min(carried[k] / (scoring.COFFEE_MIN_GRANULES * self.scoops.count(k)),
                               1.0) for k in self.kinds])  # task 2: C twice
        strays = sum(carried[k] for k in props.COFFEE_JARS if k not in self.kinds)
        potential = {"scooped": 0.5 * float(scooped), "stirred": 0.5 * stir,
                     "stray": -_STRAY_PENALTY * strays}
        scores["scored_scoops"] = self.granules_per_jar > 0
        return Assessment(progress, potential, bool(outcome.success), scores)
