"""The Snakemake report of the test run, opened in headless Chromium.

Builds the pipeline on ``tests/config/test.yaml`` (its default target and its tiny sweep), runs
``snakemake --report report.html all sweep`` and drives the
page with Selenium through the system Chromium and chromedriver (Debian packages ``chromium`` and
``chromium-driver``; no driver or browser is downloaded). The expected results are not listed here: they
are every figure the run wrote under ``results/`` and every result the page's own ``results`` and
``categories`` data declare, so the test grows with each stage's ``report(...)`` outputs. The window is a
1366x768 laptop screen: Snakemake centres the content pane vertically, so a front page or figure taller than
the window loses its top (a figure's title carries its provenance) beyond reach of the scroll bar
(snakemake/snakemake#3906); the test fails when that happens.

The README screenshot ``docs/report.png`` is written only when it is missing or when
``SLOSHRIDE_UPDATE_SCREENSHOT=1``, so a normal run never modifies the repository.
"""

import base64
import os
import shutil
import struct
from pathlib import Path

import pytest
import yaml
from conftest import ROOT, TARGETS, run_snakemake  # the pipeline-run fixture `workdir` is in conftest.py

webdriver = pytest.importorskip("selenium.webdriver", reason="selenium is not installed (pip install selenium)")
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

CHROMIUM = shutil.which("chromium")
CHROMEDRIVER = shutil.which("chromedriver")
SCREENSHOT = ROOT / "docs/report.png"
UPDATE_SCREENSHOT = os.environ.get("SLOSHRIDE_UPDATE_SCREENSHOT") == "1"
FIGURE_SUFFIXES = {".png", ".svg", ".jpg", ".jpeg", ".pdf"}
REPORT_COMMAND = ("--report", "report.html")  # the README's command
WINDOW = "1366,768"  # a laptop screen: the report must be readable there, not only on a large monitor
WAIT = 30  # s, upper bound for the page to react; the 3 MB page renders in about 1 s on the 2-core machine

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(CHROMIUM is None or CHROMEDRIVER is None,
                       reason="headless browser test needs Debian's chromium and chromium-driver "
                              "(apt-get install chromium chromium-driver)"),
]


@pytest.fixture(scope="module")
def report(workdir):
    """Path of ``report.html`` built in the pipeline's working directory, for the targets it ran (with the sweep)."""
    proc = run_snakemake(workdir, *REPORT_COMMAND, *TARGETS)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return workdir / "report.html"


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """Headless Chromium with its console log captured, driven through the system chromedriver."""
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    profile = tmp_path_factory.mktemp("chromium-profile")
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                f"--user-data-dir={profile}", f"--window-size={WINDOW}"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=options)
    yield driver
    driver.quit()


def open_report(driver, report: Path) -> None:
    """Load the report afresh and wait until the app has drawn its menu."""
    driver.get(report.as_uri())
    WebDriverWait(driver, WAIT).until(lambda d: menu_link(d, "Workflow") is not None)


def menu_link(driver, label: str):
    """The navbar link whose text is ``label``, or None."""
    for link in driver.find_elements(By.CSS_SELECTOR, "#app nav a"):
        if link.text.strip() == label:
            return link
    return None


def console_errors(driver) -> list[str]:
    """SEVERE console entries since the last call (JavaScript exceptions, console.error, failed loads).

    None is ignored: the report is self-contained and requests nothing from the network. (Its one
    console message, Tailwind's "should not be used in production" notice, is a WARNING.)
    """
    return [entry["message"] for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]


def page_data(driver) -> tuple[dict, dict]:
    """The report's own ``results`` (path -> entry) and ``categories`` (category -> subcategory -> paths)."""
    return driver.execute_script("return [results, categories];")


def wildcards_of(entry: dict) -> dict[str, str]:
    """Wildcards of a result's job, from the report's ``name=value, name=value`` string."""
    text = entry["job_properties"]["wildcards"]
    return dict(item.split("=", 1) for item in text.split(", ") if item)


def png_size(path: Path) -> tuple[int, int]:
    """Width and height in pixels from a PNG file's IHDR chunk."""
    header = path.read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG file"
    return struct.unpack(">II", header[16:24])


