"""Shared fixtures: scenarios from the presets with overrides; an empty compile cache; a
synthetic roll decay; a ship-like mesh file with a dome below its baseline; one quick study run
shared by the study tests."""
import contextlib
import os
import shutil

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def preset():
    """``preset(name, *overrides)`` -> validated Scenario."""
    from gyrostab.models.config.scenario import load_scenario

    def make(name, *overrides):
        return load_scenario(name, list(overrides))

    return make


@pytest.fixture
def empty_compile_cache(tmp_path, monkeypatch):
    """An empty compile-cache folder of this test (``$GYROSTAB_CACHE``), compiling on, nothing
    loaded or swept in this process yet; skips where no C compiler is found."""
    from gyrostab.models.util import compile_cache as cc

    if shutil.which(os.environ.get("CC", "gcc")) is None:
        pytest.skip("no C compiler")
    monkeypatch.setenv("GYROSTAB_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("GYROSTAB_JIT", "1")
    monkeypatch.setattr(cc, "_LOADED", {})
    monkeypatch.setattr(cc, "_SWEPT", set())
    return tmp_path / "cache"


@pytest.fixture
def synthetic_decay():
    """``decay(b1, b2, inertia, stiffness, phi0, duration, dt) -> (t, phi)``: the free decay of
    ``I phi'' + B1 phi' + B2 phi' |phi'| + C phi = 0`` from rest at ``phi0`` (rad), sampled every
    ``dt`` (s), by scipy's DOP853 at tight tolerances."""
    import numpy as np
    from scipy.integrate import solve_ivp

    def decay(b1, b2, inertia, stiffness, phi0, duration, dt):
        def rhs(_, y):
            return [y[1], -(b1 * y[1] + b2 * y[1] * abs(y[1]) + stiffness * y[0]) / inertia]

        t = np.arange(0.0, duration, dt)
        sol = solve_ivp(rhs, (0.0, duration), [phi0, 0.0], t_eval=t, method="DOP853",
                        rtol=1e-10, atol=1e-12)
        return t, sol.y[0]

    return decay


def stepped_mesh(xs, ys, zs, filled):
    """The closed surface of a union of grid cells: ``filled(i, j, k)`` says whether the cell
    ``[xs[i], xs[i+1]] x [ys[j], ys[j+1]] x [zs[k], zs[k+1]]`` is solid; each face between a
    solid cell and an empty one (or the outside) is two outward triangles on the grid's
    vertices, so the surface is closed and conforming."""
    import numpy as np

    nx, ny, nz = len(xs), len(ys), len(zs)
    grid = [[x, y, z] for x in xs for y in ys for z in zs]

    def vid(i, j, k):
        return (i * ny + j) * nz + k

    def solid(i, j, k):
        return 0 <= i < nx - 1 and 0 <= j < ny - 1 and 0 <= k < nz - 1 and filled(i, j, k)

    faces = []
    for i in range(nx - 1):
        for j in range(ny - 1):
            for k in range(nz - 1):
                if not solid(i, j, k):
                    continue
                for axis in range(3):
                    for side in (0, 1):
                        step = [0, 0, 0]
                        step[axis] = 1 if side else -1
                        if solid(i + step[0], j + step[1], k + step[2]):
                            continue
                        base = [i, j, k]
                        base[axis] += side
                        a, b = [(axis + 1) % 3, (axis + 2) % 3]
                        corners = []
                        for da, db in ((0, 0), (1, 0), (1, 1), (0, 1)):
                            c = list(base)
                            c[a] += da
                            c[b] += db
                            corners.append(vid(*c))
                        if not side:
                            corners = corners[::-1]
                        faces += [corners[:3], [corners[0], corners[2], corners[3]]]
    from gyrostab.models.hull.mesh import MeshHull

    return MeshHull("stepped", np.array(grid), np.array(faces), frame="file")


@pytest.fixture
def dome_ship(tmp_path):
    """An STL file of a ship-like hull in its own frame: a 20 x 4 x 3 m box on its baseline
    z = 0 (x from 0 to 20 m, y from -2 to 2 m) with a 4 x 1 x 1 m sonar dome below the baseline
    at mid-length (x 8 to 12 m, z -1 to 0)."""
    from gyrostab.models.hull.mesh import write_mesh_file

    xs, ys, zs = [0.0, 8.0, 12.0, 20.0], [-2.0, -0.5, 0.5, 2.0], [-1.0, 0.0, 3.0]
    mesh = stepped_mesh(xs, ys, zs, lambda i, j, k: k == 1 or (i == 1 and j == 1))
    return write_mesh_file(mesh, tmp_path / "ship.stl")


class CodesignOnce:
    """The co-design solve (:func:`sizing.dynamic.solve_dynamic`) and its simulated check
    (:func:`sizing.dynamic.verify_in_simulator`) as :mod:`sizing.verified` calls them, each run
    once per distinct input in this process and shared by the tests that need the same one (the
    study of newt-stockholm solves its regular design wave's co-design in every test that runs
    the study). Both are deterministic: a shared answer is the answer a new solve gives, and what
    the tests check, the verdicts and reports built on them, is unchanged."""

    def __init__(self):
        self.solves, self.checks = {}, {}

    def solve_once(self, craft, options, dyn):
        import json

        from gyrostab.sizing.options import DynamicOptions, SizingOptions

        # keyed as solve_dynamic reads its arguments (None: the defaults): the craft's scenario
        # without its name and description, which the solve does not read
        sc = {k: v for k, v in craft.scenario.to_dict().items()
              if k not in ("name", "description")}
        key = (json.dumps(sc, sort_keys=True, default=repr), repr(options or SizingOptions()),
               repr(dyn or DynamicOptions()))
        if key not in self.solves:
            from gyrostab.sizing.dynamic import solve_dynamic

            self.solves[key] = solve_dynamic(craft, options, dyn)
        return self.solves[key]

    def check_once(self, res, craft, periods=5):
        import json

        # the result is kept with its check, so its id is never reused by another result
        key = (id(res), json.dumps(craft.scenario.to_dict(), sort_keys=True, default=repr),
               periods)
        if key not in self.checks:
            from gyrostab.sizing.dynamic import verify_in_simulator

            self.checks[key] = (res, verify_in_simulator(res, craft, periods=periods))
        return dict(self.checks[key][1])

    @contextlib.contextmanager
    def patched(self):
        """:mod:`sizing.verified` calls the shared solve and check inside the block (blocks
        may nest)."""
        from gyrostab.sizing import verified

        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(verified, "solve_dynamic", self.solve_once)
            mp.setattr(verified, "verify_in_simulator", self.check_once)
            yield


_CODESIGN = CodesignOnce()


@pytest.fixture
def shared_codesign():
    """The process's :class:`CodesignOnce`, patched into :mod:`sizing.verified` for the test.
    Tests that share solves this way carry ``xdist_group("quick-study")`` so that one worker
    runs them all."""
    with _CODESIGN.patched():
        yield _CODESIGN


# The tests that read quick_study or share its co-design (shared_codesign) carry
# ``xdist_group("quick-study")`` (``--dist loadgroup``, pyproject.toml): one worker runs them
# all, so the session fixture is built once and the co-design solved once, not on each worker.


@pytest.fixture(scope="session")
def quick_study(tmp_path_factory):
    """``(out, report)``: one ``study --quick`` in this process (one worker), its folder
    ``out`` and the report dict; tests read it, none writes to it (copy the folder first)."""
    from gyrostab.models.config.scenario import load_scenario
    from gyrostab.studies.study import run as study

    out = tmp_path_factory.mktemp("quick-study")
    with _CODESIGN.patched():
        report = study.run_study(load_scenario(study.DEFAULT_SCENARIO), out, workers=1,
                                 quiet=True, config=study.QUICK)
    return out, report
