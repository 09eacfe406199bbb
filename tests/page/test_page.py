"""The operator page in a real browser: headless Chromium (Debian's
`chromium` + `chromium-driver`) driven by Selenium (Debian's
`python3-selenium`), against the cell's test server (`lindelta_ctrl serve
--bus sim` with a stdin hook that faults a simulated drive) serving
apps/cell/www. Each step prints what it waited for and how long it took;
the controller's own `status`, read over a second WebSocket by this test,
is the check of what the page shows. Screenshots go to --shots.

  --case page      the operator's steps (load, enable, jog, refusal,
                   override 0, scope, fault, restart, several pages)
  --case latency   the cycle's wake-up latency with no page and with three
                   pages open and subscribed (lindelta_ctrl serve itself,
                   real-time scheduling requested as the program does)
"""
import argparse
import asyncio
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cell"))
from cell_client import CellServer  # noqa: E402

import websockets  # noqa: E402
from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.actions import interaction  # noqa: E402
from selenium.webdriver.common.actions.action_builder import ActionBuilder  # noqa: E402
from selenium.webdriver.common.actions.pointer_input import PointerInput  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402

TIMINGS = []


def step(name, seconds, limit=None):
    TIMINGS.append((name, seconds, limit))
    bound = f" (limit {limit:.2f} s)" if limit else ""
    print(f"  {name}: {seconds:.3f} s{bound}", flush=True)
    if limit is not None:
        assert seconds <= limit, f"{name} took {seconds:.3f} s, more than {limit} s"


def until(what, pred, timeout=10.0, poll=0.01):
    t0 = time.monotonic()
    while True:
        v = pred()
        if v:
            return time.monotonic() - t0, v
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(poll)


async def _call(url, method, params=None):
    async with websockets.connect(url, max_size=None) as ws:
        await ws.send(json.dumps({"jsonrpc": "2.0", "id": 1, "method": method, "params": params or {}}))
        while True:
            m = json.loads(await ws.recv())
            if m.get("id") == 1:
                if "error" in m:
                    raise AssertionError(f"{method}: {m['error']}")
                return m["result"]


def ctl(url, method, params=None):
    """One call on a WebSocket of its own: the controller's word, not the page's."""
    return asyncio.run(_call(url, method, params))


def browser():
    o = Options()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1280,800"):
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(options=o)


def severe(d, allow=()):
    """The console's errors, less the ones named by `allow` (substrings)."""
    return [e["message"] for e in d.get_log("browser") if e["level"] == "SEVERE" and not any(a in e["message"] for a in allow)]


def js(d, expr):
    return d.execute_script(f"return {expr}")


def shown_xyz(d):
    return [float(d.find_element(By.ID, f"pos-{a}").text) for a in "xyz"]


def state_of(d):
    return d.find_element(By.ID, "state").get_attribute("data-state")


def click(d, el):
    """A click as a finger or mouse would give it: the element in the middle of the view, not under the sticky header."""
    d.execute_script("arguments[0].scrollIntoView({block: 'center'})", el)
    el.click()


def set_field(d, el_id, text):
    el = d.find_element(By.ID, el_id)
    el.clear()
    el.send_keys(text)


def at_rest(url, dt=0.1):
    a = ctl(url, "status")
    time.sleep(dt)
    b = ctl(url, "status")
    pa, pb = a["platform"], b["platform"]
    return max(abs(pa[k] - pb[k]) for k in "xyz") < 1e-6 and b["state"] in ("standby", "disabled"), b


def load(d, port):
    t0 = time.monotonic()
    d.get(f"http://127.0.0.1:{port}/")
    until("the page to show a state", lambda: state_of(d) not in ("unknown", None))
    return time.monotonic() - t0


def diagnose(d, srv, shots):
    """What a failure needs to be understood: the page's view, its console, the server's log."""
    try:
        d.save_screenshot(os.path.join(shots, "failure.png"))
        print("page state:", js(d, "JSON.stringify({state: window.lindelta.state, connected: window.lindelta.connected, "
                                   "messages: window.lindelta.messages.slice(-5), rates: window.lindelta.rates})"))
        print("console:", d.get_log("browser")[-20:])
    except Exception as e:  # the browser itself may be what failed
        print(f"(no page diagnostics: {e})")
    print("server log (last 30 lines):\n  " + "\n  ".join(srv.read_log().splitlines()[-30:]))


