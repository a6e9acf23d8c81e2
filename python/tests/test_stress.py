"""depostress.stress against `depostress stress --loads L.csv --points P.csv`, bit for bit (also on
layered substrates, `--substrate-file`); the layered references through Python; its argument
checks; memory over 10^4 calls; two threads at once."""

import csv
import math
import re
import threading

import numpy as np
import pytest

import depostress
from conftest import SOURCE_DIR

LAYERED = SOURCE_DIR / "tests" / "reference" / "layered"

def random_case(seed, m=7, n=40, depth=(0.01, 0.3)):
    rng = np.random.default_rng(seed)
    loads = np.column_stack([rng.uniform(-0.2, 0.2, (m, 2)), rng.normal(0, 3, (m, 2)), rng.uniform(1, 20, m),
                             rng.uniform(0.0, 0.03, m)])
    points = np.column_stack([rng.uniform(-0.3, 0.3, (n, 2)), rng.uniform(*depth, n)])
    return loads, points


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")  # shortest round-trip text


def cli_stress(cli, workdir, loads, points, *args):
    lp, pp, out = workdir / "loads.csv", workdir / "points.csv", workdir / "out.csv"
    write_csv(lp, ["x", "y", "fx", "fy", "fz", "a"][: loads.shape[1]], loads)
    write_csv(pp, ["x", "y", "z"], points)
    cli("stress", "--loads", lp, "--points", pp, "-o", out, "--overwrite", *args)
    with open(out) as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["x", "y", "z", "sxx", "syy", "szz", "sxy", "syz", "szx", "dev_norm", "von_mises"]
    return np.array([[float(v) for v in r] for r in rows[1:]])


CASES = [
    ({}, {}, []),
    ({"poisson": 0.25}, {"kernel": "patch"}, ["--nu", "0.25", "--kernel", "patch"]),
    ({}, {"kernel": "patch", "profile": "hertz", "components": "normal"},
     ["--kernel", "patch", "--profile", "hertz", "--components", "normal"]),
    ({}, {"components": "normal"}, ["--components", "normal"]),
    ({"model": "layer", "thickness": 0.4}, {}, ["--substrate", "layer", "--thickness", "0.4"]),
    ({"model": "layer", "thickness": 0.4, "base": "smooth", "poisson": 0.2}, {"kernel": "patch", "components": "normal"},
     ["--substrate", "layer", "--thickness", "0.4", "--base", "smooth", "--nu", "0.2", "--kernel", "patch",
      "--components", "normal"]),
]


@pytest.mark.parametrize("substrate,kw,args", CASES)
def test_equals_the_cli_bit_for_bit(cli, workdir, substrate, kw, args):
    loads, points = random_case(len(args))
    ref = cli_stress(cli, workdir, loads, points, *args)
    s = depostress.stress(loads, points, substrate=substrate, **kw)
    assert s.shape == (len(points), 6) and s.dtype == np.float64
    assert np.array_equal(s, ref[:, 3:9]), np.abs(s - ref[:, 3:9]).max()
    assert np.array_equal(depostress.dev_norm(s), ref[:, 9])
    assert np.array_equal(depostress.von_mises(s), ref[:, 10])


def test_five_columns_and_the_scene_substrate(cli, workdir):
    loads, points = random_case(3)
    ref = cli_stress(cli, workdir, loads[:, :5], points)
    from conftest import SMALL_SCENE
    scene = depostress.load_scene(SMALL_SCENE)
    assert np.array_equal(depostress.stress(loads[:, :5], points, substrate=scene.substrate), ref[:, 3:9])


# The layered stacks of the reference tables, as files and as the equal dicts.
STIFF_FILM = {"model": "layered", "base": "halfspace", "base_youngs": 1e9, "base_poisson": 0.3,
              "layers": [{"thickness": 0.01, "youngs": 10e9, "poisson": 0.25, "interface": "bonded"}]}
