"""The 3D view (pyhhpso.viz.view3d, `hhpso view`, `--view`): its layers and counts, the
bounds on what it draws, its coordinates, the hover numbers, bad input, and the written
file opened in a real browser (headless Chromium through selenium)."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from clitools import assert_one_line_error, run

import pyhhpso

plotly = pytest.importorskip("plotly", reason="the [view] extra (plotly) is not installed")

from pyhhpso.viz import view3d, view_meshes  # noqa: E402
from pyhhpso.viz.explain import explain_waypoints  # noqa: E402
from pyhhpso.viz.view3d import view  # noqa: E402

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"


def every_shape_world() -> pyhhpso.Scenario:
    """Scenario 4 (terrain, 20 radars, 20 missiles, 20 boxes) with a cylinder on the
    start-goal line (no floor, a ceiling at 40 m) and a pentagon with a band of its own."""
    s = pyhhpso.load_scenario(4).copy()
    s.name = "every-shape"
    floor = float(s.terrain.min_height)
    cylinder = pyhhpso.NoFlyZone.cylinder(50.0, 50.0, 4.0, z_max=40.0)
    angles = np.linspace(0, 2 * np.pi, 5, endpoint=False)
    pentagon = pyhhpso.NoFlyZone.polygon(np.column_stack([75 + 4 * np.cos(angles),
                                                          25 + 4 * np.sin(angles)]),
                                         z_min=floor + 3.0, z_max=floor + 20.0)
    s.no_fly_zones = s.no_fly_zones + [cylinder, pentagon]
    return s


@pytest.fixture(scope="module")
def world():
    return every_shape_world()


@pytest.fixture(scope="module")
def plan(world):
    return pyhhpso.plan(world, seed=0)


@pytest.fixture(scope="module")
def flight(world, plan):
    from pyhhpso.flight import sim

    return sim.simulate(plan, world, "crazyflie")


def layers(fig) -> dict:
    return {t.meta["layer"]: t for t in fig.data}


# --- the figure ---------------------------------------------------------------------------

def test_every_layer_is_drawn_with_its_count(world, plan, flight):
    fig = view(world, plan=plan, flight=flight)
    by = layers(fig)
    assert {"terrain", "zones", "zone edges", "radars", "missiles", "start", "goal",
            "plan spline", "plan waypoints", "control polygon", "flight flown"} <= set(by)
    assert by["zones"].meta["count"] == len(world.no_fly_zones) == 22
    shapes = sorted({z.shape_name for z in world.no_fly_zones})
    assert shapes == ["box", "cylinder", "polygon"]
    assert by["radars"].meta["count"] == len(world.radars) == 20
    assert by["missiles"].meta["count"] == len(world.missiles) == 20
    # One dome a site, each of the same bounded facets; one prism a zone.
    dome = 2 * view_meshes.DOME_BANDS * view_meshes.DOME_SECTORS
    assert len(by["radars"].i) == dome * len(world.radars)
    assert len(by["missiles"].i) == dome * len(world.missiles)
    sides = [min(len(z.outline()), view_meshes.ZONE_MAX_SIDES) for z in world.no_fly_zones]
    assert len(by["zones"].x) == 2 * sum(sides)
    assert by["plan waypoints"].meta["count"] == len(plan.waypoints)
    # Each layer can be toggled: a legend entry for each legend group.
    groups = {t.legendgroup for t in fig.data}
    shown = {t.legendgroup for t in fig.data if t.showlegend is not False}
    assert groups == shown
    # The hover of every zone vertex names its zone and band.
    assert "no-fly zone 20 (cylinder), z -inf to 40 m" in by["zones"].hovertext


def test_prisms_are_cut_to_their_bands_and_capped_where_they_end(world):
    floor, ceiling = float(world.terrain.min_height), 60.0
    cylinder, pentagon = world.no_fly_zones[-2:]
    v, t = view_meshes.zone_prism(cylinder, floor, ceiling)
    assert len(v) == 2 * view_meshes.ZONE_MAX_SIDES  # the core's 64-gon, cut to 32 sides
    assert v[:, 2].min() == floor and v[:, 2].max() == 40.0
    assert len(t) == 2 * 32 + 30  # walls and the ceiling's cap; no floor (the zone goes on)
    v, t = view_meshes.zone_prism(pentagon, floor, ceiling)
    assert (v[:, 2].min(), v[:, 2].max()) == (pentagon.z_min, pentagon.z_max)
    assert len(t) == 2 * 5 + 2 * 3
    # The cap of a box sits inside its outline (a fan of a convex outline).
    box = world.no_fly_zones[0]
    v, t = view_meshes.zone_prism(box, floor, ceiling)
    assert len(t) == 2 * 4  # neither end inside [floor, ceiling]: walls only
    np.testing.assert_allclose(v[:4, :2], np.asarray(box.outline()))


def test_coordinates_are_scenario_metres_and_the_scale_is_stated(world, plan, flight):
    fig = view(world, plan=plan, flight=flight)
    by = layers(fig)
    w = np.asarray(plan.waypoints)
    got = np.column_stack([by["plan waypoints"].x, by["plan waypoints"].y,
                           by["plan waypoints"].z])
    np.testing.assert_array_equal(got, w)
    np.testing.assert_allclose([by["start"].x[0], by["start"].y[0], by["start"].z[0]],
                               world.start)
    # The crazyflie flies the world at 1:10: its positions are divided by 0.1.
    assert flight.trajectory.scale == pytest.approx(0.1)
    flown = np.column_stack([by["flight flown"].x, by["flight flown"].y, by["flight flown"].z])
    positions = np.asarray(flight.history["position"]) / 0.1
    np.testing.assert_allclose(flown[0], positions[0])
    np.testing.assert_allclose(flown[-1], positions[-1])
    assert np.abs(flown[:, :2] - w[:, :2].mean(axis=0)).max() < 100  # in the 100 m world
    assert by["flight flown"].meta["scale"] == pytest.approx(0.1)
    assert fig.layout.meta["scales"] == [pytest.approx(0.1)]
    assert "flown at scale 0.1" in fig.layout.title.text
    assert "scenario m" in fig.layout.title.text
    b = world.bounds
    assert list(fig.layout.scene.xaxis.range) == [b.x_min, b.x_max]
    surface = by["terrain"]
    assert (surface.x[0], surface.x[-1]) == (world.terrain.xs[0], world.terrain.xs[-1])
    # The tracking error colours the flown path, in the vehicle's metres.
    error = np.asarray(flight.history["tracking_error"])
    assert by["flight flown"].line.cmax == pytest.approx(error.max())


def test_hover_gives_the_cores_numbers_for_each_waypoint(world, plan):
    w = np.asarray(plan.waypoints)
    margins = explain_waypoints(world, w)
    assert [m.index for m in margins] == list(range(len(w)))
    i = len(w) // 2
    m = margins[i]
    window = pyhhpso.evaluate(world, w[i - 1:i + 2], strict=False)
    segment = pyhhpso.evaluate(world, w[i:i + 2], strict=False)
    assert m.constraints["g3_turn"] == window.g3_turn
    assert m.constraints["g4_altitude"] == window.g4_altitude
    assert m.constraints["g1_climb"] == segment.g1_climb
    assert m.clearance == pytest.approx(w[i, 2] - world.terrain.height(w[i, 0], w[i, 1]))
    assert m.closest == min(m.headroom, key=m.headroom.get)
    hover = layers(view(world, plan=plan))["plan waypoints"].hovertext
    assert hover[i].startswith(f"waypoint {i}<br>altitude {w[i, 2]:.1f} m, clearance "
                               f"{m.clearance:.1f} m")
    assert "closest to breaking" in hover[i] or "breaks" in hover[i]
    assert "(start)" in hover[0] and "(goal)" in hover[-1]
    # Through the cylinder on the start-goal line: the waypoint inside it breaks h1.
    line = np.linspace(world.start, world.goal, 11)
    line[5, 2] = 20.0
    inside = explain_waypoints(world, line)[5]
    assert inside.closest == "h1_nfz" and inside.broken
    assert "inside a no-fly zone" in inside.describe()[-1]


def test_a_mission_draws_its_legs_checkpoints_and_capture_spheres():
    from pyhhpso.flight import mission

    m = mission.fly_mission("1", "30,70,10; 75,85,10", vehicle="generic", seed=0)
    by = {}
    fig = view("1", mission=m)
    for t in fig.data:
        by.setdefault(t.meta["layer"], []).append(t)
    assert len(by["mission leg"]) == len(m.legs) == 2
    assert by["checkpoints"][0].meta["count"] == 2
    assert list(by["checkpoints"][0].text) == ["A", "B"]
    spheres = by["capture spheres"][0]
    assert spheres.meta["count"] == 2
    assert len(spheres.i) == 2 * 2 * (2 * view_meshes.DOME_BANDS) * view_meshes.DOME_SECTORS
    # The spheres have the capture radius about each checkpoint.
    v = np.column_stack([spheres.x, spheres.y, spheres.z])[: len(spheres.x) // 2]
    radius = np.linalg.norm(v - m.checkpoints[0], axis=1)
    np.testing.assert_allclose(radius, m.capture_radius, rtol=1e-5)  # float32 meshes


# --- bounds -------------------------------------------------------------------------------

def _bilinear(xs, ys, grid, x, y):
    i = np.clip(np.searchsorted(xs, x) - 1, 0, len(xs) - 2)
    j = np.clip(np.searchsorted(ys, y) - 1, 0, len(ys) - 2)
    tx = (x - xs[i]) / (xs[i + 1] - xs[i])
    ty = (y - ys[j]) / (ys[j + 1] - ys[j])
    return ((1 - tx) * (1 - ty) * grid[j, i] + tx * (1 - ty) * grid[j, i + 1]
            + (1 - tx) * ty * grid[j + 1, i] + tx * ty * grid[j + 1, i + 1])


def test_a_2km_world_is_drawn_within_the_bound_and_never_below_its_terrain():
    from pyhhpso.bench.hard_worlds import generate_world

    s = generate_world("large", 1.0, seed=0).scenario
    t = s.terrain
    full = 2 * (t.rows - 1) * (t.cols - 1)
    assert full > 10 * view_meshes.TERRAIN_MAX_TRIANGLES  # 2 km at 5 m: the bound must bite
    xs, ys, heights, stride = view_meshes.decimated_terrain(s)
    drawn = 2 * (len(xs) - 1) * (len(ys) - 1)
    assert drawn <= view_meshes.TERRAIN_MAX_TRIANGLES
    assert stride > 1 and view_meshes.decimation_stride(t.rows, t.cols) == stride
    # The smallest stride within the bound: one less exceeds it.
    coarser = view_meshes._kept(t.rows, stride - 1), view_meshes._kept(t.cols, stride - 1)
    assert 2 * (coarser[0] - 1) * (coarser[1] - 1) > view_meshes.TERRAIN_MAX_TRIANGLES
    assert (xs[0], xs[-1], ys[0], ys[-1]) == (t.xs[0], t.xs[-1], t.ys[0], t.ys[-1])
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(xs[0], xs[-1], 5000), rng.uniform(ys[0], ys[-1], 5000),
                           np.zeros(5000)])
    surface = _bilinear(xs, ys, heights, pts[:, 0], pts[:, 1])
    assert (surface >= np.asarray(t.heights(pts)).ravel() - 1e-9).all()
    fig = view(s)
    assert layers(fig)["terrain"].meta["triangles"] == drawn
    # Many hazards, still a handful of traces.
    assert len(fig.data) <= 8


def test_flown_paths_keep_at_most_the_bound_and_their_error_peaks():
    n = 3 * view_meshes.PATH_MAX_POINTS + 17
    error = np.zeros(n)
    error[1234] = 5.0
    keep = view_meshes.decimate_path(np.zeros((n, 3)), error)
    assert len(keep) <= view_meshes.PATH_MAX_POINTS
    assert keep[0] == 0 and keep[-1] == n - 1 and 1234 in keep
    assert (np.diff(keep) > 0).all()
    assert len(view_meshes.decimate_path(np.zeros((10, 3)), np.zeros(10))) == 10


def test_decimation_stride_is_one_for_the_paper_worlds(world):
    t = world.terrain
    xs, ys, heights, stride = view_meshes.decimated_terrain(world)
    assert stride == 1 and heights.shape == (t.rows, t.cols)
    np.testing.assert_array_equal(heights, t.grid)
    assert view_meshes.decimated_terrain(pyhhpso.load_scenario(1))[3] == 0  # flat: 2 triangles


# --- files and the CLI --------------------------------------------------------------------

@pytest.fixture(scope="module")
def files(tmp_path_factory, world, plan, flight):
    from pyhhpso.flight import sim

    folder = tmp_path_factory.mktemp("view")
    world.save(str(folder / "world.json"))
    (folder / "plan.json").write_text(plan.to_json())
    sim.write_flight_csv(folder / "flight.csv", flight)
    other = pyhhpso.plan(pyhhpso.load_scenario(1), seed=0)
    (folder / "plan1.json").write_text(other.to_json())
    return folder


def test_hhpso_view_writes_one_self_contained_file(files):
    out = files / "view.html"
    r = run("view", files / "world.json", "--plan", files / "plan.json", "--flight",
            files / "flight.csv", "-o", out)
    assert r.code == 0, r.err
    assert r.err.strip() == f"wrote {out}"
    html = out.read_text(encoding="utf-8")
    assert 'id="hhpso-view"' in html
    assert "<script src=" not in html  # plotly.js is inside, nothing fetched
    assert len(html) > 3_000_000


def test_the_flight_csv_gives_back_the_scale_and_path(files, world, flight):
    flown = view3d.read_flight_csv(files / "flight.csv", world)
    assert flown.scale == pytest.approx(0.1)
    np.testing.assert_allclose(flown.position, np.asarray(flight.history["position"]) / 0.1)


def test_a_plan_of_another_scenario_is_refused(files):
    out = files / "refused.html"
    r = run("view", files / "world.json", "--plan", files / "plan1.json", "-o", out)
    assert_one_line_error(r, "plan1.json", "'scenario1'", "'every-shape'")
    assert not out.exists()


def test_a_flight_csv_without_its_columns_is_refused(files):
    text = (files / "flight.csv").read_text().splitlines()
    header = text[0].split(",")
    keep = [k for k, h in enumerate(header) if h not in ("error", "z_ref")]
    bad = files / "bad.csv"
    bad.write_text("\n".join(",".join(line.split(",")[k] for k in keep) for line in text[:50]))
    out = files / "refused.html"
    r = run("view", files / "world.json", "--flight", bad, "-o", out)
    assert_one_line_error(r, "bad.csv", "missing column(s) z_ref, error")
    assert not out.exists()
    # A flight of another scenario starts elsewhere.
    r = run("view", "1", "--flight", files / "flight.csv", "-o", out)
    assert_one_line_error(r, "flight.csv", "not scenario1's start")
    assert not out.exists()


@pytest.mark.parametrize("bad, says", [("no/such/dir/view.html", "no such directory"),
                                       ("view.png", "a view is an .html file")])
def test_an_output_that_cannot_be_written_is_refused_before_the_work(files, bad, says):
    r = run("view", "4", "-o", files / bad)
    assert_one_line_error(r, says)
    plan_out = files / "never.json"
    r = run("plan", "--scenario", "4", "-o", plan_out, "--view", files / bad)
    assert_one_line_error(r, "--view", says)
    assert not plan_out.exists()
    for command in (["mission", "--checkpoints", "30,70,10"], ["fly"],
                    ["simulate", files / "plan.json"]):
        r = run(*command, "--view", files / bad)
        assert_one_line_error(r, "--view", says)


def test_a_file_in_place_of_the_folder_is_refused(files):
    r = run("view", "4", "-o", files / "plan.json" / "view.html")
    assert_one_line_error(r, "no such directory")


def test_plan_and_simulate_write_the_view_beside_their_outputs(files, tmp_path):
    r = run("plan", "--scenario", "4", "-o", tmp_path / "p.json", "--view", tmp_path / "p.html")
    assert r.code == 0, r.err
    assert (tmp_path / "p.json").exists() and "wrote view" in r.err
    html = (tmp_path / "p.html").read_text(encoding="utf-8")
    assert "plan waypoints" in html and "closest to breaking" in html
    r = run("simulate", tmp_path / "p.json", "-o", tmp_path / "f.csv", "--view",
            tmp_path / "f.html", "--json")
    assert r.code == 0, r.err
    assert (tmp_path / "f.csv").exists() and "flight flown" in (tmp_path / "f.html").read_text()


def test_a_failed_view_leaves_no_file_behind(files, tmp_path, monkeypatch):
    def broken(*args, **kwargs):
        raise ValueError("the view broke")

    monkeypatch.setattr(view3d, "write_view", broken)
    r = run("simulate", files / "plan.json", "--scenario", files / "world.json", "-o",
            tmp_path / "f.csv", "--plot", tmp_path / "f.png", "--view", tmp_path / "f.html")
    assert_one_line_error(r, "the view broke")
    assert list(tmp_path.iterdir()) == []


def test_mission_writes_the_view(tmp_path):
    r = run("mission", "--checkpoints", "30,70,10;75,85,10", "-o", tmp_path / "m.csv",
            "--view", tmp_path / "m.html", "--json")
    assert r.code == 0, r.err
    html = (tmp_path / "m.html").read_text(encoding="utf-8")
    assert "capture spheres" in html and "leg 1 plan" in html
    # The mission's CSV and checkpoints give the view again.
    r = run("view", "1", "--mission", tmp_path / "m.csv", "--checkpoints", "30,70,10;75,85,10",
            "-o", tmp_path / "again.html")
    assert r.code == 0, r.err
    assert "capture spheres" in (tmp_path / "again.html").read_text(encoding="utf-8")


# --- a real browser -----------------------------------------------------------------------

def _chromium_missing() -> str | None:
    for path in (CHROMIUM, CHROMEDRIVER):
        if not Path(path).exists():
            return f"{path} is not installed (Debian's chromium and chromium-driver)"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed"
    return None


@pytest.fixture(scope="module")
def browser():
    missing = _chromium_missing()
    if missing:
        pytest.skip(f"no headless browser: {missing}")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM  # the installed one: selenium-manager stays offline
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                "--window-size=1100,850", "--enable-unsafe-swiftshader", "--use-angle=swiftshader"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    yield driver
    driver.quit()


def test_the_view_renders_in_headless_chromium(browser, files):
    from matplotlib import image
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    out = files / "browser.html"
    r = run("view", files / "world.json", "--plan", files / "plan.json", "--flight",
            files / "flight.csv", "-o", out)
    assert r.code == 0, r.err
    browser.get(out.resolve().as_uri())
    # Rendered: plotly has laid the figure out and drawn its WebGL scene.
    WebDriverWait(browser, 60).until(lambda d: d.execute_script(
        "const g = document.getElementById('hhpso-view');"
        "return !!(g && g._fullLayout && g._fullLayout.scene && g._fullLayout.scene._scene"
        " && document.querySelector('#hhpso-view canvas'));"))
    traces = browser.execute_script("return document.getElementById('hhpso-view').data.length")
    assert traces == len(view(files / "world.json", plan=files / "plan.json",
                              flight=files / "flight.csv").data)
    legend = browser.find_elements(By.CSS_SELECTOR, "#hhpso-view .legend .traces")
    assert len(legend) >= 8
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert errors == []
    canvas = browser.find_element(By.CSS_SELECTOR, "#hhpso-view .gl-container canvas")
    pixels = image.imread(io.BytesIO(canvas.screenshot_as_png), format="png")[..., :3]
    assert pixels.shape[0] > 100 and pixels.shape[1] > 100
    background = pixels[2, 2]
    drawn = np.any(np.abs(pixels - background) > 0.05, axis=2).mean()
    colours = len(np.unique((pixels * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    assert drawn > 0.1 and colours > 50, (drawn, colours)


def test_the_static_png_is_the_same_scene(world, plan, tmp_path):
    missing = _chromium_missing()
    if missing:
        pytest.skip(f"kaleido renders the scene in a browser: {missing}")
    pytest.importorskip("kaleido", reason="the [view] extra (kaleido) is not installed")
    from matplotlib import image

    out = tmp_path / "view.png"
    view3d.save_view_png(view(world, plan=plan), out, width=600, height=450)
    pixels = image.imread(out)[..., :3]
    assert pixels.shape[:2] == (450, 600)
    assert len(np.unique((pixels * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 50
