"""Tests of deduction.precedence: the partial order learned from where V*'s motions matched."""

import itertools

import numpy as np
import pytest

from deduction.demonstration import Segment
from deduction.precedence import (
    MIN_EVIDENCE,
    TIE_OVERLAP,
    WEAK_FACTOR,
    Match,
    event_indices,
    learn_precedence,
)

M = 9  # min samples


def _events(objects):
    """One 10-sample event per object name, 20 samples apart."""
    return tuple(Segment(20 * k, 20 * k + 9, obj) for k, obj in enumerate(objects))


def _matches(events, orders, error=1.0):
    """Matches placing event e at 20 * position in each training demonstration's order."""
    per_segment = []
    for e in range(len(events)):
        per = []
        for d, order in enumerate(orders):
            at = 20.0 * order.index(e)
            per.append(Match(d + 1, at, at + 9.0, error))
        per_segment.append(tuple(per))
    return tuple(per_segment)


def test_pairs_seen_both_ways_are_free_the_rest_constrained():
    # structure: {0, 1} in any order, then 2, then 3 (known)
    events = _events("BCDE")
    orders = [(1, 0, 2, 3), (0, 1, 2, 3), (1, 0, 2, 3)]
    precedence = learn_precedence(events, events, _matches(events, orders), M)
    assert precedence.before == {(0, 2), (0, 3), (1, 2), (1, 3), (2, 3)}
    assert precedence.relations == ((0, 2), (1, 2), (2, 3))
    assert sorted(precedence.allowed_orders()) == [(0, 1, 2, 3), (1, 0, 2, 3)]
    assert precedence.orders == tuple(orders)
    assert precedence.violation((0, 1, 3, 2)) is not None
    assert "3 (E" in precedence.violation((0, 1, 3, 2))
    assert precedence.violation((1, 0, 2, 3)) is None
    text = str(precedence)
    assert "0 < 2" in text and "1 < 2" in text and "2 < 3" in text


def test_every_order_seen_leaves_no_constraint():
    events = _events("BCD")
    orders = list(itertools.permutations(range(3)))
    precedence = learn_precedence(events, events, _matches(events, orders), M)
    assert precedence.before == frozenset()
    assert len(list(precedence.allowed_orders())) == 6
    assert "any order" in str(precedence)


def test_a_single_training_demonstration_decides_with_v_star():
    events = _events("BCD")
    precedence = learn_precedence(events, events, _matches(events, [(0, 2, 1)]), M)
    assert precedence.before == {(0, 1), (0, 2)}
    assert list(precedence.allowed_orders()) == [(0, 1, 2), (0, 2, 1)]


def test_no_matches_keep_v_stars_order():
    events = _events("BCD")
    precedence = learn_precedence(events, events, (), M)
    assert list(precedence.allowed_orders()) == [(0, 1, 2)]


def test_a_tie_says_nothing_about_either_event():
    events = _events("BC")
    # demonstration 1 puts C's match over B's (overlap 8 of 10 samples, >= TIE_OVERLAP)
    matches = ((Match(1, 10.0, 19.0, 1.0),), (Match(1, 8.0, 17.0, 1.0),))
    assert 8 / 9 >= TIE_OVERLAP
    precedence = learn_precedence(events, events, matches, M)
    assert precedence.orders == ((),)
    assert precedence.before == {(0, 1)}
    # apart, the same demonstration reverses them
    apart = ((Match(1, 30.0, 39.0, 1.0),), (Match(1, 8.0, 17.0, 1.0),))
    assert learn_precedence(events, events, apart, M).before == frozenset()


def test_a_repeated_action_placed_before_its_twin_says_nothing():
    # coffee-1's shape: an empty into B, a scoop from D, a second empty into B
    events = _events("BDB")
    # two demonstrations match the second empty into B at the first one's place (before D)
    twin_first = [(0, 1, 2), (0, 1, 2), (2, 1, 0), (2, 1, 0)]
    precedence = learn_precedence(events, events, _matches(events, twin_first), M)
    assert precedence.orders[2:] == ((1,), (1,))  # only the scoop from D is placed there
    assert list(precedence.allowed_orders()) == [(0, 1, 2)]
    # the same reversals between events on different objects free them
    different = _events("BDC")
    free = learn_precedence(different, different, _matches(different, twin_first), M)
    assert len(list(free.allowed_orders())) > 1
    # events at the background are not one repeated action: their reversals still count
    background = _events(["background", "D", "background"])
    loose = learn_precedence(background, background, _matches(background, twin_first), M)
    assert (0, 2) not in loose.before


