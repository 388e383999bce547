"""Threads and interrupts: a shared reasoner stays correct, an interrupted probe leaves no trace.

The kitchen with the PR2 (torso up), as in ``tests/scenarios/test_robot_kitchen.py``. Threads:
concurrent resolutions with ``(reachable-by pr2)`` give exactly the sequential results (each
call has its own seed) and leave the robot where it was; a reader thread never sees the robot
at a probe pose. Interrupts: ``SIGINT`` is raised at every line the world's code executes during
a probe (a tracing hook, deterministic), and a pybullet call of the clean-up is made to raise
``KeyboardInterrupt``; afterwards the interrupt has propagated and the robot's base, joints and
every object's pose are exactly as before.
"""

from __future__ import annotations

import os
import signal
import sys
import threading

import pytest
from designator_gen import world_state

import spatial_designators.world as world_package
from spatial_designators import SpatialReasoner
from spatial_designators.errors import InvalidInputError
from spatial_designators.world import RobotModel, load_scene
from spatial_designators.world.interrupts import deferred_interrupts, finish, restoring

SCENE = {
    "environment": "kitchen",
    "robot": {"type": "pr2", "base": [0.5, 0.0, 0.0], "torso_height_m": 0.31},
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-0.85, 1.72]},
        {"name": "cup-1", "type": "cup", "position": [-1.2, 2.3]},
    ],
}
DESIGNATORS = (
    "((right-of plate-1) (near plate-1) (for fork-1) (reachable-by pr2))",
    "((left-of plate-1) (near plate-1) (for fork-1) (reachable-by pr2))",
    "((on kitchen_island_surface) (for fork-1) (reachable-by pr2))",
    # plate-1 is 0.18 m from the island's back edge: "in front of" it (towards a viewer at
    # that edge) leaves no room inside the 60 deg cone since issue 14; behind it does
    "((behind plate-1) (near plate-1) (for knife-1) (reachable-by pr2))",
)
THREADS, CALLS = 4, 6
PROBE_BASE = (1.0, 0.5, 0.3)
PROBE_JOINTS = {"torso_lift_joint": 0.1, "r_shoulder_pan_joint": -0.5}
WORLD_DIR = os.path.dirname(world_package.__file__)


@pytest.fixture(scope="module")
def world():
    with load_scene(SCENE, visual_shapes=False) as w:
        w.attach("cup-1", "r_gripper_tool_frame")  # a held object follows every probe
        yield w


def _state(world):
    poses = {n: world.object_pose(n) for n in world.object_names}
    if world.robot is None:
        return None, None, poses, {}
    return world.robot_base_pose, world.joint_positions(), poses, dict(world.attachments)


# --- threads ---------------------------------------------------------------------------------


@pytest.fixture
def busy_switching():
    """Let threads switch every 10 us (default 5 ms) so that they interleave inside probes."""
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)
    yield
    sys.setswitchinterval(interval)


def _calls():
    return [(t, j) for t in range(THREADS) for j in range(CALLS)]


def _resolve(reasoner, t, j):
    return reasoner.resolve(DESIGNATORS[t], seed=1000 * t + j).solutions


