"""ToolHandling/Pouring-v2: pour the granules of vessel A into target vessels (section 4.2)."""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from sim.envs import arguments
from sim.envs.actions import ActionType
from sim.envs.assessment import Assessment
from sim.envs.base import ToolHandlingEnv
from sim.envs.docs import documented
from sim.task import scoring
from sim.task.replay import fixed_props
from sim.world import props
from sim.world import scene as scenes

PouringOrder = Literal["same", "arbitrary"]
_VESSELS = props.TASK_OBJECTS["pouring"]  # ("B", "C", "D", "E")


@documented(objects="(4, 4)", names="vessels B, C, D, E",
            min_share=f"{scoring.POUR_MIN_SHARE:.0%}",
            min_in_targets=f"{scoring.POUR_MIN_IN_TARGETS:.0%}",
            max_spilled=f"{scoring.POUR_MAX_SPILLED:.0%}",
            max_stray=f"{scoring.POUR_MAX_STRAY_SHARE:.0%}",
            granules=str(scenes.POURING_GRANULES),
            radius=f"{props.GRANULE.radius * 1000:g} mm")
class PouringEnv(ToolHandlingEnv):
    """The RV-2A holds vessel A, full of granules, and pours into the target vessels.

    ## Description
    Section 4.2 of the dissertation: five vessels stand at random on the table (sampled as
    the pouring demonstrator does, ``sim.demonstrators.sample_pouring_environment``); the
    robot holds vessel A ({granules} granules of radius {radius}) and must pour into the
    first ``cups`` of B, C, D, E, in that order when ``order="same"``, and into no other
    vessel.

    ## Action Space
    {action_space}

    ## Observation Space
    A ``Dict`` of float64 arrays (float32 with ``observation_dtype="float32"``):

    | Key | Shape | Description |
    |-----|-------|-------------|
    {observation_rows}
    | `progress` | (6,) | granule shares in B, C, D, E, in A, elsewhere (spilled or in flight) |

    {image_observation}

    ## Rewards
    The reward of a step is the change of a potential computed from the physical scoring
    (``sim.task.scoring.PouringMonitor``), plus ``success_reward`` on the step that succeeds. Its
    terms are ``info["reward_terms"]``:

    - ``delivered``: change of the mean over the targets of min(received / needed, 1), needed
      being ``sim.task.scoring.POUR_MIN_SHARE`` of the granules;
    - ``stray``: minus the change of the share of granules in vessels that are not targets;
    - ``spilled``: minus the change of the share of granules outside every vessel;
    - ``success``: ``success_reward`` when the pour succeeds, else 0.

    Without granules (``granules=False``) nothing is scored: every term is 0 and the episode
    never succeeds (``info["scores"]["scored"]`` is False).

    ## Success
    As a person judges a pour (``sim.task.scoring``, the reasons there): the targets together
    hold at least ``POUR_MIN_IN_TARGETS`` ({min_in_targets}) of the granules, each at least
    ``POUR_MIN_SHARE`` ({min_share}), every other vessel at most ``POUR_MAX_STRAY_SHARE``
    ({max_stray}), at most ``POUR_MAX_SPILLED`` ({max_spilled}) lie spilled on the table, and with
    ``order="same"`` the targets reached their share in the order B, C, D, E
    (``info["scores"]["fill_order"]``).

    ## Starting State
    ``reset(seed=...)`` samples a new table from the environment's generator; the robot holds
    vessel A where it stands on the table (its rest pose, by inverse kinematics nearest the
    ``home`` keyframe), the granules settle in A for ``sim.task.replay.SETTLE_BEFORE`` seconds.
    Tables where the arm cannot reach the resting tool, or would stand
    inside a prop, are redrawn (``sim.envs.start``). The same seed gives the same episode.
    ``reset(options={{"environment": table}})`` starts on a given ``sim.demonstrators`` table.

    ## Episode End
    {episode_end}

    ## Arguments
    | Parameter | Type | Default | Description |
    |-----------|------|---------|-------------|
    | `cups` | `int` | `2` | number of target vessels: the first `cups` of B, C, D, E (1 to 4) |
    | `order` | `PouringOrder` | `'same'` | `"same"`: in the order B, C, D, E; `"arbitrary"`: any |
    | `granules` | `bool` | `True` | the {granules} granules in vessel A (without: no scoring) |
    {common_arguments}
    """

    task = "pouring"
    progress_names = ("B", "C", "D", "E", "A", "elsewhere")

    def __init__(self, cups: int = 2, order: PouringOrder = "same", granules: bool = True,
                 action_type: ActionType = "joint_position", joint_speed_limit: bool = True,
                 success_reward: float = 1.0, render_mode: str | None = None, width: int = 640,
                 height: int = 480, camera: str = "overview", frame_skip: int = 1,
                 observation_dtype: str = "float64",
                 image_size: tuple[int, int] | None = None) -> None:
        if (isinstance(cups, bool | np.bool_) or not isinstance(cups, int | np.integer)
                or not 1 <= cups <= len(_VESSELS)):
            raise ValueError(f"cups must be an int from 1 to {len(_VESSELS)}; got {cups!r}")
        if order not in ("same", "arbitrary"):
            raise ValueError(f"order must be 'same' or 'arbitrary'; got {order!r}")
        self.cups, self.order = int(cups), order
        self.granules = arguments.flag("granules", granules)
        self.targets: tuple[str, ...] = _VESSELS[: self.cups]
        super().__init__(action_type=action_type, joint_speed_limit=joint_speed_limit,
                         success_reward=success_reward, render_mode=render_mode, width=width,
                         height=height, camera=camera, frame_skip=frame_skip,
                         observation_dtype=observation_dtype, image_size=image_size)

    def _build(self, objects: dict[str, tuple[float, ...]]) -> scenes.Scene:
        return scenes.build_scene(self.task, objects, fixed=fixed_props(self.task),
                                  granules=self.granules)

    def _begin_episode(self, scene: scenes.Scene) -> scoring.Monitor:
        self._fill_order: list[str] = []
        return scoring.PouringMonitor(scene, self.targets)

    def _assess(self, outcome: scoring.TaskOutcome) -> Assessment:
        scores: dict[str, Any] = dict(outcome.scores)
        total = int(scores["granules"])
        if total == 0:
            scores.update(scored=False, fill_order=[], in_order=False)
            return Assessment(np.zeros(len(self.progress_names)),
                              {"delivered": 0.0, "stray": 0.0, "spilled": 0.0}, False, scores)
        received = scores["received"]
        needed = scoring.POUR_MIN_SHARE * total
        for target in self.targets:
            if received[target] >= needed and target not in self._fill_order:
                self._fill_order.append(target)
        in_order = self._fill_order == list(self.targets[: len(self._fill_order)])
        shares = [received[name] / total for name in _VESSELS]
        elsewhere = max(0.0, 1.0 - sum(shares) - scores["remaining_in_A"] / total)
        progress = np.clip([*shares, scores["remaining_in_A"] / total, elsewhere], 0.0, 1.0)
        stray = sum(received[name] for name in _VESSELS if name not in self.targets) / total
        potential = {
            "delivered": float(np.mean([min(received[t] / needed, 1.0) for t in self.targets])),
            "stray": -stray,
            "spilled": -elsewhere,
        }
        success = outcome.success and (self.order == "arbitrary" or in_order)
        scores.update(scored=True, fill_order=list(self._fill_order), in_order=in_order)
        return Assessment(progress, potential, bool(success), scores)
