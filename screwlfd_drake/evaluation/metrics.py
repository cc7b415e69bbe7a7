"""Segmentation metrics: boundary F1 at a time tolerance, variation of information,
segment count error.

Boundaries are sample indices where a segment starts; times come from the
demonstration's `t`. Boundary F1 matches predicted to true boundaries one to
one (greedily, closest pairs first) when they are within the tolerance in
seconds; precision = matches / predicted, recall = matches / true. The start
of the first contact segment is given to every method (it is the contact
onset, or a first motion after a press), so `score_segmentation` scores the
transitions: every boundary but the first, of both lists.
"""

from dataclasses import dataclass

import numpy as np


@dataclass
class BoundaryMatch:
    true_positives: int
    num_predicted: int
    num_true: int

    @property
    def precision(self):
        return self.true_positives / self.num_predicted if self.num_predicted else 1.0

    @property
    def recall(self):
        return self.true_positives / self.num_true if self.num_true else 1.0

    @property
    def f1(self):
        if self.num_predicted == 0 and self.num_true == 0:
            return 1.0
        denom = self.num_predicted + self.num_true
        return 2.0 * self.true_positives / denom

    def __add__(self, other):
        return BoundaryMatch(self.true_positives + other.true_positives,
                             self.num_predicted + other.num_predicted,
                             self.num_true + other.num_true)


def match_boundaries(predicted, true, t, tolerance_s):
    """One-to-one matching of boundary samples within tolerance_s seconds."""
    t = np.asarray(t, dtype=float)
    pt = t[np.asarray(predicted, dtype=int)] if len(predicted) else np.zeros(0)
    tt = t[np.asarray(true, dtype=int)] if len(true) else np.zeros(0)
    pairs = sorted((abs(a - b), i, j) for i, a in enumerate(pt) for j, b in enumerate(tt)
                   if abs(a - b) <= tolerance_s + 1e-12)
    used_p, used_t, tp = set(), set(), 0
    for _, i, j in pairs:
        if i not in used_p and j not in used_t:
            used_p.add(i)
            used_t.add(j)
            tp += 1
    return BoundaryMatch(tp, len(pt), len(tt))


def boundary_f1(predicted, true, t, tolerance_s):
    """Boundary F1 of predicted vs true boundary samples at a tolerance in seconds."""
    return match_boundaries(predicted, true, t, tolerance_s).f1


def labels_from_segments(segments, start, end):
    """Per-sample segment label over [start, end); samples outside any segment get -1."""
    labels = np.full(end - start, -1, dtype=int)
    for k, (a, b) in enumerate(segments):
        a, b = max(a, start), min(b, end)
        if b > a:
            labels[a - start:b - start] = k
    return labels


def labels_from_boundaries(boundaries, start, end):
    """Labels over [start, end) from segment start samples (segment k from b_k to b_{k+1})."""
    b = np.asarray(sorted(boundaries), dtype=int)
    idx = np.arange(start, end)
    return np.searchsorted(b, idx, side="right") - 1


def variation_of_information(labels_a, labels_b):
    """VI(A, B) = H(A|B) + H(B|A) in nats (Meila 2003), of two labelings."""
    a = np.asarray(labels_a)
    b = np.asarray(labels_b)
    if len(a) != len(b):
        raise ValueError("labelings differ in length")
    if len(a) == 0:
        return 0.0
    _, ai = np.unique(a, return_inverse=True)
    _, bi = np.unique(b, return_inverse=True)
    joint = np.zeros((ai.max() + 1, bi.max() + 1))
    np.add.at(joint, (ai, bi), 1.0)
    joint /= len(a)
    pa = joint.sum(axis=1)
    pb = joint.sum(axis=0)
    nz = joint > 0
    outer = np.outer(pa, pb)
    mutual = float(np.sum(joint[nz] * np.log(joint[nz] / outer[nz])))
    ha = -float(np.sum(pa[pa > 0] * np.log(pa[pa > 0])))
    hb = -float(np.sum(pb[pb > 0] * np.log(pb[pb > 0])))
    return max(0.0, ha + hb - 2.0 * mutual)


def count_error(num_predicted, num_true):
    """|predicted segment count - true segment count|."""
    return abs(int(num_predicted) - int(num_true))


def transitions(boundaries):
    """Segment starts but the first: the transitions between contact segments."""
    return [int(b) for b in sorted(boundaries)[1:]]


@dataclass
class SegmentationScores:
    f1: dict            # tolerance_s -> F1
    vi: float
    count_error: int
    matches: dict       # tolerance_s -> BoundaryMatch (for pooling over demonstrations)


def score_segmentation(segments, true_boundaries, t, contact, tolerances_s=(0.2, 0.5, 0.8)):
    """All metrics of predicted segments against true segment starts.

    segments: [(start, end)] over the contact phase; true_boundaries: sample
    indices where each true contact segment starts; contact: (onset, end).
    Boundary F1 scores the transitions (all starts but the first); VI is
    over the contact-phase samples, with the first segment of each labeling
    reaching back to the onset.
    """
    onset, end = int(contact[0]), int(contact[1])
    pred = transitions([a for a, _ in segments])
    true = transitions(true_boundaries)
    matches = {tol: match_boundaries(pred, true, t, tol) for tol in tolerances_s}
    la = labels_from_boundaries([onset] + pred, onset, end)
    lb = labels_from_boundaries([onset] + true, onset, end)
    return SegmentationScores(f1={k: m.f1 for k, m in matches.items()},
                              vi=variation_of_information(la, lb),
                              count_error=count_error(len(pred) + 1, len(true) + 1),
                              matches=matches)
