"""Tests of the clfnav Python module: the same claims as the C++ tests, seen
from Python (law, rollouts, maps as numpy, planner, simulator, pictures)."""
import math
import os
import pathlib
import runpy

import numpy as np
import pytest

import clfnav

SOURCE = pathlib.Path(os.environ.get("CLFNAV_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


def test_law_walks_straight_at_a_target_ahead_and_stops_at_it():
    vx, vy, w = clfnav.clf_command((0.0, 0.0, 0.0), (4.0, 0.0))
    assert vx > 0.0 and abs(vy) < 1e-12 and abs(w) < 1e-12
    assert clfnav.clf_command((1.0, 2.0, 0.3), (1.0, 2.0)) == (0.0, 0.0, 0.0)
    r, delta = clfnav.polar_state((0.0, 0.0, 0.0), (0.0, 2.0))
    assert r == pytest.approx(2.0) and delta == pytest.approx(math.pi / 2)


def test_lyapunov_decreases_along_every_rollout():
    rng = np.random.default_rng(4)
    for _ in range(50):
        start = (*rng.uniform(-5, 5, 2), rng.uniform(-math.pi, math.pi))
        target = tuple(rng.uniform(-5, 5, 2))
        samples, end = clfnav.rollout(start, target)
        assert end == "reached_target"
        ell = [clfnav.lyapunov(tuple(row[1:4]), target) for row in samples]
        assert all(b <= a + 1e-9 for a, b in zip(ell, ell[1:]))


def test_bad_parameters_raise_value_errors_naming_the_field():
    p = clfnav.ClfParams()
    p.alpha = -1.0
    with pytest.raises(ValueError, match="alpha"):
        clfnav.clf_command((0, 0, 0), (1, 1), p)


SECTION_CLASSES = {
    "clf": ["ClfParams"], "robot": ["RobotParams", "AlipParams"], "map": ["LocalMapParams"],
    "planner": ["PlannerParams"], "system": ["SystemParams"], "reactive": ["ReactiveParams"],
    "global": ["GlobalParams"], "subgoal": ["SubgoalParams"], "branches": ["BranchParams"],
    "tracking": ["TrackingParams"], "track_filter": ["TrackFilterParams"],
}


def test_every_scenario_parameter_is_an_attribute_of_its_params_class():
    names = clfnav.parameter_names()
    assert len(names) > 120
    for name in names:
        section, key = name.split(".")
        owners = [c for c in SECTION_CLASSES[section] if hasattr(getattr(clfnav, c)(), key)]
        assert len(owners) == 1, name
    p = clfnav.PlannerParams()
    p.kappa = 1.25
    p.metric = "lyapunov"
    assert (p.kappa, p.metric) == (1.25, "lyapunov")
    assert "(0, 20]" in clfnav.PlannerParams.kappa.__doc__
    with pytest.raises(ValueError, match="is not arc_length or lyapunov"):
        p.metric = "euclid"
    with pytest.raises(TypeError, match="kappa"):
        p.kappa = "long"
    p.kappa = -1.0
    with pytest.raises(ValueError, match="planner.kappa = -1"):
        p.validate()
    assert "barrier_rate=2" in repr(clfnav.ReactiveParams())


def box_world():
    elevation = np.zeros((120, 160), dtype=np.float32)  # 8 x 6 m at 0.05 m
    obstacle = np.zeros_like(elevation)
    obstacle[40:80, 70:90] = 1.0  # a box in the middle
    return clfnav.GridMap(elevation, 0.05, (0.0, 0.0), obstacle)


def test_grid_and_local_map_layers_are_numpy_arrays():
    world = box_world()
    assert world.shape == (120, 160)
    local = clfnav.LocalMap(world, (4.0, 3.0, 0.0), side=6.0)
    clearance = local.clearance
    assert clearance.shape == (120, 120) and clearance.dtype == np.float32
    assert not local.is_free((4.0, 3.0), 0.2)  # inside the box
    assert local.is_free((1.5, 1.0), 0.2)
    assert np.nanmin(clearance) == 0.0  # the box's cells


def test_planner_finds_the_same_collision_free_plan_for_the_same_seed(tmp_path):
    world = box_world()
    local = clfnav.LocalMap(world, (4.0, 3.0, 0.0), side=7.5)
    planner = clfnav.Planner()
    plan = planner.plan(local, (1.0, 3.0, 0.0), (7.0, 3.2), seed=3, iterations=1500)
    assert plan.status == "exact", plan.reason
    traj = plan.trajectory
    assert traj.shape[1] == 3 and len(traj) > 10
    assert all(local.is_free((x, y), 0.2) for x, y, _ in traj)
    again = clfnav.Planner().plan(local, (1.0, 3.0, 0.0), (7.0, 3.2), seed=3, iterations=1500)
    assert again.cost == plan.cost
    assert len(planner.tree_edges()) == plan.tree_size - 1
    png = tmp_path / "plan.png"
    clfnav.save_plan_png(str(png), local, planner, plan, "box")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulator_runs_a_scenario_file():
    out = clfnav.simulate(str(SOURCE / "scenarios" / "turtlebot3_world.yaml"))
    assert out["status"] == "completed", out["reason"]
    assert out["collisions"] == 0
    # The run record, with summary.json's keys (docs/run_record.md).
    assert out["mode"] == "lockstep"
    assert out["time_s"] > 0 and "sim_time_s" not in out
    assert out["planner_cycles"] > 0 and out["reactive_jitter_us"] is None
    assert out["trajectory"].shape[1] == 3
    with pytest.raises(ValueError):
        clfnav.simulate(str(SOURCE / "scenarios" / "turtlebot3_world.yaml"), overrides=["nonsense"])


def test_the_example_runs(tmp_path, monkeypatch):
    monkeypatch.setenv("CLFNAV_EXAMPLE_OUT", str(tmp_path))
    runpy.run_path(str(SOURCE / "examples" / "plan_on_map.py"), run_name="__main__")
    assert (tmp_path / "plan_on_map.png").exists()
    assert capsys_output_ok(tmp_path)


def capsys_output_ok(path):
    return (path / "plan_on_map.png").stat().st_size > 10000