def case_page(a):
    shots = a.shots
    os.makedirs(shots, exist_ok=True)
    www = os.path.join(a.source, "apps", "cell", "www")
    srv = CellServer(a.server, a.source, "--static", www)
    url = srv.url
    d = browser()
    try:
        print("page:")
        step("page load -> state shown", load(d, srv.port), 5.0)
        assert state_of(d) == "disabled", state_of(d)
        errors = severe(d)
        assert not errors, f"console errors on load: {errors}"

        click(d, d.find_element(By.ID, "btn-enable"))
        t, _ = until("standby shown", lambda: state_of(d) == "standby")
        step("enable click -> standby shown", t, 2.0)
        assert ctl(url, "status")["state"] == "standby"
        until("positions shown", lambda: d.find_element(By.ID, "pos-x").text != "–")
        time.sleep(0.5)
        d.save_screenshot(os.path.join(shots, "standby.png"))

        # Jog +X with the mouse held: the shown x rises and agrees with the controller; releasing stops it.
        x0 = shown_xyz(d)[0]
        plus_x = d.find_element(By.CSS_SELECTOR, '.jog-btn[data-axis="0"][data-dir="1"]')
        ActionChains(d).click_and_hold(plus_x).perform()
        t_press = time.monotonic()
        t, _ = until("the shown x to rise by 1 mm while held", lambda: shown_xyz(d)[0] > x0 + 1.0)
        step("jog +X pressed -> shown x up 1 mm", t, 2.0)
        time.sleep(0.6)
        # The controller's x read between two readings of the page's: within them, but for the
        # page's own lag (a 250 Hz sample shown at the next frame: 2 mm at 50 mm/s covers 40 ms).
        before = shown_xyz(d)[0]
        held = ctl(url, "status")
        after = shown_xyz(d)[0]
        assert held["state"] == "moving" and held["mode"] == "jog", held["state"]
        assert before - 2.0 <= held["platform"]["x"] * 1e3 <= after + 2.0, (before, held["platform"]["x"], after)
        ActionChains(d).release().perform()
        t_rel = time.monotonic()
        until("the platform at rest after release", lambda: at_rest(url)[0], timeout=3)
        step("jog released -> controller at rest (incl. a 0.1 s check)", time.monotonic() - t_rel, 0.8)
        rest = ctl(url, "status")
        assert rest["platform"]["x"] * 1e3 > x0 + 10, (x0, rest["platform"]["x"])  # held ≈ 0.8 s at 50 mm/s
        print(f"  jog (mouse): held {t_rel - t_press:.2f} s, x {x0:.2f} -> {rest['platform']['x'] * 1e3:.2f} mm")
        until("the page back in standby", lambda: state_of(d) == "standby", timeout=2)
        shown = shown_xyz(d)
        assert abs(shown[0] - rest["platform"]["x"] * 1e3) < 0.05, (shown, rest["platform"])

        # Jog -Y with a finger (touch): press, hold 0.8 s, lift.
        y0 = rest["platform"]["y"]
        minus_y = d.find_element(By.CSS_SELECTOR, '.jog-btn[data-axis="1"][data-dir="-1"]')
        finger = PointerInput(interaction.POINTER_TOUCH, "finger")
        ab = ActionBuilder(d, mouse=finger)
        ab.pointer_action.move_to(minus_y).pointer_down().pause(0.8).pointer_up()
        ab.perform()
        t_rel = time.monotonic()
        until("the platform at rest after the finger lifted", lambda: at_rest(url)[0], timeout=3)
        step("jog -Y finger lifted -> controller at rest (incl. a 0.1 s check)", time.monotonic() - t_rel, 0.8)
        y1 = ctl(url, "status")["platform"]["y"]
        assert y1 < y0 - 0.01, (y0, y1)
        print(f"  jog (touch): y {y0 * 1e3:.2f} -> {y1 * 1e3:.2f} mm")

        # Leaving the page while holding a jog stops it (the connection goes, the controller's dead-man acts).
        plus_y = d.find_element(By.CSS_SELECTOR, '.jog-btn[data-axis="1"][data-dir="1"]')
        ActionChains(d).click_and_hold(plus_y).perform()
        until("jogging", lambda: ctl(url, "status")["mode"] == "jog", timeout=2)
        d.get("about:blank")
        t_left = time.monotonic()
        until("the platform at rest after leaving the page", lambda: at_rest(url)[0], timeout=3)
        step("page left mid-jog -> controller at rest (incl. a 0.1 s check)", time.monotonic() - t_left, 0.8)
        ActionChains(d).release().perform()
        step("page load again", load(d, srv.port), 5.0)
        until("standby shown again", lambda: state_of(d) == "standby", timeout=3)

        # A refusal is shown in words.
        set_field(d, "move-z", "-300")
        t0 = time.monotonic()
        click(d, d.find_element(By.ID, "btn-move"))
        t, msg = until("the refusal shown", lambda: "refused" in d.find_element(By.ID, "message").text and
                       d.find_element(By.ID, "message").text)
        step("unreachable move -> refusal shown", t, 1.0)
        assert "unreachable" in msg and "outside rail travel" in msg, msg
        print(f"  refusal: {msg}")

        # Override 0 halts a move on its path; 100 % finishes it.
        slider = d.find_element(By.ID, "override")
        slider.send_keys(Keys.HOME)
        for _ in range(5):
            slider.send_keys(Keys.ARROW_RIGHT)
        until("override 5 %", lambda: abs(ctl(url, "status")["override"] - 0.05) < 1e-9, timeout=3)
        start = ctl(url, "status")["platform"]
        set_field(d, "move-x", "-80")
        set_field(d, "move-y", "40")
        set_field(d, "move-z", "-950")
        click(d, d.find_element(By.ID, "btn-move"))
        until("moving shown", lambda: state_of(d) == "moving", timeout=3)
        time.sleep(0.5)
        t0 = time.monotonic()
        slider.send_keys(Keys.HOME)
        until("override 0 at the controller", lambda: ctl(url, "status")["override"] == 0, timeout=2)
        time.sleep(0.5)  # the 0.5 s × 0.05 ramp is long over
        a1 = ctl(url, "status")
        time.sleep(0.5)
        a2 = ctl(url, "status")
        assert a2["state"] == "moving" and state_of(d) == "moving", (a2["state"], state_of(d))
        moved = max(abs(a1["platform"][k] - a2["platform"][k]) for k in "xyz")
        assert moved < 1e-6, f"override 0: the platform moved {moved} m in 0.5 s"
        # On the straight line from the start to the target.
        p = [a2["platform"][k] for k in "xyz"]
        s = [start[k] for k in "xyz"]
        e = [-0.08, 0.04, -0.95]
        u = [e[i] - s[i] for i in range(3)]
        lam = sum((p[i] - s[i]) * u[i] for i in range(3)) / sum(v * v for v in u)
        off = sum((p[i] - s[i] - lam * u[i]) ** 2 for i in range(3)) ** 0.5
        assert 0.0 < lam < 1.0 and off < 2e-4, (lam, off)
        print(f"  override 0: halted {lam * 100:.1f} % along the move, {off * 1e6:.1f} µm off the line, moved {moved * 1e9:.1f} nm in 0.5 s")
        slider.send_keys(Keys.END)
        t, _ = until("the move done at 100 %", lambda: js(d, "window.lindelta.done.length") > 0 and
                     js(d, "window.lindelta.done[0].outcome") == "reached", timeout=5)
        step("override 0 -> 100 % -> move reached", t, 5.0)

        # Esc is STOP: a slow move ends `stopped` on its path, the group in standby.
        slider.send_keys(Keys.HOME)
        for _ in range(5):
            slider.send_keys(Keys.ARROW_RIGHT)
        until("override 5 %", lambda: abs(ctl(url, "status")["override"] - 0.05) < 1e-9, timeout=3)
        set_field(d, "move-x", "60")
        set_field(d, "move-y", "-30")
        click(d, d.find_element(By.ID, "btn-move"))
        until("moving shown", lambda: state_of(d) == "moving", timeout=3)
        time.sleep(0.3)
        d.find_element(By.TAG_NAME, "body").send_keys(Keys.ESCAPE)
        t, _ = until("the move stopped by Esc", lambda: js(d, "window.lindelta.done[0].outcome") == "stopped", timeout=3)
        step("Esc -> the move stopped on its path", t, 1.0)
        until("standby after the stop", lambda: state_of(d) == "standby", timeout=3)
        slider.send_keys(Keys.END)
        until("override 100 %", lambda: ctl(url, "status")["override"] == 1, timeout=3)

        # The scope while pick-and-places run: frame rate, pause, zoom, export.
        set_field(d, "pick-count", "12")
        click(d, d.find_element(By.ID, "btn-pick"))
        until("moving", lambda: state_of(d) == "moving", timeout=3)
        d.execute_script("window.scrollTo(0, document.getElementById('scope-card').offsetTop - 75)")
        time.sleep(2.2)
        rates = js(d, "window.lindelta.rates")
        print(f"  scope while moving: {rates['frames']:.0f} frames/s drawn, {rates['samples']:.0f} motion samples/s")
        assert rates["frames"] >= 50 and rates["samples"] >= 240, rates
        d.save_screenshot(os.path.join(shots, "moving.png"))
        click(d, d.find_element(By.ID, "btn-pause"))
        end0 = js(d, "window.lindelta.scope.shown()[1]")
        time.sleep(0.4)
        assert js(d, "window.lindelta.scope.shown()[1]") == end0, "paused, the scope still moved"
        click(d, d.find_element(By.ID, "btn-pause"))
        click(d, d.find_element(By.CSS_SELECTOR, '#scope-window option[value="1"]'))
        assert js(d, "window.lindelta.scope.window") == 1
        downloads = tempfile.mkdtemp(prefix="page-dl-")
        d.execute_cdp_cmd("Page.setDownloadBehavior", {"behavior": "allow", "downloadPath": downloads})
        click(d, d.find_element(By.ID, "btn-export"))
        t, files = until("the CSV downloaded", lambda: [f for f in os.listdir(downloads) if f.endswith(".csv")], timeout=5)
        with open(os.path.join(downloads, files[0])) as f:
            lines = f.read().splitlines()
        assert lines[0].startswith("t_s,position1_mm,velocity1_mm_s,torque1_Nm,torque_model1_Nm,following_error1_um"), lines[0]
        assert 200 <= len(lines) - 1 <= 320, len(lines)  # 1 s at 250 Hz
        print(f"  export: {files[0]}, {len(lines) - 1} rows for the 1 s window")
        click(d, d.find_element(By.CSS_SELECTOR, '#scope-window option[value="10"]'))
        until("the pick-and-places done", lambda: sum(1 for j in js(d, "window.lindelta.done") if j["kind"] == "pick_place") >= 12, timeout=30)
        t, ppm = until("12 picks per minute shown", lambda: int(d.find_element(By.ID, "ppm").text) >= 12 and
                       int(d.find_element(By.ID, "ppm").text), timeout=1)

        # A fault in a simulated drive: its text within 0.5 s, error stop, a capture that stays.
        click(d, d.find_element(By.ID, "btn-pick"))
        until("moving", lambda: state_of(d) == "moving", timeout=3)
        time.sleep(0.3)
        t0 = time.monotonic()
        srv.proc.stdin.write("fault 1 2310\n")  # axis 2 (node 2): EMCY 0x2310, current
        srv.proc.stdin.flush()
        t, text = until("the fault shown", lambda: (els := d.find_elements(By.CSS_SELECTOR, "#faults li.fault")) and els[0].text, timeout=3)
        step("fault injected -> its text shown", t, 0.5)
        assert "node 2" in text and "EMCY 0x2310" in text, text
        print("  fault shown: " + text.replace("\n", " | "))
        t, _ = until("error stop shown", lambda: state_of(d) == "error_stop", timeout=3)
        step("fault injected -> error stop shown", time.monotonic() - t0, 1.0)
        until("the capture taken", lambda: js(d, "window.lindelta.captures.length === 1 && window.lindelta.captures[0].ready()"), timeout=6)
        rows = js(d, "window.lindelta.captures[0].rows.length")
        assert rows >= 800, rows  # ±2 s at 250 Hz
        d.execute_script("window.scrollTo(0, 0)")
        time.sleep(0.3)
        d.save_screenshot(os.path.join(shots, "error_stop.png"))
        time.sleep(2.0)
        assert len(d.find_elements(By.CSS_SELECTOR, "#captures .capture")) == 1, "the capture did not stay"
        print(f"  capture: {rows} samples around the fault, still shown 2 s later")
        click(d, d.find_element(By.ID, "btn-reset"))
        t, _ = until("disabled after reset", lambda: state_of(d) == "disabled", timeout=5)
        step("reset click -> disabled shown", t, 4.0)
        click(d, d.find_element(By.CSS_SELECTOR, "#captures .dismiss"))
        assert not d.find_elements(By.CSS_SELECTOR, "#captures .capture")

        # Several pages: a second one sees the same, and its motion is refused while the first holds control.
        first = d.current_window_handle
        d.switch_to.new_window("window")
        step("second page load", load(d, srv.port), 5.0)
        click(d, d.find_element(By.ID, "btn-enable"))
        t, msg = until("the refusal", lambda: "refused" in d.find_element(By.ID, "message").text and d.find_element(By.ID, "message").text, timeout=3)
        assert "control" in msg and "32002" in msg, msg
        print(f"  second page: {msg}")
        assert "session" in d.find_element(By.ID, "holder").text
        d.close()
        d.switch_to.window(first)

        # The page survives a restart of serve.
        srv.signal()
        srv.wait()
        t0 = time.monotonic()
        until("the page to show the connection lost", lambda: d.find_element(By.ID, "conn").get_attribute("data-up") == "false", timeout=5)
        port = srv.port
        srv2 = CellServer(a.server, a.source, "--static", www, listen=f"127.0.0.1:{port}")
        t1 = time.monotonic()
        t, _ = until("the page reconnected", lambda: d.find_element(By.ID, "conn").get_attribute("data-up") == "true" and state_of(d) == "disabled", timeout=10)
        step("serve restarted -> page connected again", t, 3.0)
        print(f"  restart: down {t1 - t0:.2f} s")
        errors = severe(d, allow=("WebSocket connection to",))
        assert not errors, f"console errors besides the reconnection attempts: {errors}"
        srv = srv2
        click(d, d.find_element(By.ID, "btn-enable"))
        until("standby after the restart", lambda: state_of(d) == "standby", timeout=3)
        d.set_window_size(1280, 2200)
        time.sleep(0.5)
        d.save_screenshot(os.path.join(shots, "page.png"))
        d.set_window_size(390, 844)  # a phone
        time.sleep(0.5)
        d.save_screenshot(os.path.join(shots, "phone.png"))
        stop = d.find_element(By.ID, "btn-stop")
        assert stop.is_displayed() and stop.rect["x"] + stop.rect["width"] <= 390, stop.rect
        wide = js(d, "[document.documentElement.scrollWidth, window.innerWidth]")
        assert wide[0] <= wide[1], f"on a phone the page is {wide[0]} px wide in a {wide[1]} px window"
        print("timings:", json.dumps([{"step": n, "s": round(s, 3), "limit": lim} for n, s, lim in TIMINGS]))
    except BaseException:
        diagnose(d, srv, shots)
        raise
    finally:
        d.quit()
        if srv.proc.poll() is None:
            srv.signal()
            srv.wait()


