"""Tests of deduction.serialization: a Deduction to JSON and back, bit for bit."""

import dataclasses
import json

import numpy as np
import pytest
from demo_factory import pouring_demonstrations, random_demonstrations

from deduction import deduce, generate
from deduction.serialization import (
    FORMAT,
    VERSION,
    DeductionFileError,
    deduction_from_dict,
    deduction_from_json,
    deduction_to_dict,
    deduction_to_json,
    load_deduction,
    same_deduction,
    save_deduction,
)


@pytest.fixture(scope="module")
def labelled():
    demos = pouring_demonstrations(np.random.default_rng(3), 3, names=("B", "C"))
    return demos, deduce(demos)


@pytest.fixture(scope="module")
def unlabelled():
    demos = random_demonstrations(np.random.default_rng(4), 3, (7, 9), names=("B",))
    return deduce(demos, background=False)


def test_round_trip_is_bit_exact(labelled, unlabelled, tmp_path):
    for result in (labelled[1], unlabelled):
        path = save_deduction(tmp_path / "result.json", result)
        back = load_deduction(path)
        assert same_deduction(back, result)
        assert back.validating.poses.tobytes() == result.validating.poses.tobytes()
        assert back.motion_indices == result.motion_indices
        assert back.scores == result.scores and back.error == result.error
        assert dict(back.validating.objects) == dict(result.validating.objects)
        assert deduction_to_json(back) == deduction_to_json(result)
    assert labelled[1].validating.labels is not None
    assert list(load_deduction(tmp_path / "result.json").validating.object_names) == ["B"]


def test_generation_from_the_file_is_the_same(labelled, tmp_path):
    demos, result = labelled
    back = load_deduction(save_deduction(tmp_path / "r.json", result))
    objects = {"B": (0.1, -0.2, 0.0, 0.3), "C": (-0.15, 0.1, 0.02, 0.0)}
    start, end = demos[0].poses[0], demos[1].poses[-1]
    assert (generate(back, objects, start, end).tobytes()
            == generate(result, objects, start, end).tobytes())


def test_awkward_floats_survive(unlabelled):
    awkward = (0.1 + 0.2, 5e-324, 1e300, np.nextafter(1.0, 2.0), -0.0)
    poses = np.array(unlabelled.validating.poses)
    poses[0, :3] = awkward[:3]
    changed = dataclasses.replace(
        unlabelled,
        scores=(*awkward[3:], *unlabelled.scores[2:]),
        error=(*awkward[3:], *unlabelled.scores[2:])[unlabelled.validating_index],
        validating=unlabelled.validating.__class__(poses, unlabelled.validating.objects,
                                                   unlabelled.validating.rate),
    )
    back = deduction_from_json(deduction_to_json(changed))
    assert same_deduction(back, changed)
    assert np.signbit(back.scores[1]) == np.signbit(changed.scores[1])


def test_same_deduction_sees_one_ulp(unlabelled):
    scores = list(unlabelled.scores)
    other = (unlabelled.validating_index + 1) % len(scores)
    scores[other] = float(np.nextafter(scores[other], np.inf))
    assert not same_deduction(dataclasses.replace(unlabelled, scores=tuple(scores)), unlabelled)
    assert same_deduction(unlabelled, unlabelled)


def test_schema_fields(labelled):
    document = deduction_to_dict(labelled[1])
    assert document["format"] == FORMAT and document["version"] == VERSION
    assert set(document) == {"format", "version", "validating_index", "error", "scores",
                             "min_samples", "object_names", "segments", "events",
                             "motion_indices", "matches", "validating"}
    assert set(document["validating"]) == {"rate", "objects", "poses", "labels"}
    json.dumps(document, allow_nan=False)


def _broken(document, change):
    document = json.loads(json.dumps(document))
    change(document)
    return document


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d.pop("segments"), "missing field 'segments'"),
        (lambda d: d.update(version=99), "version 99"),
        (lambda d: d.update(format="other"), "format 'other'"),
        (lambda d: d["segments"][0].__setitem__(2, "Z"), "object 'Z'"),
        (lambda d: d["segments"][0].__setitem__(1, 10**6), "not within"),
        (lambda d: d.update(validating_index=7), "validating_index 7"),
        (lambda d: d["validating"]["poses"][0].pop(), "validating"),
        (lambda d: d["validating"]["objects"].pop("B"), "object_names"),
        (lambda d: d.update(error="x"), "'error'"),
        (lambda d: d["events"].clear(), "events"),
        (lambda d: d["scores"].append(1.0), "motion_indices"),
    ],
)
def test_corrupted_documents_name_the_field(labelled, change, message):
    document = _broken(deduction_to_dict(labelled[1]), change)
    with pytest.raises(DeductionFileError, match="result.json") as caught:
        deduction_from_dict(document, "result.json")
    assert message in str(caught.value)


def test_unreadable_files_name_the_file(tmp_path, labelled):
    with pytest.raises(DeductionFileError, match="missing.json: no such file"):
        load_deduction(tmp_path / "missing.json")
    truncated = tmp_path / "cut.json"
    truncated.write_text(deduction_to_json(labelled[1])[:200])
    with pytest.raises(DeductionFileError, match="cut.json: not valid JSON"):
        load_deduction(truncated)
    listed = tmp_path / "list.json"
    listed.write_text("[1, 2]")
    with pytest.raises(DeductionFileError, match="list.json: not a JSON object"):
        load_deduction(listed)


def test_matches_round_trip_and_a_version_1_document_reads_without_them(labelled):
    result = labelled[1]
    assert result.matches  # the precedence needs them
    back = deduction_from_json(deduction_to_json(result))
    assert back.matches == result.matches and back.precedence == result.precedence
    old = deduction_to_dict(result)
    old["version"] = 1
    del old["matches"]
    assert deduction_from_dict(old).matches == ()
    broken = deduction_to_dict(result)
    broken["matches"][0] = broken["matches"][0][:-1]
    with pytest.raises(DeductionFileError, match=r"matches\[0\]"):
        deduction_from_dict(broken)

