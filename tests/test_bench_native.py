"""The native bench's owner of a perf sample, on hand-written `perf script` stacks."""

from screwlfd_drake.bench import native

LIB = "/x/site-packages/pydrake/lib/libdrake.so"
FRAMEWORK = "/x/site-packages/pydrake/systems/framework.so"
PY = "/x/lib/libpython3.11.so.1.0"
ADVANCE = ("drake::systems::Simulator<double>::AdvanceTo", LIB)


def _script(*stacks):
    return "\n\n".join("123 \n" + "\n".join(f"\t  {k:x} {sym} ({dso})" for k, (sym, dso)
                                            in enumerate(stack)) for stack in stacks) + "\n"


def test_each_owner_is_the_first_found_from_the_sampled_frame():
    sap = [("malloc", "/lib/libc.so.6"),
           ("drake::multibody::internal::SapDriver<double>::CalcSapSolverResults", LIB), ADVANCE]
    ik_plant = [("drake::multibody::internal::MultibodyTree<double>::CalcJacobian", LIB),
                ("drake::multibody::DoDifferentialInverseKinematics", LIB), ADVANCE]
    # A Python output pulled by the plant's input: the Python code's, not the plant's.
    python = [("_PyEval_EvalFrameDefault", PY), ("[unknown]", FRAMEWORK),
              ("drake::systems::ValueProducer::Calc", LIB),
              ("drake::multibody::MultibodyPlant<double>::EvalDesiredStateInput", LIB), ADVANCE]
    # DiffIK pulling the admittance's pose: Python, though DiffIK is below it.
    pulled = [("[unknown]", FRAMEWORK), ("drake::multibody::DoDifferentialInverseKinematics", LIB),
              ADVANCE]
    # Template arguments name other owners' types; the function's own name decides.
    framework = [("std::_Function_handler<void (drake::multibody::Foo const&)>::_M_invoke", LIB),
                 ("drake::systems::DependencyTracker::NotifySubscribers", LIB), ADVANCE]
    outside = [("drake::multibody::internal::SapDriver<double>::X", LIB)]
    owners, leaves = native.classify(_script(sap, ik_plant, python, pulled, framework, outside))
    assert owners == {"plant": 1, "DiffIK": 1, "Python": 1, "bindings": 1, "framework": 1}
    assert leaves["plant: malloc"] == 1


def test_rows_give_shares_and_microseconds_per_step():
    owners = {"plant": 150, "Python": 50}
    from collections import Counter
    rows = dict(native.rows_of("peg forward", Counter(owners), Counter({"plant: x": 150}), 1.0))
    # 200 samples at 199 Hz over 1000 steps: 1005 us per step.
    assert rows["peg forward: samples inside AdvanceTo"].startswith("200 (1.0 s of CPU")
    assert rows["peg forward:   plant"] == "75.0 % (754 us per step)"


def test_without_perf_the_section_says_why(monkeypatch):
    monkeypatch.setattr(native.shutil, "which", lambda name: None)
    [(label, value)] = native.run(quick=True)
    assert value.startswith("skipped: `perf` is not installed")


def test_a_perf_that_refuses_is_reported_not_raised(monkeypatch):
    monkeypatch.setattr(native, "unavailable", lambda: None)

    def refuse(*args, **kwargs):
        raise RuntimeError("perf record failed: Permission denied")
    monkeypatch.setattr(native, "profile", refuse)
    rows = dict(native.run(quick=True))
    assert rows["peg forward"] == "skipped: perf record failed: Permission denied"
