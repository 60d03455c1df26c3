"""Bad input ends in one clear error (issue 16): sizes checked before work starts, files read
only when they are regular UTF-8 text of bounded size, long values cut in messages, outputs
written whole, a damaged results store named with what to do."""

import json
import math
import os
import re

import pytest
from typer.testing import CliRunner

import tailless as tl
from tailless.atomic import json_safe, write_atomic
from tailless.cli import app
from tailless.errors import SHOWN, FileFormatError, InputError
from tailless.io.text import MAX_BYTES, read_text
from tailless.study.executor import check_executor
from tailless.study.store import ResultsStore, StoreError

runner = CliRunner()


def error_of(args) -> str:
    """The one error line a command prints (exit status 2: bad input)."""
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    return result.output


def test_only_regular_utf8_files_of_bounded_size_are_read(tmp_path):
    link = tmp_path / "zero.yaml"
    link.symlink_to("/dev/zero")
    with pytest.raises(FileFormatError, match="not a regular file"):
        read_text(link)
    latin = tmp_path / "wing.avl"
    latin.write_bytes(b"wing\n# 30\xb0 of sweep\n0.0\n")
    with pytest.raises(FileFormatError, match=r"wing.avl, line 2: byte 0xb0 is not UTF-8"):
        tl.load_aircraft(latin)
    big = tmp_path / "big.yaml"
    with open(big, "wb") as f:
        f.truncate(MAX_BYTES + 1)      # sparse: no disk used
    with pytest.raises(FileFormatError, match="input files are read up to"):
        tl.load_aircraft(big)


def test_expanding_and_deep_files_are_refused_before_validation(tmp_path):
    bomb = tmp_path / "bomb.yaml"
    lines = ['a0: &a0 ["x", "x", "x", "x", "x", "x", "x", "x", "x"]']
    lines += [f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]" for k in range(1, 7)]
    bomb.write_text("\n".join(lines) + "\n")           # 350 bytes, 9^7 values expanded
    with pytest.raises(FileFormatError, match="more than 100,000 values"):
        tl.load_aircraft(bomb)
    for name in ("deep.json", "deep.yaml"):
        path = tmp_path / name
        path.write_text("[" * 100_000 + "]" * 100_000)
        with pytest.raises(FileFormatError, match="nested too deep"):
            tl.load_aircraft(path)


def test_messages_cut_long_values(tmp_path):
    path = tmp_path / "huge.json"
    path.write_text('{"name": "x", "reference": {"area": 1' + "0" * 400
                    + ', "chord": 1, "span": 1}, "surfaces": []}')
    with pytest.raises(tl.SchemaError) as info:
        tl.load_aircraft(path)
    assert "(401 characters)" in str(info.value) and len(str(info.value)) < 600
    assert len(str(InputError("x", "y" * 10_000, "short"))) < SHOWN + 40


@pytest.mark.parametrize("workers, scheduler, message", [
    (0, None, "workers: got 0; expected a whole number from 1 to"),
    (-3, None, "workers: got -3"),
    (1000, None, "workers: got 1000"),
    (1, "not a url", "scheduler: got 'not a url'; expected a Dask scheduler address")])
def test_executor_bounds(workers, scheduler, message):
    with pytest.raises(InputError, match=re.escape(message)):
        check_executor(workers, scheduler)
    check_executor(1, "tcp://127.0.0.1:8786")


@pytest.mark.parametrize("args, message", [
    (["sweep", "--alpha", "0:30:1e-9"], "30,000,000,001 values; a sweep takes at most 1,000"),
    (["sweep", "--alpha", "0:nan:1"], "expected START:STOP:STEP"),
    (["solve", "--speed", "50", "--mach", "0.5"], "give one of the two"),
    (["mesh", "--n-chord", "100000"], "n_chord: got 100000; expected a whole number from 1 to"),
    (["study", "--workers", "0", "--quick"], "workers: got 0"),
    (["study", "--fidelity", "bogus"], "'bogus' is not one of"),
])
def test_cli_refuses_before_work(args, message):
    assert message in " ".join(error_of(args).split())


def test_picture_must_name_a_png(tmp_path):
    out = error_of(["solve", "--fidelity", "panel", "--picture", str(tmp_path)])
    assert "expected the path of a .png file (that is a folder)" in " ".join(out.split())
    assert not (tmp_path.parent / f"{tmp_path.name}.png").exists()


def test_an_avl_nchord_beyond_the_limit_names_the_field(tmp_path):
    path = tmp_path / "wing.avl"
    path.write_text("wing\n0.0\n0 0 0\n4 1 4\n0 0 0\nSURFACE\nwing\n100000 1.0 8 1.0\n"
                    "SECTION\n0 0 0 1 0\nSECTION\n0 2 0 1 0\n")
    with pytest.raises(FileFormatError, match="line 6: surface .wing.: n_chord: got 100000"):
        tl.load_aircraft(path)


