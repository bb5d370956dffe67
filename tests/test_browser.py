"""End to end in a real browser: JupyterLab on loopback, Debian's headless Chromium driven by Playwright.

JupyterLab (this interpreter's, ``sys.executable -m jupyter lab``) opens notebooks/00_explore.ipynb, runs
all cells (menu Run > Run All Cells), waits for the explorer's state line, moves the Omega slider (arrow
keys on its focused handle, then a value typed into its readout) and checks that the displayed state
changed to what the kernel computed. Screenshot: build/browser/explore.png.

Needs /usr/bin/chromium (Debian packages chromium, chromium-driver; ``.ci/run`` installs them); skipped
with that reason when it is absent. Every wait is bounded; the server (and its kernel) is always killed.
"""
import json
import os
import pathlib
import re
import secrets
import signal
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

CHROMIUM = "/usr/bin/chromium"
ROOT = pathlib.Path(__file__).resolve().parents[1]
NOTEBOOK = "notebooks/00_explore.ipynb"
SCREENSHOT = ROOT / "build" / "browser" / "explore.png"
FAILURE_SHOT = ROOT / "build" / "browser" / "failure.png"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
LAB_SETTINGS = {
    "@jupyterlab/notebook-extension/tracker": {"autoStartDefaultKernel": True},
    "@jupyterlab/apputils-extension/notification": {"fetchNews": "false", "checkForUpdates": False},
}
SERVER_START_S = 60      # JupyterLab answering /api/status
PAGE_S = 60              # the notebook open and its kernel idle
RUN_S = int(os.environ.get('GEARLIB_BROWSER_RUN_S', '90'))               # Run All Cells -> the explorer's state line shown
UPDATE_S = 30            # a slider move -> the new state shown

pytestmark = pytest.mark.skipif(not os.path.exists(CHROMIUM),
                                reason=f"{CHROMIUM} is not installed (Debian packages chromium and "
                                       "chromium-driver; .ci/run installs them)")


def _free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start_lab(tmp, port, token):
    env = dict(os.environ)
    env.update(PYTHONPATH=str(ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else ""),
               JUPYTER_PREFER_ENV_PATH="1", JUPYTER_CONFIG_DIR=str(tmp / "config"),
               JUPYTER_RUNTIME_DIR=str(tmp / "runtime"), IPYTHONDIR=str(tmp / "ipython"),
               MPLBACKEND="Agg", GEARLIB_QUICK="1")
    cmd = [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--ServerApp.ip=127.0.0.1",
           f"--ServerApp.port={port}", "--ServerApp.port_retries=0", f"--IdentityProvider.token={token}",
           f"--ServerApp.root_dir={ROOT}", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
           "--LabApp.news_url=", f"--LabApp.user_settings_dir={tmp / 'lab-settings'}",
           f"--LabApp.workspaces_dir={tmp / 'lab-workspaces'}"]
    if hasattr(os, "geteuid") and os.geteuid() == 0:  # CI runs as root
        cmd.append("--allow-root")
    # lab settings of this run only: start the notebook's kernel without asking, no news / update checks
    for name, value in LAB_SETTINGS.items():
        f = tmp / "lab-settings" / f"{name}.jupyterlab-settings"
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(json.dumps(value))
    log = open(tmp / "jupyter.log", "wb")
    # own session = own process group: the kernel it starts is killed with it
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                            start_new_session=True)
    log.close()
    return proc


def _wait_ready(proc, port, token, tmp):
    url = f"http://127.0.0.1:{port}/api/status?token={token}"
    deadline = time.monotonic() + SERVER_START_S
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            pytest.fail(f"jupyter lab exited with {proc.returncode}:\n{(tmp / 'jupyter.log').read_text()[-3000:]}")
        try:
            with urllib.request.urlopen(url, timeout=2) as r:
                if r.status == 200:
                    json.load(r)
                    return
        except OSError:
            pass
        time.sleep(0.3)
    pytest.fail(f"jupyter lab did not answer within {SERVER_START_S} s:\n"
                f"{(tmp / 'jupyter.log').read_text()[-3000:]}")


def _stop(proc):
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(timeout=10)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # anything left in the group (kernel)
    except ProcessLookupError:
        pass
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:  # pragma: no cover
        pass


def _accept_kernel_dialog(page):
    """Accept a "Select Kernel" dialog if JupyterLab shows one (the settings above should prevent it)."""
    dialog = page.locator(".jp-Dialog", has_text="Select Kernel")
    try:
        dialog.first.wait_for(state="visible", timeout=1500)
    except Exception:
        return
    dialog.first.locator("button.jp-mod-accept").first.click()
    dialog.first.wait_for(state="hidden", timeout=10_000)


