"""Policies written in Python run in the C++ episode loop and the flatten8 suite."""

import json

import pytest

import clothbench as cb


class PythonSingleArm:
    """Decides as the built-in single-arm pull, through Python: each observation crosses into
    Python and the decision (actions, halt, details) crosses back."""

    name = "python-single-arm"

    def __init__(self):
        self.inner = cb.SingleArmPullPolicy()
        self.calls = 0

    def reset(self):
        self.inner.reset()

    def decide(self, obs):
        self.calls += 1
        assert obs.frame.depth.shape == (480, 640)
        d = self.inner.decide(obs)
        # rebuilt field by field, so that nothing of the C++ object passes through unseen
        return cb.Decision(actions=list(d.actions), halt=d.halt, why=d.why, kind=d.kind,
                           observe_next=d.observe_next, stop_on_refusal=d.stop_on_refusal,
                           details=d.details)


def _records(run_dir):
    out = {}
    with open(run_dir / "trials.jsonl") as f:
        for line in f:
            r = cb.without_timings(json.loads(line))
            r.pop("policy")
            out[r["trial_id"]] = r
    return out


def test_python_policy_gives_the_built_in_records(tmp_path):
    common = dict(only=["exp1", "exp2"], methods=["geometry"], max_iterations=1,
                  write_strips=False, write_report=False)
    seen = []
    built = cb.run_suite("flatten8", str(tmp_path / "built_in"), **common)
    python = cb.run_suite("flatten8", str(tmp_path / "python"), policy=PythonSingleArm,
                          progress=lambda *a: seen.append(a), **common)
    assert built["run"] == python["run"] == 2 and built["failed"] == python["failed"] == 0
    assert [s[:2] for s in seen] == [(1, 2), (2, 2)]
    a, b = _records(tmp_path / "built_in"), _records(tmp_path / "python")
    assert sorted(a) == sorted(b) == ["exp1/geometry", "exp2/geometry"]
    for trial in a:
        assert a[trial] == b[trial], trial
        assert a[trial]["iterations"][0]["actions"][0]["kind"] == "pull"
    line = (tmp_path / "python" / "trials.jsonl").read_text().splitlines()[0]
    assert json.loads(line)["policy"] == "python-single-arm"


class NudgedSingleArm(PythonSingleArm):
    """The built-in decision with the pull 1 mm longer: the comparison above must see it."""

    def decide(self, obs):
        d = super().decide(obs)
        actions = list(d.actions)
        for a in actions:
            a.displacement = a.displacement + [0.001, 0.0]
        return cb.Decision(actions=actions, kind=d.kind, why=d.why, details=d.details)


def test_a_different_decision_gives_different_records(tmp_path):
    common = dict(only=["exp1"], methods=["geometry"], max_iterations=1, write_strips=False,
                  write_report=False)
    cb.run_suite("flatten8", str(tmp_path / "built_in"), **common)
    cb.run_suite("flatten8", str(tmp_path / "nudged"), policy=NudgedSingleArm, **common)
    a = _records(tmp_path / "built_in")["exp1/geometry"]
    b = _records(tmp_path / "nudged")["exp1/geometry"]
    pa, pb = (r["iterations"][0]["actions"][0]["params"]["displacement"] for r in (a, b))
    assert pb[0] == pytest.approx(pa[0] + 0.001) and pb[1] == pa[1]
    assert a["iterations"][1]["referee"] != b["iterations"][1]["referee"]


def test_one_policy_object_needs_one_thread(tmp_path):
    with pytest.raises(ValueError, match="threads"):
        cb.run_suite("flatten8", str(tmp_path), policy=PythonSingleArm(), jobs=2)


class Halter:
    def decide(self, obs):
        return cb.Decision(halt="no_action", why="a policy that never acts: %d wrinkles"
                           % len(obs.parse.wrinkles))


def test_run_episode_with_a_python_policy(exp1_spec):
    rec = cb.run_episode(cb.make_cell(exp1_spec), Halter(), max_iterations=3)
    assert rec["policy"] == "Halter" and rec["halt"] == "no_action"
    assert rec["halt_why"].startswith("a policy that never acts")
    assert rec["iterations"][0]["referee"]["coverage"] > 0


class Broken:
    name = "broken"

    def decide(self, obs):
        raise ZeroDivisionError("no idea what to do")


class WrongReturn:
    def decide(self, obs):
        return 42


def test_errors_in_a_python_policy(exp1_spec, tmp_path):
    with pytest.raises(cb.Error, match="python policy 'broken': decide: .*no idea what to do"):
        cb.run_episode(cb.make_cell(exp1_spec), Broken())
    with pytest.raises(cb.Error, match="returned int; expected a Decision"):
        cb.run_episode(cb.make_cell(exp1_spec), WrongReturn())
    with pytest.raises(TypeError, match="decide"):
        cb.run_episode(cb.make_cell(exp1_spec), object())
    # in a suite the trial fails with the message and the run goes on
    s = cb.run_suite("flatten8", str(tmp_path), policy=Broken, only=["exp1"],
                     methods=["geometry"], write_strips=False, write_report=False)
    assert s["failed"] == 1
    rec = json.loads((tmp_path / "trials.jsonl").read_text())
    assert rec["status"] == "failed" and "no idea what to do" in rec["failure"]


class PythonDualArm:
    """The built-in dual-arm policy's decisions (thesis 4.5.2) through Python, judge included
    (it keeps state across decisions through the outcomes)."""

    def __init__(self, mode):
        self.inner = cb.DualArmFlatteningPolicy(mode)
        self.name = "python-" + self.inner.name

    def reset(self):
        self.inner.reset()

    def decide(self, obs):
        assert obs.has_robot_model and len(obs.robot.joints) == 2
        d = self.inner.decide(obs)
        return cb.Decision(actions=list(d.actions), halt=d.halt, why=d.why, kind=d.kind,
                           observe_next=d.observe_next, stop_on_refusal=d.stop_on_refusal,
                           details=d.details)

    def judge(self, outcomes):
        return self.inner.judge(outcomes)


def test_python_policy_gives_the_built_in_records_in_the_dual_arm_suite(tmp_path):
    common = dict(only=["exp1"], modes=["dual"], repeats=1, max_iterations=1,
                  write_strips=False, write_report=False)
    built = cb.run_suite("benchmark8", str(tmp_path / "built_in"), **common)
    python = cb.run_suite("benchmark8", str(tmp_path / "python"), policy=PythonDualArm,
                          **common)
    assert built["run"] == python["run"] == 1 and built["failed"] == python["failed"] == 0
    a, b = _records(tmp_path / "built_in"), _records(tmp_path / "python")
    assert sorted(a) == sorted(b) and len(a) == 1
    for trial in a:
        assert a[trial] == b[trial], trial
        assert a[trial]["iterations"][0]["actions"][0]["kind"] == "robot_motion"
    line = (tmp_path / "python" / "trials.jsonl").read_text().splitlines()[0]
    assert json.loads(line)["policy"] == "python-dual-arm"