def open_results(driver, report: Path, categories: dict, category: str, subcategory: str) -> list:
    """Click from the menu to one subcategory's results table and return its rows."""
    open_report(driver, report)
    # with a single category the menu shows one "Results" entry instead of the category names
    menu_link(driver, "Results" if len(categories) == 1 else category).click()
    if len(categories[category]) > 1:
        WebDriverWait(driver, WAIT).until(lambda d: menu_link(d, subcategory)).click()
    return WebDriverWait(driver, WAIT).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#app nav tbody tr"))


def row_key(results: dict, paths: list[str], path: str) -> str:
    """First cell of a result's row: its path, or its first label when every result beside it is labelled."""
    if all(results[p]["labels"] for p in paths):
        return str(next(iter(results[path]["labels"].values())))
    return path


def first_cell(row) -> str:
    return row.find_element(By.TAG_NAME, "td").text.strip()


def view_figure(driver, workdir: Path, results: dict, paths: list[str], path: str):
    """Click a PNG result's eye button in the open results table, check it renders whole; return its info button."""
    row = next(r for r in driver.find_elements(By.CSS_SELECTOR, "#app nav tbody tr")
               if first_cell(r) == row_key(results, paths, path))
    view, info = row.find_elements(By.CSS_SELECTOR, "[role=group] a")
    view.click()
    width, height, top = WebDriverWait(driver, WAIT).until(lambda d: d.execute_script(
        "const img = [...document.images].find(i => i.src === arguments[0]);"
        "return img && img.complete && img.naturalWidth ?"
        " [img.naturalWidth, img.naturalHeight, img.getBoundingClientRect().top] : null;",
        results[path]["data_uri"]))
    assert (width, height) == png_size(workdir / path), f"{path} did not decode to its own size"
    # the report centres a figure taller than the window and cuts off its title beyond reach of the
    # scroll bar (snakemake/snakemake#3906): figures must fit the window when scaled to its width
    assert top >= 0, f"{path}: its top is cut off at {WINDOW} ({top:.0f} px above the window); make it less tall"
    return info


def test_page_loads_without_console_errors_and_shows_the_front_page(browser, report, workdir):
    config = yaml.safe_load((workdir / "config.yaml").read_text())
    open_report(browser, report)
    front = browser.find_element(By.CSS_SELECTOR, "#app .prose").text
    assert "{{" not in front and "{%" not in front, "unrendered template syntax on the front page"
    assert "SYNTHETIC reconstruction" in front, "the front page must warn that the paper dataset is synthetic"
    # the run's config values reach the page through the front page's templating
    provenance = config["datasets"][config["dataset"]]["provenance"]
    assert f"Dataset {config['dataset']} ({provenance.upper()})" in front
    assert ", ".join(str(fill) for fill in config["fills"]) in front
    # the report centres its content vertically: a front page taller than the window loses its top
    # beyond reach of the scroll bar (snakemake/snakemake#3906), so workflow.rst must stay short
    top = browser.execute_script("return document.querySelector('#app .prose h1').getBoundingClientRect().top")
    assert top >= 0, f"the front page's title is cut off ({top:.0f} px above the window)"
    # vega-embed draws the rule graph into #rulegraph
    WebDriverWait(browser, WAIT).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#rulegraph canvas, #rulegraph svg"))
    # the front page's list of categories links into the menu
    browser.find_element(By.CSS_SELECTOR, "#app .prose a[href^='javascript:app.showCategory']").click()
    WebDriverWait(browser, WAIT).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#app nav tbody tr"))
    assert console_errors(browser) == []


