"""The segmentation evaluation: scores, the summary table, CSV and plot."""

import csv
import io
import shutil

import numpy as np
import pytest

from screwlfd_drake.evaluation import segmentation as ev
from screwlfd_drake.errors import UserError


def fake(method, task, seed, f1, vi, cnt):
    return ev.DemoScore(method=method, task=task, seed=seed, num_true=2, num_predicted=2 + cnt,
                        f1_02=f1, f1_05=f1, f1_08=f1, vi=vi, count_error=cnt, seconds=0.1)


@pytest.fixture(scope="module")
def two_demos():
    """All four methods on two small bundled demonstrations, end to end."""
    seen = []
    scores = ev.evaluate(["ours", "hgs", "kts", "awe"], ["peg", "lock"], [0],
                         progress=lambda done, total, s: seen.append((done, total)))
    return scores, seen


def test_evaluate_scores_every_method_on_every_demo(two_demos):
    scores, seen = two_demos
    assert [(s.task, s.method) for s in scores] == [
        (t, m) for t in ("peg", "lock") for m in ("ours", "hgs", "kts", "awe")]
    assert seen == [(i, 8) for i in range(1, 9)]
    for s in scores:
        assert 0.0 <= s.f1_02 <= s.f1_05 <= s.f1_08 <= 1.0  # a looser tolerance never scores less
        assert s.vi >= 0.0
        assert s.count_error == abs(s.num_predicted - s.num_true)
    # The bundled peg demo is one insertion, the lock demo an insertion and a turn.
    assert {s.num_true for s in scores if s.task == "peg"} == {1}
    assert {s.num_true for s in scores if s.task == "lock"} == {2}


def test_score_of_a_perfect_segmentation():
    demo = ev.load_task_demo("lock", 0)

    def truth(d):
        from screwlfd_drake.demonstrations.editing import contact_phase
        from screwlfd_drake.learning.segmentation import Segmentation

        onset, end = contact_phase(d)
        b = [int(x) for x in d.boundaries] + [end]
        return Segmentation(segments=list(zip(b[:-1], b[1:])), contact=(onset, end))

    s = ev.score_demo(truth, demo, "truth", "lock", 0)
    assert (s.f1_02, s.f1_05, s.f1_08, s.vi, s.count_error) == (1.0, 1.0, 1.0, 0.0, 0)


def test_summary_is_population_mean_and_std():
    scores = [fake("a", "peg", 0, 1.0, 0.0, 0), fake("a", "peg", 1, 0.0, 1.0, 1),
              fake("a", "lock", 0, 0.5, 0.5, 0), fake("b", "peg", 0, 0.25, 2.0, 3)]
    mean, std, n = ev.summarize(scores, "f1_0.2", "a")
    assert n == 3 and mean == pytest.approx(0.5) and std == pytest.approx(np.std([1.0, 0.0, 0.5]))
    assert ev.summarize(scores, "count_error", "a", "peg")[:2] == pytest.approx((0.5, 0.5))
    assert ev.summarize(scores, "vi", "b", "lock")[2] == 0


def test_markdown_bolds_the_best_of_each_column():
    scores = [fake("a", "peg", 0, 1.0, 0.5, 0), fake("b", "peg", 0, 0.5, 0.1, 2)]
    md = ev.markdown_report(scores, "screwlfd evaluate x.yaml -o r")
    rows = {line.split("|")[1].strip(): line for line in md.splitlines() if line.startswith("| a")
            or line.startswith("| b")}
    assert "**1.00 ± 0.00**" in rows["a"] and "**0.10 ± 0.00**" in rows["b"]
    assert "**0.00 ± 0.00**" in rows["a"]          # the count error of a is the lower
    assert "| Method | F1@.2 | F1@.5 | F1@.8 | VI | Cnt. |" in md
    assert "## peg (1 demonstrations)" in md and "`screwlfd evaluate x.yaml -o r`" in md


def test_csv_has_one_row_per_method_and_demo(two_demos):
    scores, _ = two_demos
    rows = list(csv.DictReader(io.StringIO(ev.csv_text(scores))))
    assert len(rows) == 8
    assert {(r["method"], r["task"], r["seed"]) for r in rows} == {
        (m, t, "0") for m in ("ours", "hgs", "kts", "awe") for t in ("peg", "lock")}
    assert float(rows[0]["f1_02"]) == pytest.approx(scores[0].f1_02, abs=1e-4)


def test_plot_is_a_png(two_demos):
    f = io.BytesIO()
    ev.plot_f1(two_demos[0], f)
    assert f.getvalue()[:8] == b"\x89PNG\r\n\x1a\n"


def test_an_unbundled_seed_is_the_teachers_cached_recording(tmp_path, monkeypatch):
    from screwlfd_drake.teacher.cache import bundled_path, cached_path

    monkeypatch.setenv("SCREWLFD_CACHE_DIR", str(tmp_path))
    path = cached_path("peg", 99)
    path.parent.mkdir(parents=True)
    shutil.copy(bundled_path("peg", 1), path)
    demo = ev.load_task_demo("peg", 99)
    assert demo.num_samples == ev.load_task_demo("peg", 1).num_samples
    score = ev.score_demo(ev.method_function("ours"), demo, "ours", "peg", 99)
    assert "seeds 99 recorded by the simulated teacher" in ev.markdown_report([score])


def test_a_negative_seed_is_a_user_error():
    with pytest.raises(UserError, match="seed must be >= 0"):
        ev.load_task_demo("peg", -1)


def test_synthetic_task_has_ground_truth():
    demo = ev.load_task_demo(ev.SYNTHETIC, 2)
    assert demo.boundaries is not None and len(demo.boundaries) >= 1


def test_hyperparameter_choice_is_best_f1_then_lowest_vi(monkeypatch):
    from screwlfd_drake.demonstrations.editing import contact_phase
    from screwlfd_drake.learning.segmentation import Segmentation

    def shifted(shift):
        """Ground-truth segments with every transition `shift` samples late (< 0: one segment)."""
        def fn(demo):
            onset, end = contact_phase(demo)
            b = [int(x) for x in demo.boundaries]
            b = [b[0]] + ([x + shift for x in b[1:]] if shift >= 0 else []) + [end]
            return Segmentation(segments=list(zip(b[:-1], b[1:])), contact=(onset, end))
        return fn

    monkeypatch.setitem(ev.CANDIDATES, "fake", ("shift", (100, 0, -1)))
    monkeypatch.setattr(ev, "baseline_with", lambda name, v: shifted(v))
    param, rows, chosen = ev.choose_hyperparameters(seeds=[0, 4], names=("fake",))["fake"]
    assert param == "shift" and [r[0] for r in rows] == [100, 0, -1]
    (_, f1_late, vi_late), (_, f1_exact, vi_exact), (_, f1_none, _) = rows
    assert f1_late == f1_exact == 1.0 and vi_exact == 0.0 < vi_late and f1_none < 1.0
    assert chosen == 0  # equal F1@0.5, lower VI
