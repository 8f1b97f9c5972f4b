"""``ringsuite fea`` command: JSON schema, section file, exports, errors."""

import itertools
import json

import meshio
import pytest
import trimesh

from ringsuite.cli.main import main
from tests.paths import LIBRARY

RECT = ["fea", "--rect", "3.244mm", "1.067mm", "--radius", "44.5mm", "--gap", "10mm",
        "--mesh", "coarse", "--modes", "3"]


def test_json_output_free_free(capsys):
    assert main([*RECT, "--json"]) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert out["results"]["rigid_body_modes"] == 6
    assert len(out["results"]["modes"]) == 3
    assert out["results"]["n_dof"] > 0 and out["ring"]["radius_m"] == pytest.approx(0.0445)
    m = out["results"]["modes"][0]
    assert set(m["fractions"]) == {"radial", "tangential", "axial", "twist", "in_plane",
                                   "out_of_plane"}
    assert m["kind"] in ("in-plane", "out-of-plane")
    assert "assembling" in cap.err and "solving" in cap.err


def test_outer_radius_raises_frequencies(capsys):
    main([*RECT, "--json"])
    centroid = json.loads(capsys.readouterr().out)
    main([*RECT, "--json", "--radius-is", "outer"])
    outer = json.loads(capsys.readouterr().out)
    assert outer["ring"]["radius_m"] == pytest.approx(0.0445 - 3.244e-3 / 2)
    f_outer, f_centroid = (d["results"]["modes"][0]["frequency_hz"] for d in (outer, centroid))
    assert f_outer > f_centroid


def test_section_file_with_hole_and_exports(tmp_path, capsys):
    sec = tmp_path / "sec.json"
    sec.write_text(json.dumps({
        "units": "mm",
        "points": [[-1.6, -0.5], [1.6, -0.5], [1.6, 0.5], [-1.6, 0.5]],
        "holes": [[[-0.5, -0.2], [0.5, -0.2], [0.5, 0.2], [-0.5, 0.2]]],
    }))
    vtu, stl = tmp_path / "m.vtu", tmp_path / "r.stl"
    code = main(["fea", "--section", str(sec), "--units", "mm", "--radius", "44.5mm", "--gap",
                 "10mm", "--bc", "clamped-free", "--modes", "2", "--size", "0.5mm", "--n-arc", "16",
                 "--vtu", str(vtu), "--stl", str(stl)])
    assert code == 0
    text = capsys.readouterr().out
    assert "wedge18" in text and "clamped-free" in text
    mesh = meshio.read(vtu)
    assert "mode_1" in mesh.point_data and "mode_2" in mesh.point_data
    # the frequencies promised as field data are in the file, as printed
    printed = [float(line.split()[1]) for line in text.splitlines()
               if line.split() and line.split()[0] in ("1", "2")]
    assert mesh.field_data["frequency_hz"] == pytest.approx(printed, abs=1e-4)
    surf = trimesh.load(stl)
    assert surf.is_watertight


@pytest.mark.parametrize(
    ("extra", "msg"),
    [
        (["--gap", "300"], "circumference"),
        (["--radius", "-1"], "positive"),
        (["--radius", "44.5furlong"], "unknown length units"),
        (["--clamp-arc", "5 parsecs"], "--clamp-arc"),
    ],
)
def test_errors_exit_2(extra, msg, capsys):
    argv = list(RECT)
    if extra[0] in argv:            # the bad value in place of the good one (an option
        i = argv.index(extra[0])    # given twice is refused as such)
        argv[i:i + 2] = extra
    else:
        argv += extra
    assert main(argv) == 2
    assert msg in capsys.readouterr().err


