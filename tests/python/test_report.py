"""The pipeline's report in a real browser: headless Chromium (Debian's `chromium`) loads
report.html from disk with no console messages (no errors, nothing fetched) and every figure
renders (the page's own check writes data-rendered = data-figures on <body>); the docs
screenshot step writes a PNG.

Run by tests/run-all.sh after `cargo build --release`; GRAINKIT_BIN overrides the binary."""
import html
import json
import os
import pathlib
import re
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("GRAINKIT_BIN", str(ROOT / "target" / "release" / "grainkit"))
BROWSER = shutil.which("chromium") or shutil.which("chromium-browser")


RUNS = {
    # The built-in crushed grains, reduced.
    "built-in": ["--grains", "30", "--dem-grains", "12", "--max-time", "0.6"],
    # Real gravel end to end: the 16 NIST particles bundled with grainkit, 64 DEM grains.
    "nist-gravel": ["--example", "nist-gravel"],
}


_runs = {}


def pipeline(name, tmp_path_factory):
    """The run `name` of RUNS (once per module): its folder and summary."""
    if name not in _runs:
        out = tmp_path_factory.mktemp(name)
        run = subprocess.run([BIN, "pipeline", *RUNS[name], "--out", str(out), "--json"],
                             check=True, capture_output=True, text=True)
        _runs[name] = (out, json.loads(run.stdout))
    return _runs[name]


@pytest.fixture(scope="module", params=list(RUNS))
def report(request, tmp_path_factory):
    assert BROWSER, "chromium is not installed (tests/run-all.sh installs it with apt)"
    return pipeline(request.param, tmp_path_factory)


def test_the_nist_example_converges_at_every_stage(tmp_path_factory):
    """POD, generation, descriptors, meshing and DEM on real gravel, every stage
    converged (no warning), the DEM at equilibrium with a plausible solid fraction, in a cell
    sized to the grains (Ouhbi et al.'s grains per D² of section and stress)."""
    out, s = pipeline("nist-gravel", tmp_path_factory)
    assert s["grains"] == 16 and s["skipped"] == [], s["skipped"]
    inputs = sorted(p.name for p in (out / "input").iterdir())
    assert inputs[-1] == "LICENSE" and len(inputs) == 17
    assert s["warnings"] == [], s["warnings"]
    d = s["dem"]
    assert d["grains"] == 64 and d["equilibrium"], d
    assert 0.45 <= d["solid_fraction"] <= 0.70, d["solid_fraction"]
    cell = d["cell"]
    assert not cell["periodic_minimum"] and abs(cell["grains_per_d2"] - 2.1544) < 1e-3, cell
    assert abs(d["force"] / cell["side"] ** 2 - 500 / 0.09) < 1e-6
    # The walls carry the force at the end (equilibrium's own criterion, 2 %).
    assert all(abs(f / d["force"] - 1) < 0.02 for f in d["wall_forces"]), d["wall_forces"]
    # NIST gravel is about 12.8 mm across (mean volume-equivalent diameter).
    assert 0.011 < cell["diameter"] < 0.014, cell


def test_the_report_loads_without_console_messages_and_renders_every_plot(report):
    out, summary = report
    page = out / "report.html"
    r = subprocess.run([BROWSER, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr",
                        "--v=0", "--virtual-time-budget=5000", "--dump-dom", page.as_uri()],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    console = [l for l in r.stderr.splitlines() if ":CONSOLE" in l]
    assert console == [], console
    body = re.search(r"<body([^>]*)>", r.stdout).group(1)
    attrs = dict(re.findall(r'data-(\w+)="([^"]*)"', body))
    assert int(attrs["figures"]) == summary["figures"] >= 25
    assert attrs["rendered"] == attrs["figures"], attrs
    assert attrs["errors"] == "0"
    # What did not converge is listed first, as summary.json lists it (the short built-in run
    # ends at its time limit, so the DEM's warning is there).
    assert any(w.startswith("DEM: no equilibrium") for w in summary["warnings"]) == (
        not summary["dem"]["equilibrium"])
    if summary["warnings"]:
        box = re.search(r'<div class="warnings"[^>]*>(.*?)</div>', r.stdout, re.S)
        items = [html.unescape(i) for i in re.findall(r"<li>(.*?)</li>", box.group(1))]
        assert items == summary["warnings"]
        assert box.start() < r.stdout.index("<section")
    else:
        assert 'class="warnings"' not in r.stdout
    # Every figure the report promises is in the rendered DOM.
    for fig in ["fig-epsilon", "fig-mode1", "fig-mode2", "fig-mode3", "fig-pdf-volume",
                "fig-pdf-sphericity", "fig-large-faces", "fig-zeta", "fig-mesh-alpha", "fig-mesh-loop",
                "fig-mesh-decimated_1000", "fig-mesh-decimated_100", "fig-mesh-hull", "fig-dem-rho",
                "fig-dem-z", "fig-dem-k", "fig-dem-forces", "fig-dem-connectivity"]:
        assert f'id="{fig}"' in r.stdout, fig


def test_the_screenshot_step_writes_a_png(report, tmp_path):
    out, _ = report
    png = tmp_path / "report.png"
    subprocess.run([str(ROOT / "scripts" / "report-screenshot.sh"), str(out / "report.html"), str(png), "1200"],
                   check=True, capture_output=True, text=True, timeout=120)
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 50_000