THREE_LAYERS = {"model": "layered", "base_youngs": 1e9, "base_poisson": 0.3,
                "layers": [{"thickness": 0.005, "youngs": 10e9, "poisson": 0.25},
                           {"thickness": 0.01, "youngs": 1e9, "poisson": 0.35, "interface": "bonded"},
                           {"thickness": 0.01, "youngs": 0.3e9, "poisson": 0.2}]}


def stack_case(seed, m=5, n=16):
    """Loads and points on the scale of the reference stacks (a few cm): points through every
    layer and into the base. (The point kernel's per-depth tables reach the farthest load, so
    their cost grows with the extent: keep it small.)"""
    rng = np.random.default_rng(seed)
    loads = np.column_stack([rng.uniform(-0.02, 0.02, (m, 2)), rng.normal(0, 3, (m, 2)), rng.uniform(1, 20, m),
                             rng.uniform(0.002, 0.006, m)])
    points = np.column_stack([rng.uniform(-0.03, 0.03, (n, 2)), rng.uniform(0.001, 0.04, n)])
    return loads, points


@pytest.mark.parametrize("name,as_dict", [("stiff_film", STIFF_FILM), ("three_layers", THREE_LAYERS)])
@pytest.mark.parametrize("kernel", ["point", "patch"])
def test_layered_equals_the_cli_substrate_file_bit_for_bit(cli, workdir, name, as_dict, kernel):
    # Tangential loads too (every face bonded); on the point kernel the contact radii are ignored.
    loads, points = stack_case(len(name))
    path = LAYERED / f"{name}.toml"
    ref = cli_stress(cli, workdir, loads, points, "--substrate-file", path, "--kernel", kernel)
    for substrate in (str(path), path, as_dict):
        s = depostress.stress(loads, points, substrate=substrate, kernel=kernel)
        assert np.array_equal(s, ref[:, 3:9]), (substrate, np.abs(s - ref[:, 3:9]).max())
        assert np.array_equal(depostress.von_mises(s), ref[:, 10])
    # Not the half-space of the top layer: the stack is felt.
    half = depostress.stress(loads, points, substrate={"poisson": 0.25}, kernel=kernel)
    assert np.abs(half - ref[:, 3:9]).max() > 1e-3 * np.abs(ref[:, 3:9]).max()


def reference_rows(name):
    with open(LAYERED / f"{name}.csv") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    assert len(rows) >= 20
    return rows


@pytest.mark.parametrize("name", sorted(p.stem for p in LAYERED.glob("*.csv")))
def test_layered_references_through_python(name):
    # A uniform disc of radius a = 0.01 m and pressure q = 1 at the origin; a point on an interface
    # reads the layer above, so the "below" rows are evaluated just under it.
    a = 0.01
    rows = reference_rows(name)
    points = np.array([[float(r["x"]), float(r["y"]),
                        float(r["z"]) * (1 + 1e-13 if r["side"] == "below" else 1.0)] for r in rows])
    expected = np.array([[float(r[k]) for k in ("sxx", "syy", "szz", "sxy", "syz", "szx")] for r in rows])
    loads = np.array([[0.0, 0.0, 0.0, 0.0, math.pi * a * a, a]])
    s = depostress.stress(loads, points, substrate=LAYERED / f"{name}.toml", kernel="patch", profile="uniform",
                          components="normal", tolerance=1e-10)
    err = np.abs(s - expected)
    worst = np.unravel_index(err.argmax(), err.shape)
    assert err.max() <= 1e-7, (name, rows[worst[0]], worst[1], err.max())


FRICTIONLESS = LAYERED / "stiff_film_frictionless.toml"


