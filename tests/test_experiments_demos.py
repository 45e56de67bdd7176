import numpy as np
import pytest

from experiments import demos


def test_settings_are_deterministic_per_seed():
    first = demos.setting_demos("pour-3-arbitrary", 2, 11)
    demos.pouring.cache_clear()
    again = demos.setting_demos("pour-3-arbitrary", 2, 11)
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a.poses, b.poses)
    other = demos.setting_demos("pour-3-arbitrary", 2, 12)
    assert not np.array_equal(first[0].poses[:5], other[0].poses[:5])


def test_every_setting_has_its_task_and_seed():
    assert len(demos.SETTINGS) == 9
    assert demos.task_of("coffee-2") == "coffee" and demos.task_of("jam") == "jam"
    assert demos.setting_seed(0, "pour-2-same") == demos.pouring_seed(0, 2, "same")
    assert len({demos.setting_seed(0, s) for s in demos.SETTINGS}) == 9
    with pytest.raises(ValueError, match="known: pour-2-same"):
        demos.task_of("pour-5-same")


def test_coffee_and_jam_demonstrations_have_their_objects():
    coffee = demos.setting_demos("coffee-1", 1, 3)[0]
    assert coffee.object_names == ("B",) and coffee.labels is not None
    jam = demos.setting_demos("jam", 1, 3)[0]
    assert set(jam.object_names) == {"jar", "toast"}


def test_the_profile_reaches_the_demonstrators():
    tidy = demos.setting_demos("pour-2-same", 1, 5, "tidy")[0]
    lab = demos.setting_demos("pour-2-same", 1, 5, "lab")[0]
    default = demos.setting_demos("pour-2-same", 1, 5)[0]
    assert not np.array_equal(tidy.poses[:40], lab.poses[:40])
    chosen = lab if demos.DEFAULT_PROFILE == "lab" else tidy
    np.testing.assert_array_equal(default.poses, chosen.poses)
    for setting in ("coffee-2", "jam"):
        assert demos.setting_demos(setting, 1, 5, "lab")[0].labels is not None
    with pytest.raises(ValueError, match="unknown profile"):
        demos.setting_demos("jam", 1, 5, "messy")