def test_bad_section_file(tmp_path, capsys):
    sec = tmp_path / "bad.json"
    sec.write_text(json.dumps({"units": "m", "points": [[0, 0], [1, 0], [2, 0]]}))
    assert main(["fea", "--section", str(sec), "--radius", "0.04", "--gap", "0.01"]) == 2
    assert "zero area" in capsys.readouterr().err
    sec.write_text("{not json")
    assert main(["fea", "--section", str(sec), "--radius", "0.04", "--gap", "0.01"]) == 2
    assert "not valid JSON" in capsys.readouterr().err

    assert main(["fea", "--section", "no_such_ring", "--radius", "0.04", "--gap", "0.01"]) == 2
    err = capsys.readouterr().err
    assert "no such file and not a shipped section" in err and "paper_table3" in err
    sec = tmp_path / "ring.step"
    sec.write_text("x")
    assert main(["fea", "--section", str(sec), "--radius", "0.04", "--gap", "0.01"]) == 2
    assert "unknown section file type" in capsys.readouterr().err


def _fea_json(capsys, *args):
    assert main(["fea", *args, "--radius", "44.5mm", "--radius-is", "outer",
                 "--gap", "12mm", "--mesh", "coarse", "--modes", "3", "--json",
                 "--no-estimate"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("name", ["keystone", "napier"])
def test_shipped_dxf_and_svg_drawings(name, capsys):
    """keystone.dxf and napier.svg through the readers: by file path and by library name,
    the same modes; the outer radius is converted with the drawing's exact centroid."""
    from importlib import resources

    from ringsuite.section import library_section, section_properties

    ext = {"keystone": "dxf", "napier": "svg"}[name]
    path = LIBRARY / f"{name}.{ext}"
    with resources.as_file(path) as real:
        by_file = _fea_json(capsys, "--section", str(real), "--n-arc", "8")
    by_name = _fea_json(capsys, "--section", name, "--n-arc", "8")
    assert by_file["ring"]["section"] == by_name["ring"]["section"] == name
    f_file = [m["frequency_hz"] for m in by_file["results"]["modes"]]
    f_name = [m["frequency_hz"] for m in by_name["results"]["modes"]]
    assert f_file == pytest.approx(f_name, rel=1e-7)
    sec = library_section(name)
    props = section_properties(sec, rtol=1e-3)
    r_c = 44.5e-3 - (sec.outer[:, 0].max() - props.centroid[0])
    assert by_file["ring"]["radius_m"] == pytest.approx(r_c, rel=1e-12)
    assert by_file["results"]["rigid_body_modes"] == 6 and by_file["results"]["n_dof"] > 0
    assert by_file["results"]["modes"][0]["kind"] == "out-of-plane"


def test_section_units_override(tmp_path, capsys):
    """The same rectangle written in metres, read with --units m (the drawing's units)
    from a file that claims mm, and given by --rect: identical modes."""
    sec = tmp_path / "rect.json"
    sec.write_text(json.dumps({"units": "mm", "outer": [[0, 0], [3.244e-3, 0],
                                                         [3.244e-3, 1.067e-3], [0, 1.067e-3]]}))
    a = _fea_json(capsys, "--section", str(sec), "--units", "m")
    b = _fea_json(capsys, "--rect", "3.244mm", "1.067mm")
    assert [m["frequency_hz"] for m in a["results"]["modes"]] == pytest.approx(
        [m["frequency_hz"] for m in b["results"]["modes"]], rel=1e-7)


def test_modes_and_fea_print_the_same_keys(capsys):
    """`ringsuite modes --json` (beam) and `ringsuite fea --json` (solid) share one schema:
    the same top-level keys, mode keys and fraction keys; model extras under "extras",
    fea-only data under one dedicated key ("error_estimate", absent with --no-estimate)."""
    ring = ["--radius", "44.5mm", "--gap", "10mm"]
    assert main(["modes", "--section", "paper_rectangle", *ring, "--modes", "3",
                 "--json"]) == 0
    beam = json.loads(capsys.readouterr().out)
    assert main(["fea", "--section", "paper_rectangle", "--radius", "44.5mm",
                 "--gap", "10mm", "--mesh", "coarse", "--modes", "3", "--json"]) == 0
    solid = json.loads(capsys.readouterr().out)
    assert main(["fea", "--section", "paper_rectangle", "--radius", "44.5mm",
                 "--gap", "10mm", "--mesh", "coarse", "--modes", "3", "--json",
                 "--no-estimate"]) == 0
    single = json.loads(capsys.readouterr().out)
    assert set(beam) == set(solid) == set(single)          # one top-level layout
    beam_r, solid_r, single_r = beam["results"], solid["results"], single["results"]
    assert (beam_r["model"], solid_r["model"]) == ("beam", "solid")
    assert set(beam_r) == set(single_r)
    assert set(solid_r) - set(beam_r) == {"error_estimate"} and set(beam_r) <= set(solid_r)
    assert set(single["results"]["modes"][0]) == set(solid["results"]["modes"][0])
    assert set(beam["ring"]) == set(solid["ring"])
    assert len(beam["results"]["modes"]) == len(solid["results"]["modes"]) == 3
    for mb, ms in zip(beam["results"]["modes"], solid["results"]["modes"], strict=True):
        assert set(mb) == set(ms) == {"frequency_hz", "kind", "fractions", "extras"}
        assert list(mb["fractions"]) == list(ms["fractions"])
    assert set(beam["results"]["modes"][0]["extras"]) == {"strain_energy", "model_error"}
    assert 0.0 < beam["results"]["modes"][0]["extras"]["model_error"] < 0.01
    assert set(solid["results"]["modes"][0]["extras"]) == {"residual_fraction"}
    assert "element_type" in solid_r["extras"] and "discretisation" in beam_r["extras"]
    # the same ring, the same physics: the first mode agrees to the solid's coarse mesh
    assert beam["results"]["modes"][0]["kind"] == solid["results"]["modes"][0]["kind"]
    assert beam["results"]["modes"][0]["frequency_hz"] == pytest.approx(
        solid["results"]["modes"][0]["frequency_hz"], rel=0.02)


def test_tol_refines_and_json_carries_estimates(tmp_path, capsys):
    deck = tmp_path / "ring.inp"
    args = [*RECT, "--json", "--tol", "3e-3", "--ccx", str(deck)]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    est = out["results"]["error_estimate"]
    assert est["converged"] and est["tol"] == 3e-3 and len(est["rungs"]) >= 3
    assert len(est["error_estimate_hz"]) == len(est["relative_error_estimate"]) == len(
        out["results"]["modes"])
    for m, e, r in zip(out["results"]["modes"], est["error_estimate_hz"],
                       est["relative_error_estimate"], strict=True):
        assert 0 <= r <= 3e-3
        assert e == pytest.approx(r * m["frequency_hz"])
    # rungs fall monotonically toward the converged value
    f1 = [r["frequencies_hz"][0] for r in est["rungs"]]
    assert all(a > b for a, b in itertools.pairwise(f1))
    # each rung's wall and CPU time under timings_s, not in results
    cpu = out["timings_s"]["rungs_cpu"]
    assert len(cpu) == len(out["timings_s"]["rungs"]) == len(est["rungs"])
    assert all(c > 0 for c in cpu) and "cpu_seconds" not in est["rungs"][0]
    text = deck.read_text()
    assert "*FREQUENCY" in text and "C3D20R" in text


def test_text_output_shows_estimates(capsys):
    assert main(RECT) == 0
    text = capsys.readouterr().out
    assert "± est [Hz]" in text and "error estimate" in text
    assert main([*RECT, "--no-estimate"]) == 0
    assert "error estimate" not in capsys.readouterr().out


def test_unconverged_modes_are_flagged(capsys):
    """The coarse preset's two-rung estimate puts even mode 1 above 1 % (docs/solid_fea.md):
    the table is printed and stderr says which modes are loose."""
    assert main([*RECT, "--mesh", "coarse", "--modes", "3"]) == 0
    cap = capsys.readouterr()
    assert "warning: 3 of 3 modes (from mode 1)" in cap.err and "above 1%" in cap.err
    assert cap.out.count("-plane") == 3
    # each frequency to the digits its estimate determines: the same decimal as the
    # estimate, itself one or two significant figures (before: "82.5967 ± 7.4137")
    for row in (ln.split() for ln in cap.out.splitlines() if ln.endswith(
            tuple("0123456789")) and "-plane" in ln):
        f, e = row[1], row[2]
        decimals = len(f.partition(".")[2])
        assert decimals == len(e.partition(".")[2]), row
        assert len(e.replace(".", "").strip("0")) <= 2, row


def test_closed_ring_prints_its_error_estimate(capsys):
    """``--bc closed --gap 0``: six rigid modes, double pairs, the estimate of every mode (a
    pair's two members alike) in the text table and the JSON, bc echoed."""
    closed = ["fea", "--rect", "2mm", "1.5mm", "--radius", "100mm", "--gap", "0", "--bc",
              "closed", "--mesh", "medium", "--modes", "4"]
    assert main(closed) == 0
    text = capsys.readouterr().out
    assert "closed" in text and "6 rigid-body modes" in text and "error estimate" in text
    assert main([*closed, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["inputs"]["bc"] == "closed" and out["results"]["bc"] == "closed"
    assert out["ring"]["gap_m"] == 0.0 and out["results"]["rigid_body_modes"] == 6
    f = [m["frequency_hz"] for m in out["results"]["modes"]]
    est = out["results"]["error_estimate"]["relative_error_estimate"]
    assert f[0] == pytest.approx(f[1], rel=1e-6) and f[2] == pytest.approx(f[3], rel=1e-6)
    assert est[0] == pytest.approx(est[1], rel=1e-3) and 0 < est[0] < 0.05
    kinds = [m["kind"] for m in out["results"]["modes"]]
    assert kinds[0] == kinds[1] and kinds[2] == kinds[3]


def _nastran_spc1_nodes(text):
    """The node ids of the deck's SPC1 card (small fields, ``+`` continuations)."""
    lines = text.splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("SPC1"))
    card = [lines[start], *itertools.takewhile(lambda ln: ln.startswith("+"),
                                               lines[start + 1:])]
    fields = [ln[k:k + 8].strip() for ln in card for k in range(8, len(ln), 8)]
    assert fields[:2] == ["1", "123"]   # the SPC set, the three translations
    return sorted(int(f) for f in fields[2:])


def test_nastran_and_ccx_decks_write_the_same_ring(tmp_path, capsys):
    """``--nastran`` and ``--ccx`` of one run: the same nodes (coordinates read back by
    meshio from both), the same elements node for node, the same clamped nodes, on a
    clamped-free ring with a clamp arc."""
    import numpy as np

    argv = [*RECT, "--bc", "clamped-free", "--clamp-arc", "5mm", "--no-estimate"]
    assert main([*argv, "--nastran", str(tmp_path / "r.bdf"),
                 "--ccx", str(tmp_path / "r.inp")]) == 0
    err = capsys.readouterr().err
    assert f"wrote {tmp_path / 'r.bdf'}" in err and f"wrote {tmp_path / 'r.inp'}" in err
    nas = meshio.read(tmp_path / "r.bdf", file_format="nastran")
    inp = meshio.read(tmp_path / "r.inp", file_format="abaqus")
    np.testing.assert_allclose(nas.points, inp.points, rtol=0, atol=1e-13)
    (a,), (b,) = nas.cells, inp.cells
    assert a.type == b.type == "hexahedron20"
    # both in VTK's order after meshio's readers (C3D20 is VTK's order; CHEXA20 is
    # permuted by meshio's own table): the same nodes in the same places
    np.testing.assert_array_equal(a.data, b.data)
    ccx_clamped = sorted(int(i) for i in inp.point_sets["NCLAMP"] + 1)
    assert _nastran_spc1_nodes((tmp_path / "r.bdf").read_text()) == ccx_clamped