@pytest.mark.parametrize("kernel", ["point", "patch"])
def test_tangential_loads_on_a_frictionless_interface_are_refused(kernel):
    loads, points = stack_case(7, m=3, n=8)
    with pytest.raises(ValueError, match=r"^loads: tangential loads .*frictionless interface.* would slide") as e:
        depostress.stress(loads, points, substrate=FRICTIONLESS, kernel=kernel)
    assert not isinstance(e.value, depostress.SceneError)
    # The normal parts only are fine; so are tangential columns that are all zero.
    normal = depostress.stress(loads, points, substrate=FRICTIONLESS, kernel=kernel, components="normal")
    zero = loads.copy()
    zero[:, 2:4] = 0.0
    assert np.array_equal(depostress.stress(zero, points, substrate=FRICTIONLESS, kernel=kernel), normal)
    assert np.isfinite(normal).all() and np.abs(normal).max() > 0


def test_the_scene_substrate_round_trips_for_a_layered_scene(cli, workdir):
    from conftest import SMALL_SCENE
    scene_path = workdir / "layered.toml"
    scene_path.write_text(SMALL_SCENE.read_text() + "\n" + (LAYERED / "three_layers.toml").read_text())
    scene = depostress.load_scene(scene_path)
    sub = scene.substrate
    assert sub["model"] == "layered" and sub["base"] == "halfspace" and sub["base_youngs"] == 1e9
    assert [l["youngs"] for l in sub["layers"]] == [10e9, 1e9, 0.3e9]
    assert all(l["interface"] == "bonded" for l in sub["layers"])
    loads, points = stack_case(9, m=3, n=10)
    assert np.array_equal(depostress.stress(loads, points, substrate=sub),
                          depostress.stress(loads, points, substrate=LAYERED / "three_layers.toml"))
    # A rigid base: the last layer has no interface key (the base says how it holds it).
    scene_path.write_text(SMALL_SCENE.read_text() + "\n" + (LAYERED / "two_layers_bonded_base.toml").read_text())
    shallow_sets = {"output.planes[0].depth": 0.01, "output.lines[0].start": [0.0, 0.0, 0.002],
                    "output.lines[0].end": [0.0, 0.0, 0.012], "output.volume.enabled": False}
    sub = depostress.load_scene(scene_path, shallow_sets).substrate
    assert sub["base"] == "bonded" and "base_youngs" not in sub
    assert "interface" in sub["layers"][0] and "interface" not in sub["layers"][-1]
    shallow = points * [1, 1, 0.3]
    assert np.array_equal(depostress.stress(loads, shallow, substrate=sub),
                          depostress.stress(loads, shallow, substrate=LAYERED / "two_layers_bonded_base.toml"))


def test_float32_noncontiguous_and_lists_are_converted():
    loads, points = random_case(5)
    ref = depostress.stress(loads, points, kernel="patch")
    # Every other row of a doubled array, a Fortran-ordered copy, a transposed view, a list.
    big = np.repeat(loads, 2, axis=0)
    assert not big[::2].flags.c_contiguous
    assert np.array_equal(depostress.stress(big[::2], np.asfortranarray(points), kernel="patch"), ref)
    assert np.array_equal(depostress.stress(loads.T.copy().T, points.tolist(), kernel="patch"), ref)
    l32, p32 = loads.astype(np.float32), points.astype(np.float32)
    expected = depostress.stress(l32.astype(np.float64), p32.astype(np.float64), kernel="patch")
    assert np.array_equal(depostress.stress(l32, p32[:, :][::1], kernel="patch"), expected)
    ints = np.array([[0, 0, 0, 0, 10]]), np.array([[0, 0, 1]])
    assert np.array_equal(depostress.stress(*ints), depostress.stress(ints[0] * 1.0, ints[1] * 1.0))


def test_empty_inputs():
    assert depostress.stress(np.zeros((0, 5)), np.zeros((0, 3))).shape == (0, 6)
    assert np.array_equal(depostress.stress(np.zeros((0, 5)), [[0, 0, 1.0]]), np.zeros((1, 6)))