def test_damaged_store_names_the_file_and_what_to_do(tmp_path):
    path = tmp_path / "results.sqlite"
    path.write_bytes(os.urandom(4096))
    with pytest.raises(StoreError, match=r"results.sqlite: cannot open it .*move it aside"):
        ResultsStore(path)


def test_outputs_are_written_whole_and_json_is_valid(tmp_path):
    path = write_atomic(tmp_path / "a.json", "old")
    with pytest.raises(TypeError):
        write_atomic(path, 12)                  # fails before the rename: the old file stays
    assert path.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["a.json"]
    text = json.dumps(json_safe({"a": float("nan"), "b": [float("inf"), 1.0]}),
                      allow_nan=False)
    assert json.loads(text) == {"a": None, "b": [None, 1.0]}


def test_warnings_where_potential_flow_ends(tmp_path):
    ice = tl.ice101()
    for kw, words in ((dict(alpha=math.radians(89.9)), "alpha 89.9 deg is beyond 30 deg"),
                      (dict(mach=0.8, alpha=0.05), "Mach 0.8 is beyond 0.7")):
        cond = tl.FlightCondition(altitude=0.0, **{"mach": 0.3, **kw})
        for fidelity, counts in (("vlm", {}), ("panel", dict(n_chord=6, n_span=6))):
            res = tl.solve(ice, cond, fidelity, **counts)
            assert any(w.code == "flow_range" and words in w.message for w in res.warnings)
    calm = tl.solve(ice, tl.FlightCondition(mach=0.3, alpha=math.radians(30.0), altitude=0.0),
                    "vlm")
    assert not calm.diagnostics.has("flow_range") and not calm.diagnostics.has("reference_area")
    # an AVL wing whose root chord is 0 (a typing slip): half the reference area
    path = tmp_path / "wing.avl"
    path.write_text("wing\n0.0\n0 0 0\n4 1 4\n0 0 0\nSURFACE\nwing\n8 1.0 8 1.0\nYDUPLICATE\n"
                    "0.0\nSECTION\n0 0 0 0 0\nSECTION\n0 2 0 1 0\n")
    res = tl.solve(tl.load_aircraft(path), tl.FlightCondition(mach=0.1, alpha=0.05,
                                                             altitude=0.0), "vlm")
    assert [w for w in res.warnings if w.code == "reference_area"][0].message.startswith(
        "the geometry's planform area 2 m^2 is 0.5 times the reference area 4 m^2")


def test_avl_comment_lines_before_the_title(tmp_path):
    path = tmp_path / "wing.avl"
    path.write_text("# my wing, v2\n! by hand\nwing\n0.0\n0 0 0\n4 1 4\n0 0 0\nSURFACE\nwing\n"
                    "8 1.0 8 1.0\nYDUPLICATE\n0.0\nSECTION\n0 0 0 1 0\nSECTION\n0 2 0 1 0\n")
    assert tl.load_aircraft(path).name == "wing"


def test_a_panel_budget_steps_over_counts_the_sections_cannot_take(tmp_path):
    # Nspan 4 on the SURFACE line over 5 sections: AVL's surface-wide spacing puts two
    # sections on one node at 5 strips (3 too), not at 4 or 6; the budget's search started
    # below and failed ("5 spanwise strips cannot reach its 5 sections")
    sections = "".join(f"SECTION\n{0.1 * k} {0.5 * k} 0 {1 - 0.1 * k} 0\nNACA\n0012\n"
                       for k in range(5))
    path = tmp_path / "five.avl"
    path.write_text(f"five\n0.0\n0 0 0\n4 1 4\n0 0 0\nSURFACE\nwing\n8 1.0 4 1.0\nYDUPLICATE\n"
                    f"0.0\n{sections}")
    ac = tl.load_aircraft(path)
    fc = tl.FlightCondition(mach=0.2, alpha=0.05, altitude=0.0)
    for panels in (50, 200, 1000):
        res = tl.solve(ac, fc, "panel", panels=panels)
        assert res.settings["panels"] > 0 and math.isfinite(res.CL)


def test_replace_validates_where_model_copy_does_not():
    ice = tl.ice101()
    with pytest.raises(tl.SchemaError, match="area: got -5"):
        ice.replace(reference=ice.reference.model_dump() | {"area": -5.0})
    assert ice.replace(z_symmetry=1, z_symmetry_plane=-3.0).z_symmetry == 1
    with pytest.raises(tl.SchemaError, match="give exactly one of 'mach' and 'speed'"):
        tl.FlightCondition(altitude=0.0)