def case_latency(a):
    www = os.path.join(a.source, "apps", "cell", "www")
    for pages in (0, 3):
        srv = CellServer(a.ctrl, a.source, "--static", www)
        drivers = []
        try:
            # The pages first: the cell counts wake-ups only in standby and moving, so
            # enabling after they are up makes its figures those of this window alone.
            for _ in range(pages):
                d = browser()
                load(d, srv.port)
                drivers.append(d)
            time.sleep(2)
            for d in drivers:
                r = js(d, "window.lindelta.rates")
                assert r["samples"] >= 200 and r["frames"] >= 20, r
            ctl(srv.url, "enable")
            time.sleep(a.seconds)
            after = ctl(srv.url, "status")["latency_us"]
            rates = [js(d, "window.lindelta.rates") for d in drivers]
            print(f"  {pages} pages open and subscribed: {after['count']} cycles in standby over {a.seconds} s, wake-up latency "
                  f"p50 {after['p50']} µs, p99 {after['p99']} µs, max {after['max']} µs; "
                  f"the pages drew {[round(r['frames']) for r in rates]} frames/s from {[round(r['samples']) for r in rates]} samples/s")
            assert after["count"] >= 0.5 * a.seconds * 1000, after["count"]
        finally:
            for d in drivers:
                d.quit()
            srv.signal()
            srv.wait()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--ctrl", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--case", choices=("page", "latency"), required=True)
    ap.add_argument("--shots", default="page-shots")
    ap.add_argument("--seconds", type=float, default=10.0)
    a = ap.parse_args()
    {"page": case_page, "latency": case_latency}[a.case](a)
    print(f"{a.case}: passed")


if __name__ == "__main__":
    main()
