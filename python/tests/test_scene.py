"""load_scene / Scene.validate against `depostress validate`: the same checks, the same messages."""

import re

import pytest

import depostress
from conftest import SMALL_SCENE


def test_version_is_the_cli_version(cli):
    assert cli("--version").stdout.strip() == f"depostress {depostress.__version__}"


def test_validate_prints_what_the_cli_prints(cli):
    scene = depostress.load_scene(str(SMALL_SCENE))
    assert scene.validate() == cli("validate", SMALL_SCENE).stdout.strip()
    assert scene.file == str(SMALL_SCENE)
    assert scene.duration == 0.3 and scene.frame_interval == 0.05 and scene.realizations == 1
    assert scene.set_names == ["top", "axis"]
    assert scene.substrate == {"model": "halfspace", "poisson": 0.3, "youngs": 70e9, "thickness": 0.5, "base": "bonded"}
    assert scene.kernel == "point"


def test_overrides_as_the_cli_set(cli):
    overrides = {"simulation.duration": 0.1, "sources[0].count": 10, "output.particles": False,
                 "simulation.gravity": [0, 0, -5.0], "output.kernel": "patch", "realizations.count": 3}
    scene = depostress.load_scene(SMALL_SCENE, overrides)
    sets = ["simulation.duration=0.1", "sources[0].count=10", "output.particles=false",
            "simulation.gravity=[0, 0, -5.0]", "output.kernel=patch", "realizations.count=3"]
    args = [a for s in sets for a in ("--set", s)]
    assert scene.validate() == cli("validate", SMALL_SCENE, *args).stdout.strip()
    assert "10 RSA particles" in scene.validate()
    assert scene.duration == 0.1 and scene.kernel == "patch" and scene.realizations == 3
    assert scene.overrides[0] == "simulation.duration=0.1"
    assert "gravity = [ 0.0, 0.0, -5.0 ]" in scene.resolved_toml or "-5.0" in scene.resolved_toml
    # The same overrides as CLI strings give the same scene.
    assert depostress.load_scene(SMALL_SCENE, sets).resolved_toml == scene.resolved_toml


def test_with_overrides_makes_a_new_scene():
    base = depostress.load_scene(SMALL_SCENE)
    short = base.with_overrides({"simulation.duration": 0.05})
    assert short.duration == 0.05 and base.duration == 0.3
    assert short.overrides == ["simulation.duration=0.05"]
    with pytest.raises(depostress.SceneError) as e:
        base.with_overrides({"simulation.duration": -1.0})
    assert e.value.key == "simulation.duration"


def cli_error(cli, *args):
    r = cli("validate", *args, check=False)
    assert r.returncode == 2
    return r.stderr.strip()


def test_bad_scene_raises_scene_error_with_the_cli_message(cli, workdir):
    bad = workdir / "bad.toml"
    bad.write_text(SMALL_SCENE.read_text().replace("duration = 0.3", "duration = -0.3\nduraton = 1.0"))
    with pytest.raises(depostress.SceneError) as e:
        depostress.load_scene(bad)
    err = e.value
    assert isinstance(err, ValueError) and isinstance(err, depostress.InputError)
    assert err.message == str(err) == cli_error(cli, bad)
    assert len(err.errors) == 2
    assert err.file == str(bad)
    assert err.key == "simulation.duration"
    assert err.line == 8  # the scene's comment header is 7 lines
    assert err.errors[1].key == "simulation.duraton" and "unknown key" in err.errors[1].message


def test_toml_syntax_error(cli, workdir):
    bad = workdir / "syntax.toml"
    bad.write_text("[simulation\nduration = 1\n")
    with pytest.raises(depostress.SceneError) as e:
        depostress.load_scene(bad)
    assert e.value.message == cli_error(cli, bad)
    assert e.value.key == "(syntax)" and e.value.line == 1


def test_bad_override_raises_the_cli_message(cli):
    for key, value, text in [("integrator.nope", 1, "integrator.nope=1"), ("integrator.phi", "x", 'integrator.phi="x"'),
                             ("sources[5].count", 3, "sources[5].count=3")]:
        with pytest.raises(depostress.SceneError) as e:
            depostress.load_scene(SMALL_SCENE, {key: value})
        assert e.value.message == cli_error(cli, SMALL_SCENE, "--set", text)
    with pytest.raises(depostress.SceneError) as e:
        depostress.load_scene(SMALL_SCENE, ["integrator.phi"])
    assert e.value.file == "--set" and e.value.line == 1
    assert e.value.message == cli_error(cli, SMALL_SCENE, "--set", "integrator.phi")


def test_missing_file_and_folder(cli, workdir):
    for path in (workdir / "none.toml", workdir):
        with pytest.raises(depostress.SceneError) as e:
            depostress.load_scene(path)
        assert e.value.message == cli_error(cli, path)
        assert e.value.line == 0 and e.value.key == "(file)"


def test_overrides_of_the_wrong_type():
    for bad in ("integrator.phi=1", {1: 2}, {"integrator.phi": object()}, [3]):
        with pytest.raises(TypeError, match="overrides"):
            depostress.load_scene(SMALL_SCENE, bad)


def test_every_public_name_is_documented():
    for name in depostress.__all__:
        if name == "__version__":
            continue
        obj = getattr(depostress, name)
        assert obj.__doc__ and len(obj.__doc__.strip()) > 20, name
        for attr, member in vars(obj).items() if isinstance(obj, type) else []:
            if callable(member) and not attr.startswith("_") or isinstance(member, property):
                assert member.__doc__, f"{name}.{attr}"


def test_the_stub_names_every_public_name():
    import pathlib
    import ast
    stub = (pathlib.Path(depostress.__file__).parent / "__init__.pyi").read_text()
    ast.parse(stub)
    for name in depostress.__all__:
        assert re.search(rf"^(class|def) {name}\b|^{name}:", stub, re.M), name