def test_a_weak_match_is_left_out():
    events = _events("BCD")
    orders = [(0, 1, 2), (1, 0, 2)]
    matches = [list(per) for per in _matches(events, orders)]
    strong = learn_precedence(events, events, tuple(map(tuple, matches)), M)
    assert (0, 1) not in strong.before
    # the reversing demonstration's match of event 0 is far worse than every other match
    bad = matches[0][1]
    matches[0][1] = Match(bad.demonstration, bad.start, bad.end, 2 * WEAK_FACTOR)
    weak = learn_precedence(events, events, tuple(map(tuple, matches)), M)
    assert (0, 1) in weak.before
    assert weak.weak == ((2, 0),)
    assert "weak" in str(weak)


def test_from_three_demonstrations_one_reversal_is_not_enough():
    events = _events("BCD")
    once = [(0, 1, 2), (0, 1, 2), (1, 0, 2)]
    assert MIN_EVIDENCE == 2
    assert (0, 1) in learn_precedence(events, events, _matches(events, once), M).before
    twice = once + [(1, 0, 2)]
    assert (0, 1) not in learn_precedence(events, events, _matches(events, twice), M).before
    # with two training demonstrations one reversal still frees the pair
    two = [(0, 1, 2), (1, 0, 2)]
    assert (0, 1) not in learn_precedence(events, events, _matches(events, two), M).before


def test_one_action_in_two_events_stays_together():
    events = (Segment(0, 9, "B"), Segment(20, 29, "C"), Segment(40, 49, "C"))
    orders = [(1, 2, 0), (0, 1, 2)]
    precedence = learn_precedence(events, events, _matches(events, orders), M)
    assert precedence.together == ((1, 2),)
    assert sorted(precedence.allowed_orders()) == [(0, 1, 2), (1, 2, 0)]
    assert "apart" in precedence.violation((1, 0, 2))
    # two demonstrations that do B between the two pieces separate them; one of three does not
    once = learn_precedence(events, events, _matches(events, orders + [(1, 0, 2)]), M)
    assert once.together == ((1, 2),)
    split = learn_precedence(events, events,
                             _matches(events, orders + [(1, 0, 2), (1, 0, 2)]), M)
    assert split.together == ()
    assert (1, 0, 2) in set(split.allowed_orders())


def test_several_segments_of_one_event_place_it_by_their_span():
    events = (Segment(0, 30, "B"), Segment(40, 49, "C"))
    segments = (Segment(0, 9, "B"), Segment(21, 30, "B"), Segment(40, 49, "C"))
    matches = ((Match(1, 50.0, 59.0, 1.0),), (Match(1, 70.0, 79.0, 1.0),),
               (Match(1, 0.0, 9.0, 1.0),))
    precedence = learn_precedence(events, segments, matches, M)
    assert precedence.orders == ((1, 0),)
    assert precedence.before == frozenset()


def test_event_indices_by_index_or_unambiguous_name():
    events = (Segment(0, 9, "jar"), Segment(20, 29, "B"), Segment(40, 49, "B"))
    assert event_indices(events, [0, np.int64(1), 2]) == (0, 1, 2)
    assert event_indices(events, ["jar", 1, 2]) == (0, 1, 2)
    with pytest.raises(ValueError, match="object 'B', which events \\[1, 2\\]"):
        event_indices(events, ["jar", "B", 2])
    with pytest.raises(ValueError, match="object 'toast', which no event"):
        event_indices(events, ["toast", 1, 2])
    with pytest.raises(ValueError, match="names event 3; V\\* has events 0..2"):
        event_indices(events, [0, 1, 3])
    with pytest.raises(ValueError, match="drops event 2"):
        event_indices(events, [0, 1])
    with pytest.raises(ValueError, match="event 1 more than once"):
        event_indices(events, [0, 1, 1, 2])
    with pytest.raises(ValueError, match="neither"):
        event_indices(events, [0, 1.0, 2])


def test_pieces_of_one_visit_matched_the_other_way_round_stay_together():
    # V*: B, then C in two pieces (an upright hold, then the pour)
    events = (Segment(0, 9, "B"), Segment(20, 29, "C"), Segment(40, 49, "C"))
    swapped = [(0, 2, 1), (0, 2, 1), (0, 2, 1)]  # the hold matched after the pour, next to it
    precedence = learn_precedence(events, events, _matches(events, swapped), M)
    assert precedence.together == ((1, 2),)
    assert list(precedence.allowed_orders()) == [(0, 1, 2)]
    # B between the pieces in two demonstrations separates them, and frees their order
    split = swapped + [(1, 0, 2), (1, 0, 2)]
    apart = learn_precedence(events, events, _matches(events, split), M)
    assert apart.together == ()
    assert (1, 0, 2) in set(apart.allowed_orders())
    # B between them the other way round is a repeated action out of place: it separates nothing
    reversed_apart = swapped + [(2, 0, 1), (2, 0, 1)]
    kept = learn_precedence(events, events, _matches(events, reversed_apart), M)
    assert kept.together == ((1, 2),)
    assert kept.orders[3:] == ((0,), (0,))
