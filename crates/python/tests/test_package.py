"""The package against the CLI: the same numbers from the same inputs, and the same one-line
messages for bad input."""

import json

import numpy as np
import pytest

import gatebot

# the controllers committed to the repository, each with the world it was evolved in and one
# it never saw
COMMITTED = [
    ("controllers/handcoded.json", "convex"),
    ("controllers/handcoded.json", "complex"),
    ("controllers/evolved/convex-seed1.json", "convex"),
    ("controllers/evolved/convex-seed1.json", "concave"),
    ("controllers/evolved/concave-seed1.json", "concave"),
    ("controllers/evolved/concave-seed1.json", "wall5"),
]


@pytest.mark.parametrize("controller,world", COMMITTED)
def test_evaluate_equals_gatebot_run(cli_json, root, controller, world):
    path = str(root / controller)
    expected = cli_json("run", "--controller", path, "--world", world)
    task = gatebot.Task(gatebot.World.builtin(world))
    assert task.evaluate(gatebot.Controller.from_file(path)) == expected


def test_evaluate_reads_a_world_file_as_run_does(cli_json, root, tmp_path):
    text = gatebot.generate_world(7).to_toml()
    path = tmp_path / "gen7.toml"
    path.write_text(text)
    expected = cli_json("run", "--controller", "handcoded", "--world", path)
    assert gatebot.Task(gatebot.World.from_toml(str(path))).evaluate(
        gatebot.Controller.from_file("handcoded")
    ) == expected


def test_generate_world_is_the_generators(cli, tmp_path):
    cli("worlds", "--generate", "1", "--seed", "11", "--out", tmp_path)
    (written,) = list(tmp_path.glob("*.toml"))
    assert gatebot.generate_world(11).to_toml() == written.read_text()


def test_batch_equals_one_by_one(root):
    task = gatebot.Task(gatebot.World.builtin("concave"))
    rng = np.random.default_rng(5)
    bits = rng.random((12, gatebot.ARCHITECTURE_BITS)) < 0.3
    # an evolved controller among the random ones, so that some legs are completed
    bits[0] = gatebot.Controller.from_file(str(root / "controllers/evolved/concave-seed1.json")).to_numpy()
    batch = task.evaluate_batch(bits)
    one = task.evaluate_batch(bits, threads=1)
    for key in batch:
        assert list(batch[key]) == list(one[key]), key
    for i, row in enumerate(bits):
        single = task.evaluate(gatebot.Controller.from_bits(row))
        for key in ("reaches", "legs", "steps", "leg_steps", "fitness", "distance", "input_states", "outcome"):
            assert batch[key][i] == single[key], (i, key)


def test_bits_round_trip():
    rng = np.random.default_rng(9)
    bits = rng.random(gatebot.ARCHITECTURE_BITS) < 0.5
    c = gatebot.Controller.from_bits(bits)
    assert (c.to_numpy() == bits).all()
    assert gatebot.Controller.from_bits(c.bits()) == c
    assert gatebot.Controller.from_bits(bits.astype(np.uint8)) == c
    table = c.motion_table()
    assert table.dtype == np.uint8 and table.shape == (256,)
    assert all(table[x] == c.motion(x) for x in range(256))
    assert json.loads(c.to_json())["format"] == "gatebot-controller"


def test_evolve_equals_gatebot_evolve(cli, tmp_path):
    out = tmp_path / "run"
    cli("evolve", "--world", "convex", "--seed", "4", "--generations", "3", "--out", out)
    expected = json.loads((out / "best.json").read_text())
    best, history = gatebot.evolve(gatebot.World.builtin("convex"), seed=4, generations=3)
    assert best.bits() == expected["bits"]
    assert len(history) == 3
    csv = (out / "generations.csv").read_text().splitlines()
    assert [h["robot_steps"] for h in history] == [int(line.split(",")[-1]) for line in csv[1:]]


def test_evolve_is_the_same_on_one_thread_and_two():
    world = gatebot.World.builtin("convex")
    a, ha = gatebot.evolve(world, seed=2, generations=2, threads=1)
    b, hb = gatebot.evolve(world, seed=2, generations=2, threads=2)
    assert a == b and ha == hb


def cli_message(cli, *args):
    done = cli(*args, check=False)
    assert done.returncode == 2, done.stderr
    (line,) = done.stderr.splitlines()
    assert line.startswith("gatebot: ")
    return line[len("gatebot: "):]


BAD_FILES = [
    # (file name, text, the CLI's arguments with the file's place as None, how Python reads it)
    ("bad.toml", 'arena = { width = 4.0, height = -1.0 }\nstart = { x = 1, y = 1, heading_deg = 0 }\ntarget = { x = 3, y = 1 }\n',
     ["run", "--controller", "handcoded", "--world", None], gatebot.World.from_toml),
    ("bad.json", '{"format": "gatebot-controller", "version": 1, "rows": 50, "inputs": 8, "outputs": 3, "bits": "01"}',
     ["run", "--controller", None, "--world", "convex"], gatebot.Controller.from_file),
]


@pytest.mark.parametrize("name,text,args,read", BAD_FILES)
def test_a_bad_file_raises_the_clis_message(cli, tmp_path, name, text, args, read):
    path = tmp_path / name
    path.write_text(text)
    expected = cli_message(cli, *[path if a is None else a for a in args])
    with pytest.raises(ValueError) as e:
        read(str(path))
    assert str(e.value) == expected


def test_bad_config_raises_the_clis_message(cli, tmp_path):
    path = tmp_path / "config.toml"
    path.write_text("[ga]\npopulation = 1\n")
    expected = cli_message(cli, "evolve", "--config", path, "--out", tmp_path / "run")
    with pytest.raises(ValueError) as e:
        gatebot.evolve(gatebot.World.builtin("convex"), config=str(path))
    assert str(e.value) == expected


def test_other_bad_input_is_a_value_error():
    with pytest.raises(ValueError, match="no such built-in world"):
        gatebot.World.builtin("nowhere")
    with pytest.raises(ValueError, match="950 architecture bits expected, found 3"):
        gatebot.Controller.from_bits(np.array([True, False, True]))
    with pytest.raises(ValueError, match="bits"):
        gatebot.Controller.from_bits("01x")
    with pytest.raises(ValueError, match="each row must hold 950"):
        gatebot.Task(gatebot.World.builtin("convex")).evaluate_batch(np.zeros((2, 5), dtype=bool))
    with pytest.raises(ValueError, match="threads"):
        gatebot.evolve(gatebot.World.builtin("convex"), generations=1, threads=0)
    with pytest.raises(ValueError, match="leg"):
        gatebot.Leg(gatebot.Task(gatebot.World.builtin("convex")), 64)