@pytest.mark.parametrize("loads,points,match", [
    (np.zeros((3, 4)), np.ones((2, 3)), r"loads: an array of shape \(3, 4\) \(expected shape \(m, 5\)"),
    (np.zeros(5), np.ones((2, 3)), r"loads: an array of shape \(5,\)"),
    (np.zeros((2, 3, 5)), np.ones((2, 3)), r"loads: an array of shape \(2, 3, 5\)"),
    (np.zeros((1, 5)), np.ones((2, 2)), r"points: an array of shape \(2, 2\) \(expected shape \(n, 3\)"),
    (np.zeros((1, 5)), np.ones(3), r"points: an array of shape \(3,\)"),
    (np.zeros((1, 5), dtype=complex), np.ones((2, 3)), r"loads: an array of dtype complex128 \(expected real"),
    (np.zeros((1, 5), dtype=bool), np.ones((2, 3)), r"loads: an array of dtype bool"),
    (np.zeros((1, 5)), np.array([["a", "b", "c"]]), r"points: an array of dtype <U1"),
    ([[1, 2], [3]], np.ones((2, 3)), r"loads: "),
    (np.zeros((1, 5)), None, r"points: an array of dtype object"),
])
def test_wrong_shapes_and_dtypes(loads, points, match):
    with pytest.raises(ValueError, match=match):
        depostress.stress(loads, points)


LOAD = np.array([[0.0, 0.0, 1.0, 0.0, 10.0, 0.01]])
POINT = np.array([[0.0, 0.0, 0.1]])


@pytest.mark.parametrize("kw,match", [
    ({"kernel": "pint"}, r"kernel: 'pint' \(expected 'point' or 'patch'\)"),
    ({"profile": "flat"}, r"profile: 'flat' \(expected 'uniform' or 'hertz'\)"),
    ({"components": "shear"}, r"components: 'shear'"),
    ({"kernel": 3}, r"kernel: a int \(expected a string\)"),
    ({"substrate": {"model": "layer", "thickness": 0.05}},
     r"points\[0, 2\]: depth 0.100000 m lies below the rigid base at 0.050000 m \(substrate model 'layer'\)"),
    ({"substrate": {"model": "layer", "thickness": 0.5, "base": "smooth"}}, r"^loads: tangential loads .* would slide"),
    ({"substrate": 3}, r"substrate: a int \(expected a dict of the scene's \[substrate\] keys"),
    ({"substrate": {"layers": [{"thickness": {0.1}}]}},
     r"substrate\['layers'\]\[0\]\['thickness'\]: a set \(expected a number"),
    ({"substrate": {"poisson": 2 ** 70}}, r"substrate\['poisson'\]: 1180591620717411303424 \(expected a number that fits"),
    ({"substrate": {1: 0.3}}, r"substrate: a key of type int"),
    ({"tolerance": 1.0}, r"tolerance: 1 \(expected 1e-14 <= tolerance <= 0.1\)"),
])
def test_bad_arguments(kw, match):
    with pytest.raises(ValueError, match=match) as e:
        depostress.stress(LOAD, POINT, **kw)
    assert not isinstance(e.value, depostress.SceneError)


