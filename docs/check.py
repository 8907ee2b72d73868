"""``make docs-check``: the built HTML documentation rendered in headless Chromium.

Each page of ``PAGES`` (the index, the paper, two API pages) and every gallery example
is loaded from disk with every network name unresolvable, in a window ``WIDTH`` pixels
wide, and a script added to a copy of the page reports, once MathJax has typeset it:

- math left as raw TeX: ``\\(`` or ``\\[`` in the text, outside code;
- images that did not load (``naturalWidth`` 0);
- ``object at 0x`` (a stray repr) anywhere on the page;
- code lines wider than their block (a ``pre`` whose ``scrollWidth`` exceeds its
  ``clientWidth``);
- anything fetched from other than the disk.

A full-page screenshot of each is saved in ``docs/_build/screenshots/``. The other pages
are searched for ``object at 0x`` in their HTML, and every public name must have an
entry in the API reference (``objects.inv``). Exit status 0 when every check passes, 1
otherwise (each fault printed), 2 when Chromium or the built documentation is missing.

Usage: ``python docs/check.py [HTML_FOLDER]`` (default ``docs/_build/html``); the
browser is ``$CHROMIUM`` or Debian's ``chromium``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zlib
from pathlib import Path

DOCS = Path(__file__).resolve().parent
WIDTH = 1280  # the browser window: a desktop screen
PAGES = ("index.html", "paper.html", "api/runner.html", "api/runner.fmu.html")  # + gallery
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--hide-scrollbars", "--host-resolver-rules=MAP * ~NOTFOUND")  # offline
TIMEOUT = 120  # seconds for one page

# Added to a copy of each page: the faults, as JSON in a <script id="docs-check">
# element that --dump-dom prints.
PROBE = """<script>
window.addEventListener("load", async () => {
  if (window.MathJax && MathJax.startup) { await MathJax.startup.promise; }
  await document.fonts.ready;
  const text = (node) => {
    const copy = node.cloneNode(true);
    copy.querySelectorAll("script, style, pre, code").forEach((e) => e.remove());
    return copy.textContent;
  };
  const around = (s, i) => s.slice(Math.max(0, i - 40), i + 40).replace(/\\s+/g, " ");
  const body = text(document.body);
  const raw = [];
  for (const m of body.matchAll(/\\\\[(\\[]/g)) { raw.push(around(body, m.index)); }
  const all = document.body.innerText;
  const reprs = [];
  for (const m of all.matchAll(/object at 0x/g)) { reprs.push(around(all, m.index)); }
  const images = [...document.images].filter((i) => !(i.complete && i.naturalWidth > 0))
    .map((i) => i.getAttribute("src"));
  const wide = [...document.querySelectorAll("pre")]
    .filter((p) => p.scrollWidth > p.clientWidth)
    .map((p) => ({scroll: p.scrollWidth, client: p.clientWidth,
                  line: p.textContent.split("\\n").reduce((a, b) => b.length > a.length ? b : a)}));
  const network = performance.getEntriesByType("resource").map((r) => r.name)
    .filter((name) => !name.startsWith("file:"));
  const out = document.createElement("script");
  out.type = "application/json";
  out.id = "docs-check";
  out.textContent = JSON.stringify({raw_tex: raw, reprs, images, wide, network,
    math: document.querySelectorAll("mjx-container").length,
    height: document.documentElement.scrollHeight}).replace(/</g, "\\\\u003c");
  document.body.appendChild(out);
});
</script>
"""


def chromium() -> str | None:
    """The browser: ``$CHROMIUM``, else Debian's ``chromium`` on the PATH."""
    return os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which(
        "chromium-browser")


def run_chromium(browser: str, *args: str) -> str:
    """Run headless Chromium with a fresh profile; returns its standard output."""
    with tempfile.TemporaryDirectory(prefix="docs-check-") as profile:
        done = subprocess.run([browser, *FLAGS, f"--user-data-dir={profile}", *args],
                              capture_output=True, text=True, timeout=TIMEOUT, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"chromium exited with {done.returncode}: {done.stderr[-2000:]}")
    return done.stdout


def probe(browser: str, page: Path) -> dict:
    """The probe's findings on ``page``, loaded from a copy beside it (same relative
    links) that the probe is added to."""
    source = page.read_text(encoding="utf-8")
    copy = page.with_name(f".docs-check-{page.name}")
    copy.write_text(source.replace("</body>", PROBE + "</body>", 1), encoding="utf-8")
    try:
        dom = run_chromium(browser, "--virtual-time-budget=30000", f"--window-size={WIDTH},1000",
                           "--dump-dom", copy.as_uri())
    finally:
        copy.unlink()
    found = re.search(r'<script type="application/json" id="docs-check">(.*?)</script>', dom,
                      re.DOTALL)
    if found is None:
        raise RuntimeError("the page did not finish loading (no probe results)")
    return json.loads(found.group(1))  # a script's text is serialised as it is


def screenshot(browser: str, page: Path, target: Path, height: int) -> None:
    """A screenshot of the whole page (a window as tall as the page) in ``target``."""
    run_chromium(browser, "--virtual-time-budget=30000",
                 f"--window-size={WIDTH},{min(max(height, 600), 16000)}",
                 f"--screenshot={target}", page.as_uri())
    if not target.is_file() or target.stat().st_size == 0:
        raise RuntimeError(f"no screenshot written to {target}")


def faults(result: dict) -> list[str]:
    """The probe's findings as one line per fault."""
    lines = [f"raw TeX: ...{s}..." for s in result["raw_tex"]]
    lines += [f"an object's repr: ...{s}..." for s in result["reprs"]]
    lines += [f"image not loaded: {src}" for src in result["images"]]
    lines += [f"code wider than its block ({w['scroll']} px > {w['client']} px): "
              f"{w['line'].strip()[:100]}" for w in result["wide"]]
    lines += [f"loaded from the network: {name}" for name in result["network"]]
    return lines


def inventory(folder: Path) -> set[str]:
    """The Python names with an entry in the API reference (Sphinx's ``objects.inv``)."""
    data = (folder / "objects.inv").read_bytes()
    header_end = 0
    for _ in range(4):  # four header lines, then the zlib-compressed entries
        header_end = data.index(b"\n", header_end) + 1
    names = set()
    for line in zlib.decompress(data[header_end:]).decode("utf-8").splitlines():
        name, role = line.split(" ", 2)[:2]
        if role.startswith("py:"):
            names.add(name)
    return names


def public_names() -> list[str]:
    """Every public name the API reference must document: the package's ``__all__``,
    the lazy ``runner.fmu``'s builders, the solver, and the names of ``runner.roads`` and
    ``runner.report``."""
    import runner
    import runner.fmu
    import runner.report

    names = [f"runner.{name}" for name in runner.__all__]
    names += ["runner.fmu", "runner.fmu.build", "runner.fmu.build_all", "runner.dopri5.solve"]
    names += [f"runner.roads.{name}" for name in runner.roads.__all__]
    names += [f"runner.report.{name}" for name in runner.report.__all__]
    return names


def main(argv: list[str]) -> int:
    """Check the pages of ``argv[0]`` (default ``docs/_build/html``); the exit status."""
    folder = (Path(argv[0]) if argv else DOCS / "_build" / "html").resolve()
    browser = chromium()
    if browser is None:
        print("docs/check.py: no chromium (apt-get install chromium, or set $CHROMIUM)",
              file=sys.stderr)
        return 2
    gallery = sorted((folder / "auto_examples").glob("plot_*.html"))
    pages = [folder / name for name in PAGES] + gallery
    missing = [str(p) for p in pages if not p.is_file()]
    if missing or not gallery:
        print(f"docs/check.py: not built (make docs): {missing or 'no gallery'}",
              file=sys.stderr)
        return 2
    shots = folder.parent / "screenshots"
    shots.mkdir(exist_ok=True)
    failed = 0  # pages with a fault
    for page in pages:
        name = page.relative_to(folder).as_posix()
        try:
            result = probe(browser, page)
            target = shots / (name.removesuffix(".html").replace("/", "-") + ".png")
            screenshot(browser, page, target, result["height"])
            problems = faults(result)
        except (RuntimeError, subprocess.TimeoutExpired) as error:
            result, problems = {"math": 0}, [str(error)]
        failed += bool(problems)
        print(f"{'FAIL' if problems else 'ok  '} {name}: {result['math']} formulas typeset")
        for problem in problems:
            print(f"     {problem}")
    others = sorted(set(folder.rglob("*.html")) - set(pages))  # the pages not rendered
    for page in others:
        if "object at 0x" in page.read_text(encoding="utf-8"):
            failed += 1
            print(f"FAIL {page.relative_to(folder).as_posix()}: an object's repr (object at 0x)")
    documented = inventory(folder)
    names = public_names()
    undocumented = [name for name in names if name not in documented]
    for name in undocumented:
        print(f"FAIL no API entry for {name}")
    print(f"{len(pages) + len(others) - failed} of {len(pages) + len(others)} pages clean "
          f"({len(pages)} rendered), "
          f"{len(names) - len(undocumented)} of {len(names)} public names in the API "
          f"reference; screenshots in {shots}")
    return 1 if failed or undocumented else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