def _wait_kernel_idle(page, port, token):
    """The notebook's kernel started, connected to the page and idle (server side and in the status bar)."""
    url = f"http://127.0.0.1:{port}/api/kernels?token={token}"
    deadline = time.monotonic() + PAGE_S
    while time.monotonic() < deadline:
        with urllib.request.urlopen(url, timeout=5) as r:
            kernels = json.load(r)
        if any(k["execution_state"] == "idle" and k.get("connections", 0) >= 1 for k in kernels):
            break
        time.sleep(0.3)
    else:
        pytest.fail(f"no idle kernel connected to the page within {PAGE_S} s: {kernels}")
    page.wait_for_function("() => /\\|\\s*Idle/.test(document.querySelector('.jp-StatusBar-Widget, #jp-main-statusbar')"
                           "?.innerText ?? '')", timeout=PAGE_S * 1000)


def _state(page):
    return page.locator(".gearlib-state").first.inner_text(timeout=5000).strip()


def _label(text):
    m = re.match(r"\s*(P\d+|chaos|quasi-periodic|diverged)\b", text)
    return m.group(1) if m else None


def test_explorer_in_jupyterlab_in_chromium(tmp_path):
    from playwright.sync_api import sync_playwright

    t_start = time.monotonic()
    port, token = _free_port(), secrets.token_hex(16)
    proc = _start_lab(tmp_path, port, token)
    try:
        _wait_ready(proc, port, token, tmp_path)
        with sync_playwright() as pw:
            ctx = pw.chromium.launch_persistent_context(
                str(tmp_path / "chromium-profile"), executable_path=CHROMIUM, headless=True,
                args=CHROMIUM_ARGS, viewport={"width": 1400, "height": 1200}, timeout=30_000)
            try:
                page = ctx.pages[0] if ctx.pages else ctx.new_page()
                page.set_default_timeout(15_000)
                page.goto(f"http://127.0.0.1:{port}/lab/tree/{NOTEBOOK}?token={token}", timeout=PAGE_S * 1000)
                page.wait_for_selector(".jp-NotebookPanel .jp-Notebook .jp-Cell", timeout=PAGE_S * 1000)
                _accept_kernel_dialog(page)
                _wait_kernel_idle(page, port, token)

                # Run > Run All Cells
                page.locator(".lm-MenuBar-itemLabel", has_text=re.compile(r"^Run$")).first.click()
                page.locator(".lm-Menu-itemLabel", has_text=re.compile(r"^Run All Cells$")).first.click()
                page.wait_for_function(
                    "() => { const e = document.querySelector('.gearlib-state');"
                    " return e && /impact/.test(e.innerText); }", timeout=RUN_S * 1000)
                first = _state(page)
                assert _label(first) == "P2", first  # Omega = 1, light load

                # keyboard: focus the Omega slider's handle, one arrow step (1.00 -> 1.01)
                omega = page.locator(".gearlib-Omega").first
                readout = omega.locator(".widget-readout").first
                omega.locator(".noUi-handle").first.focus()
                page.keyboard.press("ArrowRight")
                page.wait_for_function(
                    "() => document.querySelector('.gearlib-Omega .widget-readout').innerText.trim() == '1.01'",
                    timeout=UPDATE_S * 1000)
                page.wait_for_function(
                    "(s) => document.querySelector('.gearlib-state').innerText.trim() != s", arg=first,
                    timeout=UPDATE_S * 1000)
                after_key = _state(page)
                assert after_key != first

                # a bigger move: type 0.3 into the slider's readout
                readout.click()
                page.keyboard.press("Control+A")
                page.keyboard.type("0.3")
                page.keyboard.press("Enter")
                page.wait_for_function(
                    "(s) => { const t = document.querySelector('.gearlib-state').innerText.trim();"
                    " return t != s && /^P1\\b/.test(t); }", arg=after_key, timeout=UPDATE_S * 1000)
                final = _state(page)
                assert _label(final) == "P1" and "impact: none" in final, final
                # the state is sent last by Explorer.update: the rest is there already
                repro = page.locator(".gearlib-reproduce").first.inner_text()
                assert "replace(Omega=0.3)" in repro and "--Omega 0.3" in repro, repro
                page.wait_for_function(
                    "() => document.querySelector('.gearlib-Omega .widget-readout').innerText.trim() == '0.30'",
                    timeout=5000)

                SCREENSHOT.parent.mkdir(parents=True, exist_ok=True)
                page.locator(".lm-MenuBar-itemLabel", has_text=re.compile(r"^View$")).first.click()
                page.locator(".lm-Menu-itemLabel", has_text=re.compile(r"^File Browser$")).first.click()
                page.locator(".gearlib-explorer").first.evaluate("e => e.scrollIntoView({block: 'start'})")
                page.wait_for_timeout(500)
                page.screenshot(path=str(SCREENSHOT))
            except Exception:
                FAILURE_SHOT.parent.mkdir(parents=True, exist_ok=True)
                try:
                    page.screenshot(path=str(FAILURE_SHOT), timeout=10_000)
                except Exception:  # pragma: no cover
                    pass
                print(f"screenshot of the failure: {FAILURE_SHOT}\njupyter log (tail):\n"
                      f"{(tmp_path / 'jupyter.log').read_text(errors='replace')[-4000:]}")
                raise
            finally:
                ctx.close()
    finally:
        _stop(proc)
    assert SCREENSHOT.stat().st_size > 10_000
    assert time.monotonic() - t_start < 240