# A substrate the scene's reader refuses: depostress.SceneError (a ValueError) with its message,
# at line 0 of "<substrate>" for a dict, keyed as in a scene file.
@pytest.mark.parametrize("substrate,key,what", [
    ({"modle": "layer"}, "substrate.modle", r"unknown key \(did you mean \"model\"\?\)"),
    ({"model": "plate"}, "substrate.model", r"unknown choice \"plate\" \(expected halfspace\|layer\|layered\)"),
    ({"poisson": "0.3"}, "substrate.poisson", r"wrong type: got a string \(expected a number\)"),
    ({"poisson": 0.5}, "substrate.poisson", r"value 0.5 is out of range \(expected a number in \(-1, 0.5\)\)"),
    ({"poisson": math.nan}, "substrate.poisson", r"not finite"),
    ({"model": "layer", "thickness": 0.0}, "substrate.thickness", r"value 0 is out of range"),
    ({"model": "layered", "layers": [{"thickness": 0.01, "youngs": 1e9}]}, "substrate.base_youngs", r"required"),
    ({"model": "layered", "base_youngs": 1e9}, "substrate.layers", r"at least one"),
    ({"model": "layered", "base_youngs": 1e9, "poisson": 0.3, "layers": [{"thickness": 0.01, "youngs": 1e9}]},
     "substrate.poisson", r"each layer has its own"),
    ({"model": "layered", "base_youngs": 1e9, "layers": [{"thickness": 0.01, "youngs": 1e9, "interface": "glued"}]},
     "substrate.layers[0].interface", r"unknown choice \"glued\""),
    ({"model": "layered", "base": "bonded", "layers": [{"thickness": 0.01, "youngs": 1e9, "interface": "bonded"}]},
     "substrate.layers[0].interface", r"rigid base"),
])
def test_a_bad_substrate_is_a_scene_error(substrate, key, what):
    with pytest.raises(depostress.SceneError) as e:
        depostress.stress(LOAD, POINT, substrate=substrate)
    err = e.value
    assert isinstance(err, ValueError)
    assert (err.file, err.line, err.key) == ("<substrate>", 0, key), err.message
    assert err.message.startswith(f"error: <substrate>:0: {key}: ")
    assert re.search(what, err.message), err.message


def test_a_bad_substrate_file_is_a_scene_error(workdir):
    with pytest.raises(depostress.SceneError, match=r"error: .*nothing.toml:0: \(file\): cannot read"):
        depostress.stress(LOAD, POINT, substrate=str(workdir / "nothing.toml"))
    with pytest.raises(depostress.SceneError, match=r"cannot read"):
        depostress.stress(LOAD, POINT, substrate=workdir)  # a folder, as a pathlib.Path
    bad = workdir / "bad.toml"
    bad.write_text("[substrate]\nmodel = \"layered\"\nbase_youngs = 1e9\n\n[[substrate.layers]]\nthickness = -1\n"
                   "youngs = 1e9\n")
    with pytest.raises(depostress.SceneError) as e:
        depostress.stress(LOAD, POINT, substrate=bad)
    assert (e.value.file, e.value.line, e.value.key) == (str(bad), 6, "substrate.layers[0].thickness"), e.value.message
    # A scene is not a substrate file: its other sections are refused.
    from conftest import SMALL_SCENE
    with pytest.raises(depostress.SceneError, match=r"small.toml"):
        depostress.stress(LOAD, POINT, substrate=SMALL_SCENE)


def test_bad_values_name_the_element():
    cases = [
        (LOAD[:, :5], POINT, {"kernel": "patch"}, r"loads: shape \(1, 5\) has no contact radius"),
        (LOAD * [1, 1, 1, 1, 1, -1], POINT, {"kernel": "patch"}, r"loads\[0, 5\]: contact radius -0.01 \(expected a >= 0\)"),
        (LOAD * [1, 1, np.nan, 1, 1, 1], POINT, {}, r"loads\[0, 2\]: nan \(expected a finite number\)"),
        (LOAD, [[0, 0, 0.1], [0, np.inf, 0.1]], {}, r"points\[1, 1\]: inf \(expected a finite number\)"),
        (LOAD, [[0, 0, 0.1], [0, 0, 0.0]], {}, r"points\[1, 2\]: depth 0 must be > 0"),
        (LOAD, [[0, 0, -0.1]], {"kernel": "patch", "components": "normal"}, r"points\[0, 2\]: depth -0.1 must be > 0"),
    ]
    for loads, points, kw, match in cases:
        with pytest.raises(ValueError, match=match):
            depostress.stress(loads, points, **kw)
    # Depth 0 is allowed where the CLI allows it.
    assert np.isfinite(depostress.stress(LOAD, [[0.05, 0, 0.0]], kernel="patch", components="normal")).all()


