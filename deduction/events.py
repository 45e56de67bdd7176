"""Events: the raw optimum's pieces merged into actions (docs/method.md, Events)."""

from __future__ import annotations

from collections.abc import Sequence

from deduction.demonstration import Segment


def merge_events(segments: Sequence[Segment], min_samples: int) -> tuple[Segment, ...]:
    """Merge maximal runs of segments on one object whose gaps are shorter than ``m`` samples.

    The gap between consecutive segments ``a`` and ``b`` is ``b.start - a.end - 1`` samples.
    """
    events: list[Segment] = []
    for segment in segments:
        if events:
            previous = events[-1]
            gap = segment.start - previous.end - 1
            if segment.obj == previous.obj and gap < min_samples:
                events[-1] = Segment(previous.start, segment.end, segment.obj)
                continue
        events.append(segment)
    return tuple(events)