def test_every_figure_is_in_the_report_with_its_bytes_caption_and_category(browser, report, workdir):
    open_report(browser, report)
    results, categories = page_data(browser)
    written = {str(p.relative_to(workdir)) for p in (workdir / "results").rglob("*") if p.suffix in FIGURE_SUFFIXES}
    assert written, "the run wrote no figure"
    unmarked = sorted(written - results.keys())
    assert not unmarked, f"figures written but not marked with report(...): {unmarked}"
    listed = [path for subcats in categories.values() for paths in subcats.values() for path in paths]
    assert sorted(listed) == sorted(results), "the categories do not list exactly the report's results"
    assert "Other" not in categories, "every result needs a category (its stage)"
    datasets = yaml.safe_load((workdir / "config.yaml").read_text())["datasets"]
    synthetic = {name for name, ds in datasets.items() if ds["provenance"] == "synthetic"}
    for path, entry in results.items():
        payload = entry["data_uri"].split(";base64,", 1)[1]
        assert base64.b64decode(payload) == (workdir / path).read_bytes(), f"{path}: embedded bytes differ from file"
        assert entry["caption"].strip(), f"{path}: no caption"
        if synthetic & set(wildcards_of(entry).values()):
            assert "synthetic" in entry["caption"].lower(), f"{path}: data are synthetic, its caption must say so"


def shown_caption(driver, results: dict, path: str) -> str:
    """Text of `path`'s caption as the page shows it after its info button was clicked."""
    caption = driver.execute_script(
        "const d = document.createElement('div'); d.innerHTML = arguments[0]; return d.textContent.trim();",
        results[path]["caption"])
    shown = WebDriverWait(driver, WAIT).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#app nav li.prose"))
    assert caption in [li.get_attribute("textContent").strip() for li in shown], f"{path}: caption not shown"
    return caption


#: The design maps of each sweep (workflow/rules/sweep.smk) and a phrase each one's caption must carry.
SWEEP_MAPS = {"ltr_peak": "load transfer ratio", "wk_rms": "ISO 2631-1 Wk-weighted", "roll_rms": "r.m.s. roll angle"}


def test_each_sweep_has_its_three_design_maps_under_sweep_with_captions(browser, report, workdir):
    sweeps = yaml.safe_load((workdir / "config.yaml").read_text())["sweep"]
    open_report(browser, report)
    results, categories = page_data(browser)
    assert "Sweep" in categories, f"no Sweep category; categories: {sorted(categories)}"
    assert sorted(categories["Sweep"]) == sorted(sweeps), "one subcategory per configured sweep"
    for name in sweeps:
        paths = categories["Sweep"][name]
        assert sorted(paths) == sorted(f"results/sweep/{name}/map_{stem}.png" for stem in SWEEP_MAPS)
        for stem, phrase in SWEEP_MAPS.items():
            path = f"results/sweep/{name}/map_{stem}.png"
            open_results(browser, report, categories, "Sweep", name)
            view_figure(browser, workdir, results, paths, path).click()
            caption = shown_caption(browser, results, path)
            assert phrase in caption and "synthetic two-track" in caption, (path, caption[:200])
    assert console_errors(browser) == []


def test_every_figure_opens_from_its_category_and_shows_its_caption(browser, report, tmp_path):
    open_report(browser, report)
    results, categories = page_data(browser)
    for category, subcats in categories.items():
        for subcategory, paths in subcats.items():
            rows = open_results(browser, report, categories, category, subcategory)
            expected = sorted(row_key(results, paths, path) for path in paths)
            assert sorted(first_cell(r) for r in rows) == expected, (category, subcategory)
            for path in (p for p in sorted(paths) if results[p]["mime_type"] == "image/png"):
                view_figure(browser, report.parent, results, paths, path)

    # the README screenshot: the tallest figure beside its caption
    pngs = [path for path, entry in results.items() if entry["mime_type"] == "image/png"]
    figure = max(sorted(pngs), key=lambda path: png_size(report.parent / path)[1])
    category, subcategory = next((c, s) for c, subs in categories.items() for s, ps in subs.items() if figure in ps)
    open_results(browser, report, categories, category, subcategory)
    info = view_figure(browser, report.parent, results, categories[category][subcategory], figure)
    info.click()
    shown_caption(browser, results, figure)
    assert console_errors(browser) == []

    shot = tmp_path / "report.png"
    browser.save_screenshot(str(shot))
    assert png_size(shot) == tuple(browser.execute_script("return [innerWidth, innerHeight]")), "partial screenshot"
    if UPDATE_SCREENSHOT or not SCREENSHOT.exists():
        shutil.copy(shot, SCREENSHOT)