def test_overflow_is_a_numerical_error(cli, workdir):
    huge = np.array([[0.0, 0.0, 0.0, 0.0, 1e308]])
    with pytest.raises(depostress.NumericalError, match="non-finite stress"):
        depostress.stress(huge, [[0.0, 0.0, 1e-3]])
    write_csv(workdir / "l.csv", ["x", "y", "fx", "fy", "fz"], huge)
    write_csv(workdir / "p.csv", ["x", "y", "z"], [[0.0, 0.0, 1e-3]])
    r = cli("stress", "--loads", workdir / "l.csv", "--points", workdir / "p.csv", "-o", workdir / "o.csv", check=False)
    assert r.returncode == 3 and "non-finite stress" in r.stderr


def test_derived_fields_check_their_shape():
    with pytest.raises(ValueError, match=r"stress: an array of shape \(2, 5\) \(expected shape \(n, 6\)"):
        depostress.dev_norm(np.zeros((2, 5)))
    with pytest.raises(ValueError, match=r"stress: an array of shape \(6,\)"):
        depostress.von_mises(np.zeros(6))
    # Uniaxial sigma: ||s'|| = sqrt(2/3) sigma, von Mises = sigma.
    s = np.array([[3.0, 0, 0, 0, 0, 0]])
    assert depostress.dev_norm(s)[0] == pytest.approx(np.sqrt(2.0 / 3.0) * 3.0, rel=1e-15)
    assert depostress.von_mises(s)[0] == pytest.approx(3.0, rel=1e-15)


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def test_memory_is_flat_over_ten_thousand_calls():
    loads, points = random_case(11, m=5, n=50)
    for _ in range(1000):  # warm up: allocator pools, numpy caches
        depostress.stress(loads, points)
    before = rss_bytes()
    for _ in range(10000):
        depostress.stress(loads, points)
        depostress.dev_norm(depostress.stress(loads[:, :5], points[::2], kernel="point"))
    grown = rss_bytes() - before
    # A leak of the (50, 6) result alone would be 2400 B x 10^4 = 24 MB; allow 2 MiB of noise.
    assert grown < 2 * 1024 * 1024, f"RSS grew by {grown} bytes over 10^4 calls"


def test_two_threads_at_once_give_the_serial_answers():
    # ~0.1 s per call each: the patch kernel on the half-space, the Hankel integrals of the layer.
    cases = [random_case(20, m=20, n=2000), random_case(21, m=4, n=150)]
    kws = [{"kernel": "patch"}, {"substrate": {"model": "layer", "thickness": 0.5}, "kernel": "point"}]
    serial = [depostress.stress(*c, **kw) for c, kw in zip(cases, kws)]
    barrier = threading.Barrier(2)
    results, errors = [[], []], []

    def work(k):
        try:
            barrier.wait()
            for _ in range(3):
                results[k].append(depostress.stress(*cases[k], **kws[k]))
        except Exception as e:  # reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for k in range(2):
        assert len(results[k]) == 3
        for r in results[k]:
            assert np.array_equal(r, serial[k])


def test_the_gil_is_released_while_it_computes():
    import time
    loads, points = random_case(30, m=20, n=4000)
    window, ticks = [], []
    done = threading.Event()

    def compute():
        t0 = time.perf_counter()
        depostress.stress(loads, points, kernel="patch")
        window.extend([t0, time.perf_counter()])
        done.set()

    t = threading.Thread(target=compute)
    t.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        done.wait(0.001)
    t.join()
    t0, t1 = window
    inside = [x for x in ticks if t0 < x < t1]
    # The main thread ran Python while the stress was computed (none would run with the GIL held).
    assert t1 - t0 > 0.02, "the case is too small to tell"
    assert len(inside) >= 5, (len(inside), t1 - t0)
