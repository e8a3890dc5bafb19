"""Open a page in a real headless Chromium (Debian's chromium + chromium-driver, driven by Selenium) as a
reviewer would: the first view's screenshot, the screenshot after clicking an entry of the page, and the
messages the page's JavaScript wrote to the console.

Used by tests/workflow/test_report_html.py on Snakemake's HTML report. Without Chromium the tests skip with the
reason, except under ``CI=true``, where a missing browser is an error (CI installs it: ``.ci/run``).
"""

from __future__ import annotations

import os
import shutil
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

CHROMIUM = ("chromium", "chromium-browser", "google-chrome")
WINDOW = (1400, 900)  # a reviewer's laptop
LOAD_TIMEOUT_S = 60
SETTLE_S = 1.0


def browser_missing() -> str | None:
    """Why the browser check cannot run here (None when it can)."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install -e '.[test]')"
    if not any(shutil.which(c) for c in CHROMIUM):
        return "no Chromium on PATH (apt-get install chromium chromium-driver)"
    if not shutil.which("chromedriver"):
        return "no chromedriver on PATH (apt-get install chromium-driver)"
    return None


@dataclass
class PageView:
    """What the browser showed: the screenshots (PNG bytes) by name and the console messages."""
    screenshots: dict[str, bytes] = field(default_factory=dict)
    console: list[dict] = field(default_factory=list)
    title: str = ""
    text: str = ""
    images: list[int] = field(default_factory=list)  # natural widths of the page's loaded images at the end
    shown: list[int] = field(default_factory=list)  # the widths they are displayed at, in CSS pixels

    def errors(self) -> list[str]:
        """Console messages of level SEVERE (uncaught exceptions, failed loads)."""
        return [m["message"] for m in self.console if m.get("level") == "SEVERE"]


def _driver():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = next(shutil.which(c) for c in CHROMIUM if shutil.which(c))
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                f"--window-size={WINDOW[0]},{WINDOW[1]}", "--allow-file-access-from-files"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    # An explicit driver path: Selenium Manager never downloads a driver.
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=opts)


def view_page(path: Path, clicks: Sequence[str] = (), show: str | None = None) -> PageView:
    """Load ``path`` (a local HTML file), wait until its script has rendered text, screenshot it
    (``first``); then click, one after the other, the first element showing exactly each text of
    ``clicks`` (a path through the page's navigation), and open the entry ``show`` of the table reached
    (its "eye" button in Snakemake's report), and screenshot the end (``clicked``). Returns the
    screenshots, the page's text at the end and the browser console."""
    from selenium.common.exceptions import TimeoutException
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    driver = _driver()
    try:
        driver.set_page_load_timeout(LOAD_TIMEOUT_S)
        driver.get(Path(path).resolve().as_uri())
        wait = WebDriverWait(driver, LOAD_TIMEOUT_S)
        wait.until(lambda d: d.execute_script("return document.readyState") == "complete"
                   and len(d.find_element(By.TAG_NAME, "body").text.strip()) > 0)
        view = PageView(title=driver.title)
        view.screenshots["first"] = driver.get_screenshot_as_png()
        view.text = driver.find_element(By.TAG_NAME, "body").text
        steps = [f"//*[normalize-space(text())={_xpath_literal(t)}]" for t in clicks]
        if show is not None:
            steps.append(f"//tr[td[normalize-space(text())={_xpath_literal(show)}]]//a[@iconname='eye']")
        for text, xpath in zip([*clicks, show], steps):
            try:
                wait.until(lambda d, x=xpath: d.find_elements(By.XPATH, x))
            except TimeoutException:
                shown = driver.find_element(By.TAG_NAME, "body").text[:300]
                raise AssertionError(f"{path}: no element shows {text!r} after clicking {list(clicks)}; "
                                     f"the page shows: {shown!r}") from None
            driver.find_elements(By.XPATH, xpath)[0].click()
        if steps:
            time.sleep(SETTLE_S)  # the page renders the entry's content after the click
            view.screenshots["clicked"] = driver.get_screenshot_as_png()
            view.text = driver.find_element(By.TAG_NAME, "body").text
        view.images = driver.execute_script(
            "return Array.from(document.images).filter(i => i.complete).map(i => i.naturalWidth)")
        view.shown = driver.execute_script("return Array.from(document.images).filter(i => i.complete)"
                                           ".map(i => Math.round(i.getBoundingClientRect().width))")
        view.console = driver.get_log("browser")
        return view
    finally:
        driver.quit()


def first_text(path: Path) -> str:
    """The text of the page's first view (before any click), as the browser renders it."""
    return view_page(path).text


def _xpath_literal(s: str) -> str:
    if "'" not in s:
        return f"'{s}'"
    return "concat(" + ", \"'\", ".join(f"'{p}'" for p in s.split("'")) + ")"


def blank_fraction(png: bytes) -> float:
    """The share of the screenshot's pixels that have its most common colour (1.0: a blank page)."""
    import io

    from matplotlib.image import imread

    img = imread(io.BytesIO(png), format="png")[..., :3]
    flat = np.round(img.reshape(-1, 3) * 255).astype(np.uint8)
    _, counts = np.unique(flat, axis=0, return_counts=True)
    return float(counts.max() / counts.sum())


def in_ci() -> bool:
    return os.environ.get("CI", "").lower() == "true"
