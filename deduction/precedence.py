"""Which orders of ``V*``'s events the demonstrations allow (beyond the dissertation).

For every delicate motion of ``V*`` the similar function already finds where it matches best
in each training demonstration (:class:`Match`, kept in the ``Deduction``). Sorting ``V*``'s
events by those places gives each person's order of ``V*``'s own events, named by ``V*``'s
event index: two events on one object (coffee's empties into B and the stir in B) stay apart,
and a short piece of a training demonstration's own optimum plays no part (only ``V*``'s
events are placed). A pair of events whose relative order no demonstration reverses is
constrained; ``V*`` itself counts as one demonstration, so every constraint follows its order
and the constraints never contradict each other.

- Ties (a repeated action): where two events' matches in one demonstration overlap by at
  least :data:`TIE_OVERLAP` of the shorter one, the similar function found both at one place
  (coffee's three empties into B all look alike relative to B), and that demonstration says
  nothing about either event.
- Repeated actions on one object: a demonstration that places two events of ``V*`` on one
  object (not the background, not neighbouring pieces of one visit: below) in reversed order
  says nothing about either of them, as a tie. Like actions on one object look alike relative
  to it, so the similar function may match the second at the first one's place without their
  matches overlapping: on robot-success's tidy coffee-1 training set (seed 0), two
  demonstrations matched ``V*``'s second empty into B before its scoop from D, which freed
  the scoop from D to come after an empty into B that no person did before it (a random
  allowed order then carried D's coffee nowhere: 11 of 20 on the robot at 4ce7934). Of the
  18 robot-success training sets (9 settings, lab and tidy) this changes that one alone
  (``tests/benchmarks/precedence_repeated_actions.py``); its allowed orders go from 2 to 1.
- Weak matches: a match whose ``E_sim`` per sample exceeds :data:`WEAK_FACTOR` times the
  median over every match of ``V*``'s motions is not that action (a rest piece at the
  background that nobody repeats); it is not used. An event placed by no demonstration keeps
  ``V*``'s order with every other.
- One action in pieces: consecutive events on one object (a pour split by a pause of at least
  ``m`` samples) that no demonstration separates (places another event between them) stay
  together (``together``). A demonstration that places the two pieces next to each other the
  other way round matched them out of order within one visit of the object and says nothing
  about their order: in the 4-cup arbitrary order, ``V*``'s upright hold at C before its pour
  into C (an event of its own) matched after the pour in 4 of 7 demonstrations, and a random
  order that poured into D between the hold and the pour gave D the hold's motions.
- Evidence: from three training demonstrations on, a pair is free (or two pieces apart) only
  where at least :data:`MIN_EVIDENCE` demonstrations reverse (separate) it; with one or two,
  one does. A single reversal among many is as likely a mismatch: on robot-success's pouring
  training sets (seeds 0-3, the six settings, 8 demonstrations) one demonstration alone
  reversed 4 pairs of vessel events that every person did in one order (and 2 pairs with a
  rest piece), among them the two pieces of one pour into C in the 4-cup same order (the
  short tail piece matched after D, with its worst error; a random order then poured into D
  with C's tail: 11 of 20 on the robot at 42e95ba), while only 3 of the 53 pairs the people
  did both ways were reversed by a single demonstration (those stay constrained now: the safe
  side). ``tests/benchmarks/precedence_evidence.py`` counts these.
- One or two training demonstrations: their orders and ``V*``'s decide alone (few reversals
  can be seen, so nearly everything is constrained: the safe side).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from deduction.demonstration import BACKGROUND, Segment

TIE_OVERLAP = 0.5  # share of the shorter match: two matches that much on one place are a tie
# Measured on robot-success's training sets (per-sample E_sim over the median of all matches):
# the actions' matches up to 4.7 but two (a jam spread 6.3, a coffee stir 25: left out, which
# only keeps V*'s order), the rest pieces at the background 2.4-13.8.
WEAK_FACTOR = 5.0
MIN_EVIDENCE = 2  # demonstrations that must reverse a pair (or separate two pieces) to free it,
# from three training demonstrations on (module docstring: the measured mismatches)


@dataclass(frozen=True)
class Match:
    """Where one delicate motion of ``V*`` matched best in one training demonstration.

    Attributes
    ----------
    demonstration : int
        Input index of the training demonstration.
    start, end : float
        First and last sample of the match in it (half samples: the similar function's path
        is resampled at twice the rate).
    error : float
        That demonstration's own ``E_sim`` of the motion (scaled units, a sum over samples).
    """

    demonstration: int
    start: float
    end: float
    error: float


@dataclass(frozen=True)
class Precedence:
    """A partial order over ``V*``'s events.

    Attributes
    ----------
    events : tuple of Segment
        ``V*``'s events, indexed as in the ``Deduction``.
    before : frozenset of (int, int)
        ``(a, b)``: event ``a`` must come before event ``b`` (transitively closed).
    orders : tuple of tuple of int
        Each training demonstration's order of ``V*``'s events (those it matched), by
        ``Match.demonstration`` in ``demonstrations``.
    demonstrations : tuple of int
        Input indices of the training demonstrations.
    weak : tuple of (int, int)
        ``(demonstration, event)`` whose matches were all weak and left out.
    together : tuple of (int, int)
        ``(a, a + 1)``: one action in two events; ``a + 1`` must follow ``a`` directly.
    """

    events: tuple[Segment, ...]
    before: frozenset[tuple[int, int]]
    orders: tuple[tuple[int, ...], ...]
    demonstrations: tuple[int, ...]
    weak: tuple[tuple[int, int], ...] = ()
    together: tuple[tuple[int, int], ...] = ()

    @property
    def relations(self) -> tuple[tuple[int, int], ...]:
        """The transitive reduction of ``before``, sorted: what a user needs to read."""
        kept = []
        for a, b in sorted(self.before):
            between = any((a, c) in self.before and (c, b) in self.before
                          for c in range(len(self.events)))
            if not between:
                kept.append((a, b))
        return tuple(kept)

    def violation(self, order: Sequence[int]) -> str | None:
        """Why ``order`` (all events, each once) breaks the precedence, or None."""
        place = {event: k for k, event in enumerate(order)}
        for a, b in sorted(self.before):
            if place[b] < place[a]:
                return (f"event {self.name(b)} before event {self.name(a)}, which every "
                        "demonstration did first")
        for a, b in self.together:
            if place[b] != place[a] + 1:
                return (f"events {self.name(a)} and {self.name(b)} apart: one action in two "
                        "pieces that no demonstration separated")
        return None

    def allowed_orders(self) -> Iterator[tuple[int, ...]]:
        """Every order of all events that keeps ``before`` (``V*``'s first), lexicographic."""
        count = len(self.events)
        needs = [{a for a, b in self.before if b == event} for event in range(count)]
        follower = dict(self.together)

        def extend(prefix: list[int], left: set[int]) -> Iterator[tuple[int, ...]]:
            if not left:
                yield tuple(prefix)
                return
            forced = follower.get(prefix[-1]) if prefix else None
            for event in sorted(left) if forced is None else [forced]:
                if needs[event] <= set(prefix):
                    prefix.append(event)
                    yield from extend(prefix, left - {event})
                    prefix.pop()

        yield from extend([], set(range(count)))

    def name(self, event: int) -> str:
        """``"3 (C, samples 40-75)"``: an event for messages."""
        segment = self.events[event]
        return f"{event} ({segment.obj}, samples {segment.start}-{segment.end})"

    def __str__(self) -> str:
        lines = [f"{len(self.events)} events of V* ({len(self.demonstrations)} training "
                 "demonstrations placed them):"]
        lines += [f"  {self.name(k)}" for k in range(len(self.events))]
        relations = self.relations
        if relations:
            lines.append("must come before: " + ", ".join(f"{a} < {b}" for a, b in relations))
        else:
            lines.append("no constraint: any order")
        if self.together:
            lines.append("one action, kept together: "
                         + ", ".join(f"{a}+{b}" for a, b in self.together))
        free = [(a, b) for a in range(len(self.events)) for b in range(a + 1, len(self.events))
                if (a, b) not in self.before]
        lines.append(f"free pairs (seen both ways): {len(free)} of "
                     f"{len(self.events) * (len(self.events) - 1) // 2}")
        if self.weak:
            lines.append("weak matches left out (input demonstration, event of V*; from 0): "
                         + ", ".join(f"({d}, {e})" for d, e in self.weak))
        return "\n".join(lines)


def _event_of(events: Sequence[Segment], segment: Segment) -> int:
    for index, event in enumerate(events):
        if event.start <= segment.start and segment.end <= event.end:
            return index
    raise ValueError(f"segment {segment} lies in no event")


def learn_precedence(
    events: Sequence[Segment],
    segments: Sequence[Segment],
    matches: Sequence[Sequence[Match]],
    min_samples: int,
) -> Precedence:
    """The partial order over ``events`` that no demonstration reverses (module docstring).

    Parameters
    ----------
    events : sequence of Segment, length K
        ``V*``'s events.
    segments : sequence of Segment, length J
        ``V*``'s raw delicate motions (each inside one event).
    matches : sequence (J) of sequence (R') of Match
        Per segment, per training demonstration; empty (a Deduction without matches): no
        demonstration but ``V*`` is known, and every pair keeps ``V*``'s order.
    min_samples : int
        ``m``: a match interval counts at least one sample.

    Returns
    -------
    Precedence
    """
    events = tuple(events)
    count = len(events)
    if matches and len(matches) != len(segments):
        raise ValueError(f"matches has {len(matches)} entries for {len(segments)} segments")
    owner = [_event_of(events, segment) for segment in segments]
    demonstrations = tuple(m.demonstration for m in matches[0]) if matches else ()
    per_sample = np.array([[m.error / (seg.end - seg.start + 1) for m in per]
                           for per, seg in zip(matches, segments, strict=bool(matches))]).reshape(
        len(matches), len(demonstrations))
    weak_match = per_sample > WEAK_FACTOR * max(float(np.median(per_sample)), 1e-12) \
        if per_sample.size else np.zeros(per_sample.shape, dtype=bool)
    reversals: Counter[tuple[int, int]] = Counter()  # demonstrations reversing each pair
    separations: Counter[tuple[int, int]] = Counter()  # ... splitting same-object neighbours
    orders, weak = [], []
    for i, demonstration in enumerate(demonstrations):
        spans: dict[int, tuple[float, float]] = {}
        for j, event in enumerate(owner):
            if weak_match[j, i]:
                continue
            start, end = matches[j][i].start, matches[j][i].end
            old = spans.get(event)
            spans[event] = (start, end) if old is None else (min(old[0], start),
                                                             max(old[1], end))
        weak += [(demonstration, e) for e in sorted(set(owner)) if e not in spans]
        placed = _unambiguous(spans, min_samples)
        placed = [e for e in placed if e not in same_object_reversed(events, spans, placed)]
        centre = {e: 0.5 * (spans[e][0] + spans[e][1]) for e in placed}
        order = tuple(sorted(placed, key=lambda e: (centre[e], e)))
        orders.append(order)
        place = {e: k for k, e in enumerate(order)}
        for a in placed:
            for b in placed:
                if a < b and centre[b] < centre[a] and not pieces_swapped(events, place, a, b):
                    reversals[(a, b)] += 1
        for a in range(count - 1):
            if a in place and a + 1 in place and abs(place[a + 1] - place[a]) > 1:
                separations[(a, a + 1)] += 1
    evidence = MIN_EVIDENCE if len(demonstrations) >= 3 else 1
    before = _closure({(a, b) for a in range(count) for b in range(a + 1, count)
                       if reversals[(a, b)] < evidence}, count)
    together = tuple((a, a + 1) for a in range(count - 1)
                     if events[a].obj == events[a + 1].obj and (a, a + 1) in before
                     and separations[(a, a + 1)] < evidence)
    return Precedence(events, frozenset(before), tuple(orders), demonstrations,
                      tuple(weak), together)


def pieces_swapped(events: Sequence[Segment], place: dict[int, int], a: int, b: int) -> bool:
    """Whether ``a`` and ``b`` are neighbouring pieces of ``V*`` on one object that one
    demonstration placed next to each other the other way round: matched out of order within
    one visit of the object (an upright hold before a pour matches anywhere in it), which says
    nothing about their order."""
    return b == a + 1 and events[a].obj == events[b].obj and place[a] == place[b] + 1


def same_object_reversed(events: Sequence[Segment], spans: dict[int, tuple[float, float]],
                         placed: Sequence[int]) -> set[int]:
    """The events of ``placed`` that one demonstration put in reversed order with another
    event of ``V*`` on the same object (not the background, not :func:`pieces_swapped`): a
    repeated action matched at its twin's place, so that demonstration orders neither
    (module docstring). ``spans`` are the events' match intervals in that demonstration."""
    centre = {e: 0.5 * (spans[e][0] + spans[e][1]) for e in placed}
    place = {e: k for k, e in enumerate(sorted(placed, key=lambda e: (centre[e], e)))}
    return {e for a in placed for b in placed if a < b
            and events[a].obj == events[b].obj != BACKGROUND and centre[b] < centre[a]
            and not pieces_swapped(events, place, a, b) for e in (a, b)}


def _unambiguous(spans: dict[int, tuple[float, float]], min_samples: int) -> list[int]:
    """The events whose match overlaps no other event's match by :data:`TIE_OVERLAP` of the
    shorter one: the similar function found two events of ``V*`` at one place (a repeated
    action, like coffee's empties into B), so that demonstration cannot order either."""
    floor = 1.0 / max(min_samples, 1)
    ambiguous = set()
    for a, (sa, ta) in spans.items():
        for b, (sb, tb) in spans.items():
            if a < b:
                overlap = min(ta, tb) - max(sa, sb)
                if overlap >= TIE_OVERLAP * max(min(ta - sa, tb - sb), floor):
                    ambiguous |= {a, b}
    return sorted(set(spans) - ambiguous)


def _closure(pairs: set[tuple[int, int]], count: int) -> set[tuple[int, int]]:
    """Transitive closure of a relation on ``range(count)`` (Warshall)."""
    reach = np.zeros((count, count), dtype=bool)
    for a, b in pairs:
        reach[a, b] = True
    for k in range(count):
        reach |= reach[:, k : k + 1] & reach[k : k + 1, :]
    return {(int(a), int(b)) for a, b in zip(*np.nonzero(reach), strict=True)}


def event_indices(events: Sequence[Segment], order: Sequence[int | str]) -> tuple[int, ...]:
    """``order`` as event indices: each entry an index, or an object name that exactly one
    event acts on. Raises ValueError naming an unknown, ambiguous, repeated or missing event."""
    count = len(events)
    indices = []
    for entry in order:
        if isinstance(entry, str):
            owners = [k for k, event in enumerate(events) if event.obj == entry]
            if len(owners) != 1:
                what = "no event" if not owners else f"events {owners}"
                raise ValueError(f"order names object {entry!r}, which {what} of V* act on; "
                                 f"name events by index 0..{count - 1}")
            indices.append(owners[0])
        elif isinstance(entry, int | np.integer) and not isinstance(entry, bool):
            if not 0 <= int(entry) < count:
                raise ValueError(f"order names event {entry}; V* has events 0..{count - 1}")
            indices.append(int(entry))
        else:
            raise ValueError(f"order entry {entry!r} is neither an event index nor an object")
    repeated = sorted({k for k in indices if indices.count(k) > 1})
    if repeated:
        raise ValueError(f"order names event {repeated[0]} more than once")
    missing = sorted(set(range(count)) - set(indices))
    if missing:
        raise ValueError(f"order drops event {missing[0]} "
                         f"({events[missing[0]].obj}); it must name all {count} events")
    return tuple(indices)