def test_concurrent_reachable_by_resolutions_equal_the_sequential_ones(world, busy_switching):
    """4 threads x 6 resolutions on one reasoner: same solutions as one after the other.

    Each call has its own seed, so its result depends neither on the order nor on the other
    threads; the robot (base and every joint) and the objects end exactly where they were.
    """
    before = _state(world)
    reasoner = SpatialReasoner(world, seed=0)
    sequential = {(t, j): _resolve(reasoner, t, j) for t, j in reversed(_calls())}
    assert _state(world) == before
    assert all(sequential.values())

    concurrent: dict[tuple[int, int], object] = {}
    errors: list[BaseException] = []
    start = threading.Barrier(THREADS)

    def work(t):
        try:
            start.wait()
            for j in range(CALLS):
                concurrent[(t, j)] = _resolve(reasoner, t, j)
        except BaseException as e:  # reported below with the thread's traceback
            errors.append(e)

    threads = [threading.Thread(target=work, args=(t,)) for t in range(THREADS)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors, errors
    assert _state(world) == before
    assert concurrent == sequential


def test_seed_is_validated(world):
    reasoner = SpatialReasoner(world, seed=0)
    for bad in (-1, 1.5, True, "3"):
        with pytest.raises(InvalidInputError, match="seed"):
            reasoner.resolve(DESIGNATORS[0], seed=bad)


def test_a_reader_thread_never_sees_a_probe_pose(world, busy_switching):
    """While one thread probes 200 base poses, another reads base and joints: never a probe's."""
    before = _state(world)
    done = threading.Event()
    seen: list[tuple] = []

    def probe():
        try:
            for i in range(200):
                world.robot_collisions(base=(1.0, 0.5, 0.01 * i), joint_positions=PROBE_JOINTS)
        finally:
            done.set()

    thread = threading.Thread(target=probe)
    thread.start()
    while not done.is_set():
        seen.append((world.robot_base_pose, world.joint_positions()))
    thread.join()
    assert seen
    assert all(s == before[:2] for s in seen)
    assert _state(world) == before


# --- interrupts ------------------------------------------------------------------------------


def _sigint_at_line(k):
    """A tracer raising SIGINT at the ``k``-th line the world package (minus collisions) runs."""
    count = 0

    def local(frame, event, arg):
        nonlocal count
        if event == "line":
            if count == k:
                signal.raise_signal(signal.SIGINT)
            count += 1
        return local

    def tracer(frame, event, arg):
        path = frame.f_code.co_filename
        if path.startswith(WORLD_DIR) and not path.endswith("collisions.py"):
            return local
        return None

    return tracer, lambda: count


def _interrupt_everywhere(world, call, stride=1, change=None):
    """Run ``call`` once per line it executes, SIGINT at that line; check it is never split.

    A probe (``change`` None) must leave the world exactly as it was, down to pybullet's
    poses. A world-changing ``call`` (after ``change()`` prepared the world each time) must
    be done wholly or not at all.
    """
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    if change is not None:
        change()
    tracer, executed = _sigint_at_line(-1)
    sys.settrace(tracer)
    try:
        call()
    finally:
        sys.settrace(None)
    done = (_state(world), world_state(world))
    lines = executed()
    assert lines > 10
    undone = done
    if change is not None:
        change()
        undone = (_state(world), world_state(world))
        call()
    for k in range(0, lines, stride):
        if change is not None:
            change()
        tracer, _ = _sigint_at_line(k)
        with pytest.raises(KeyboardInterrupt):  # the interrupt is delivered, never lost
            sys.settrace(tracer)
            try:
                call()
            finally:
                sys.settrace(None)
        now = (_state(world), world_state(world))
        assert now in (done, undone), f"split by an interrupt at line {k} of {lines}"
        if now != done:  # interrupted before it began: finish it for the next round
            call()
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_sigint_anywhere_in_robot_collisions_leaves_the_robot_in_place(world):
    """SIGINT at each of the ~600 lines of a probe: KeyboardInterrupt, robot and cup unmoved."""
    _interrupt_everywhere(
        world, lambda: world.robot_collisions(base=PROBE_BASE, joint_positions=PROBE_JOINTS)
    )


def test_sigint_anywhere_in_a_contact_probe_leaves_the_object_in_place(world):
    plate = world.object_pose("plate-1")
    probe = type(plate)((plate.x + 0.3, plate.y, plate.z), plate.orientation)
    _interrupt_everywhere(world, lambda: world.contacts("plate-1", probe))


def test_sigint_anywhere_in_settle_leaves_the_world_whole():
    """The physics check restores its snapshot whatever line the interrupt lands on."""
    scene = {"environment": "kitchen", "objects": SCENE["objects"]}
    with load_scene(scene, visual_shapes=False) as world:
        _interrupt_everywhere(world, lambda: world.settle(["plate-1"], duration_s=0.02))


def test_sigint_anywhere_in_restore_gives_the_whole_snapshot(world):
    """Restoring a snapshot (a body to remove, an object to put back) is never left half-done."""
    snap = world.snapshot()
    plate = world.object_pose("plate-1")

    def change():
        world.move_object("plate-1", (plate.x + 0.2, plate.y))
        world.add_object("extra", "cup", (-1.0, 2.0))

    _interrupt_everywhere(world, lambda: world.restore(snap), change=change)
    assert world.object_pose("plate-1") == plate and "extra" not in world.object_names


def test_sigint_anywhere_in_set_robot_base_moves_it_wholly_or_not_at_all(world):
    home = world.robot_base

    def change():
        world.set_robot_base(home)

    _interrupt_everywhere(world, lambda: world.set_robot_base(PROBE_BASE), change=change)
    world.set_robot_base(home)


def test_keyboard_interrupt_raised_inside_the_clean_up_is_survived(world, monkeypatch):
    """The clean-up's joint reset raises KeyboardInterrupt once: it is retried, then raised."""
    before = _state(world)
    original = RobotModel.reset_joints
    calls = 0

    def flaky(self, client, positions):
        nonlocal calls
        calls += 1
        if calls == 2:  # 1: the probe's own joint change; 2: the clean-up's reset
            raise KeyboardInterrupt
        original(self, client, positions)

    monkeypatch.setattr(RobotModel, "reset_joints", flaky)
    with pytest.raises(KeyboardInterrupt):
        world.robot_collisions(base=PROBE_BASE, joint_positions=PROBE_JOINTS)
    assert calls == 3
    assert _state(world) == before


def test_deferred_interrupts_deliver_one_sigint_after_the_block():
    log = []
    with pytest.raises(KeyboardInterrupt), deferred_interrupts() as deferral:
        signal.raise_signal(signal.SIGINT)
        signal.raise_signal(signal.SIGINT)
        log.append(deferral.interrupted)
        with deferred_interrupts() as inner:  # nested: the same deferral
            log.append(inner is deferral)
        log.append("end of block")
    assert log == [True, True, "end of block"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_deferral_is_a_no_op_outside_the_main_thread():
    seen = []

    def work():
        with deferred_interrupts() as deferral:
            seen.append((deferral.interrupted, signal.getsignal(signal.SIGINT)))

    thread = threading.Thread(target=work)
    thread.start()
    thread.join()
    assert seen == [(False, signal.default_int_handler)]


def test_restoring_runs_the_clean_up_after_a_failing_block():
    state = {"moved": False}

    def put_back():
        state["moved"] = False

    with pytest.raises(RuntimeError), restoring(put_back):
        state["moved"] = True
        raise RuntimeError("probe failed")
    assert state == {"moved": False}


def test_finish_retries_a_bounded_number_of_times():
    attempts = []

    def always_fails():
        attempts.append(1)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        finish(always_fails, attempts=3)
    assert len(attempts) == 3
