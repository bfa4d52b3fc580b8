"""hb.tolerance: the CLI's numbers, bad arguments, a Dask LocalCluster equal to local
threads, resume from out=, and percentile intervals narrowing as 1/√K."""

import json
import math
import subprocess

import pytest

import herringbone as hb

# Grade 8 (the widest of the study) on the 12-DOF case with LTCA mesh stiffness.
CASE = "paper000_contact_ratio_330.toml"
K = 8


@pytest.fixture(scope="module")
def case(examples):
    return hb.Case.load(str(examples / CASE))


@pytest.fixture(scope="module")
def local(case):
    return hb.tolerance(case, grade=8, samples=K, seed=4, max_workers=2)


def test_bad_arguments(case):
    for kw in ({"grade": 0}, {"grade": 12}, {"grade": 6.5}, {"samples": 0}, {"seed": -1}):
        args = {"grade": 6, "samples": 3, "seed": 0, **kw}
        with pytest.raises(hb.InputError) as e:
            hb.tolerance(case, **args)
        # The message names the argument and its value.
        (name, value), = kw.items()
        assert name in str(e.value) and repr(value) in str(e.value)


def test_native_summary_refuses_malformed_points(case):
    study = case.with_values({"deviations.grade": 6, "deviations.seed": 0})
    for bad in ("not json", "{}", '[{"result": {}}]'):
        with pytest.raises(hb.InputError) as e:
            hb._native.tolerance_summary(study, 6, 0, bad)
        assert "points_json" in str(e.value)
    with pytest.raises(hb.InputError):
        hb._native.tolerance_summary(study, 12, 0, "[]")


def test_study_has_every_part(case, local):
    s = local.summary
    assert s["grade"] == 8 and s["seed"] == 4 and s["samples"] == K and not s["failed"]
    keys = [o["key"] for o in s["outputs"]]
    assert keys[:3] == ["rms_mesh_acceleration_m_s2", "rms_axial_acceleration_m_s2",
                        "dynamic_factor"]
    # The outputs: peak root stress (derived per sample) and the 12-DOF run's
    # own dynamic bearing forces, per body and the gear's net axial force.
    for k in ("peak_root_stress_pinion_mpa", "peak_root_stress_gear_mpa",
              "peak_bearing_force_n", "peak_axial_bearing_force_n",
              "peak_bearing_force_pinion_n", "peak_bearing_force_gear_n",
              "peak_net_axial_bearing_force_gear_n"):
        assert k in keys, k
    # The pinion floats axially: the gear's axial peak is the all-bearings one by
    # construction, listed once and said so.
    assert "peak_axial_bearing_force_gear_n" not in keys
    assert any("`peak_axial_bearing_force_n` stands for `peak_axial_bearing_force_gear_n`"
               in n for n in s["notes"])
    # They are each sample's run values as they are (not the quasi-static cos β W_max).
    fb = keys.index("peak_bearing_force_n")
    runs = local.frame.set_index("deviations.sample")["peak_bearing_force_n"]
    for r in s["rows"]:
        assert r["outputs"][fb] == runs[r["sample"]]
    assert any("from the run" in n for n in s["notes"])
    assert not any("quasi-static" in n for n in s["notes"])
    # Sanity band: the bearings carry the mesh force's line-of-action part cos β W plus
    # the bodies' dynamics; a factor 2 either way would be a unit or sign error.
    beta = math.radians(case.to_dict()["pair"]["helix_angle_deg"])
    w = keys.index("max_dynamic_mesh_force_n")
    for r in s["rows"]:
        assert 0.5 < r["outputs"][fb] / (math.cos(beta) * r["outputs"][w]) < 2.0
    # Root stresses in MPa: paper 000's pair at its torque gives σ_F ≈ 45-85 MPa over
    # grades 6-8 (measured); the band 20-2000 MPa admits any load factors of ISO 6336
    # while a unit error (Pa, kPa, N/mm vs mm) would be off by 10^3 or 10^6.
    for k in ("peak_root_stress_pinion_mpa", "peak_root_stress_gear_mpa"):
        o = s["outputs"][keys.index(k)]
        assert 20 < o["min"] <= o["max"] < 2000, (k, o["min"], o["max"])
    rms = s["outputs"][0]
    # Drawn deviations change the result: not every sample is the same gearbox.
    assert rms["sd"] > 0 and rms["n"] == K
    for q in rms["quantiles"]:
        assert q["ci_low"] <= q["estimate"] <= q["ci_high"]
    assert len(s["rows"]) == K and len(s["features"]) == 12
    assert all(c.get("spearman") is None or -1 <= c["spearman"] <= 1 for c in s["correlations"])
    df = local.percentiles()
    assert set(df["p"]) == {0.05, 0.5, 0.95}
    assert local.correlations().shape == (len(keys), 12)


def test_equals_the_cli(case, local, cli, examples, tmp_path):
    out = subprocess.run([str(cli), "tolerance", str(examples / CASE), "--grade", "8",
                          "--samples", str(K), "--seed", "4", "--json", "--quiet"],
                         capture_output=True, text=True, check=True)
    c = json.loads(out.stdout)
    for a, b in zip(c["outputs"], local.summary["outputs"]):
        assert a["key"] == b["key"]
        assert a["mean"] == b["mean"] and a["quantiles"] == b["quantiles"]
    assert c["correlations"] == local.summary["correlations"]


def test_resume_from_out(case, local, tmp_path):
    first = hb.tolerance(case, grade=8, samples=K, seed=4, out=str(tmp_path), max_workers=2)
    again = hb.tolerance(case, grade=8, samples=K, seed=4, out=str(tmp_path), max_workers=2)
    assert again.summary["resumed"] == K
    assert again.summary["outputs"] == first.summary["outputs"] == local.summary["outputs"]
    # tolerance.json is committed with the sweep's files: listed in the run's manifest
    # (a later sweep into the directory keeps it as part of the run) and the summary.
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert "tolerance.json" in [f["path"] for f in manifest["files"]]
    assert json.loads((tmp_path / "tolerance.json").read_text()) == again.summary


def test_dask_local_cluster_equals_local(case, local):
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    try:
        with distributed.Client(cluster) as client:
            d = hb.tolerance(case, grade=8, samples=K, seed=4, client=client)
    finally:
        cluster.close()
    assert d.summary["outputs"] == local.summary["outputs"]


def test_interval_width_falls_as_one_over_sqrt_k(case):
    """The order-statistic interval of the median spans ≈ 2·1.96·√(K/4) order
    statistics: with K and 4K samples of the same study its rank span doubles while
    the values' spacing quarters, so the width halves (checked on the ranks, which
    are exact: u − l from the binomial)."""
    def span(k):
        # The ranks of the interval's ends in a study's sorted outputs.
        s = json.loads(hb._native.tolerance_summary(
            case.with_values({"deviations.grade": 6, "deviations.seed": 0}), 6, 0,
            json.dumps([{"sample": i, "result": {"rms_mesh_acceleration_m_s2": float(i)},
                         "error": None} for i in range(k)])))
        q = s["outputs"][0]["quantiles"][1]
        return q["ci_high"] - q["ci_low"]  # values = ranks - 1
    for k in (100, 400, 1600):
        w = span(k)
        # u − l ≈ 2·1.96·√(k/4) + 1.
        assert abs(w - 1.96 * math.sqrt(k)) <= 3, (k, w)
    assert abs(span(1600) / span(400) - 2) < 0.1
