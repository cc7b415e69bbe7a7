import numpy as np
import pytest

from screwlfd_drake.evaluation.metrics import (boundary_f1, count_error, labels_from_boundaries,
                                    match_boundaries, score_segmentation,
                                    variation_of_information)

T = np.arange(10000) / 1000.0


def test_boundary_f1_within_tolerance_one_to_one():
    assert boundary_f1([1000, 5000], [1100, 5150], T, 0.2) == 1.0
    assert boundary_f1([1000, 5000], [1100, 5300], T, 0.2) == 0.5
    # Two predictions near one true boundary: only one matches.
    m = match_boundaries([1000, 1050], [1020], T, 0.2)
    assert (m.true_positives, m.precision, m.recall) == (1, 0.5, 1.0)
    assert boundary_f1([], [], T, 0.2) == 1.0
    assert boundary_f1([1000], [], T, 0.2) == 0.0


def test_pooled_matches_add_up():
    a = match_boundaries([1000], [1000], T, 0.2)
    b = match_boundaries([3000], [4000], T, 0.2)
    tot = a + b
    assert (tot.true_positives, tot.num_predicted, tot.num_true) == (1, 2, 2)
    assert tot.f1 == 0.5


def test_variation_of_information():
    a = labels_from_boundaries([0, 50], 0, 100)
    assert variation_of_information(a, a) == 0.0
    b = labels_from_boundaries([0], 0, 100)
    # One segment vs two equal halves: VI = H(A) = log 2.
    assert variation_of_information(a, b) == pytest.approx(np.log(2))
    assert variation_of_information(a, b) == pytest.approx(variation_of_information(b, a))
    c = labels_from_boundaries([0, 25, 50, 75], 0, 100)
    assert variation_of_information(a, c) == pytest.approx(np.log(2))


def test_count_error():
    assert count_error(3, 5) == 2 and count_error(4, 4) == 0


def test_score_segmentation_scores_transitions():
    segments = [(1000, 3000), (3000, 6000), (6000, 9000)]
    sc = score_segmentation(segments, [1200, 3100, 6400], T, (1000, 9000))
    assert sc.f1[0.2] == 0.5 and sc.f1[0.5] == 1.0
    assert sc.count_error == 0
    assert sc.vi > 0
    perfect = score_segmentation(segments, [1000, 3000, 6000], T, (1000, 9000))
    assert perfect.f1 == {0.2: 1.0, 0.5: 1.0, 0.8: 1.0} and perfect.vi == 0.0
