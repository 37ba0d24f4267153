"""Re-run issue 27's table of hostile inputs and fault trials; print what each category gives.

``python tests/scenarios/hostile_inputs.py [--json] [--signals N]``

Every case runs in its own process (``python -m ...``) in a fresh sandbox directory, with a time
limit.  A case counts as

* a traceback: ``Traceback`` on stderr;
* a hang: still running at its limit (then killed);
* a write outside the target: anything in the sandbox changed but the case's target (a link's target,
  a device, a file beside), or a victim file changed;
* silently accepted: a case that must be refused (exit != 0, one line) exited 0, or a refusal that
  was not one line.

Not a test (it takes minutes); ``tests/scenarios/test_fuzz.py`` and ``test_fault_trials.py`` are the
suite's share of it.  Cases that need root (a small tmpfs, ``/dev/full``) are skipped elsewhere, and
counted as skipped.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
PY = sys.executable


@dataclass
class Case:
    category: str
    name: str
    argv: list  # after ``python``; "{s}" is the sandbox
    refuse: bool = True  # must exit != 0 with one line
    target: str | None = None  # the sandbox path the case may write
    setup: object = None  # callable(sandbox)
    signal_after: tuple | None = None  # (seconds, signum)
    timeout: float = 120.0
    root: bool = False
    victims: tuple = ()  # sandbox files that must keep their content
    codes: tuple = ()  # allowed exit codes when not refused (default: 0)
    extra: dict = field(default_factory=dict)


def _spec(name: str, text: str):
    def make(s: Path) -> None:
        (s / name).write_text(text)
    return make


SWEEP = 'name = "x"\nscenario = "measurement1"\ncontrollers = ["p"]\nsamples = 1\nseed = 1\nduration_s = 0.1\n'
TUNE = ('name = "t"\ncontroller = "p"\ngenerations = 1\npopulation = 2\nplants = 0\nseed = 7\n'
        'objective = "tip_rms_error_mm"\nreduce = "max"\n')
VAR = '[variables]\n"p.kp_v_per_m" = { low = 50.0, high = 1000.0 }\n'


def _run_dir(s: Path, name: str = "run", **metrics) -> None:
    subprocess.run([PY, "-m", "scenarios", "run", "pendulum-step", "--duration", "0.1", "--no-record",
                    "--no-progress", "--out", str(s / name)], cwd=REPO, env=_env(), capture_output=True, timeout=300)
    if metrics:
        path = s / name / "metrics.json"
        m = json.loads(path.read_text())
        m.update(metrics)
        path.write_text(json.dumps(m))


def _list_metrics(s: Path) -> None:
    _run_dir(s)
    (s / "run" / "metrics.json").write_text("[1, 2]")


def _victim_link(name: str):
    def make(s: Path) -> None:
        (s / "victim").write_text("keep")
        (s / name).symlink_to(s / "victim")
    return make


def _gym(code: str) -> list:
    """A snippet of the Gymnasium API: its ``ValueError`` (the API's refusal) printed as one line, exit 2; any
    other exception is a traceback."""
    body = "\n".join("    " + line for line in code.splitlines())
    return ["-c", "import sys, numpy as np, gymnasium as gym, scenarios.gym\ntry:\n" + body +
            "\nexcept ValueError as exc:\n    print(f'ValueError: {exc}', file=sys.stderr)\n    sys.exit(2)\n"]


def cases() -> list[Case]:
    run = ["-m", "scenarios", "run"]
    out = ["--out", "{s}/out", "--no-progress"]
    c = [
        # -- hangs, signals, writes
        Case("hangs/signals/writes", "full disk while recording (2 MB tmpfs)", run + ["measurement1", "--duration", "3",
             "--out", "{s}/small/out", "--no-progress"], root=True, extra={"tmpfs": "2m"}, target="small"),
        Case("hangs/signals/writes", "mjcf export onto a symlink", ["-m", "systems.boom.export", "--out", "{s}/link"],
             setup=_victim_link("link"), victims=("victim",)),
        Case("hangs/signals/writes", "mjcf export onto /dev/null", ["-m", "systems.boom.export", "--out", "/dev/null"]),
        Case("hangs/signals/writes", "mjcf export onto /dev/full", ["-m", "systems.boom.export", "--out", "/dev/full"]),
        Case("hangs/signals/writes", "run with a <out>.lock symlink", run + ["pendulum-step", "--duration", "0.1",
             "--no-record"] + out, setup=_victim_link("out.lock"), victims=("victim",)),
        Case("hangs/signals/writes", "sweep --out /", ["-m", "scenarios", "sweep", "{s}/x.toml", "--out", "/",
             "--workers", "1"], setup=_spec("x.toml", SWEEP)),
        Case("hangs/signals/writes", "sweep --out <a run directory>", ["-m", "scenarios", "sweep", "{s}/x.toml",
             "--out", "{s}/run", "--workers", "1"], setup=lambda s: (_spec("x.toml", SWEEP)(s), _run_dir(s))),
        Case("hangs/signals/writes", "plot onto a symlink", ["-m", "scenarios.plot", "{s}/run", "--out", "{s}/link.png"],
             setup=lambda s: (_run_dir(s), _victim_link("link.png")(s)), victims=("victim",)),
        Case("hangs/signals/writes", "render onto a symlink", ["-m", "scenarios", "render", "{s}/run", "--out",
             "{s}/link.png"], setup=lambda s: (_run_dir(s), _victim_link("link.png")(s)), victims=("victim",)),
        Case("hangs/signals/writes", "leftover .out.old-* with foreign files", run + ["pendulum-step", "--duration",
             "0.1", "--no-record"] + out, refuse=False, target="out",
             setup=lambda s: ((s / ".out.old-0123").mkdir(), (s / ".out.old-0123" / "thesis.tex").write_text("keep")),
             victims=(".out.old-0123/thesis.tex",)),
        # -- tracebacks on bad input
        Case("bad input", "run --duration 1e308", run + ["measurement1", "--duration", "1e308"] + out),
        Case("bad input", "--option sine_start_s=1e308", run + ["measurement2", "--option", "sine_start_s=1e308"] + out),
        Case("bad input", "--option sine_start_s=abc", run + ["measurement2", "--option", "sine_start_s=abc"] + out),
        Case("bad input", "free-vibration tip_force_n=1e308", run + ["free-vibration", "--option",
             "tip_force_n=1e308"] + out),
        Case("bad input", "gains file whose base is itself", run + ["measurement1", "--gains", "{s}/g.toml"] + out,
             setup=lambda s: (s / "g.toml").write_text(f'controller = "vdc"\nbase = "{s}/g.toml"\n')),
        *[Case("bad input", f"boom-modes --length {v}", ["-m", "scenarios", "boom-modes", "--length", v])
          for v in ("1e100", "1e308", "1e-300")],
        Case("bad input", "sweep --scheduler bogus", ["-m", "scenarios", "sweep", "{s}/x.toml", "--out", "{s}/sw",
             "--scheduler", "bogus"], setup=_spec("x.toml", SWEEP)),
        Case("bad input", 'sweep "plant.tip_mass_kg" = ["a","b"]', ["-m", "scenarios", "sweep", "{s}/x.toml", "--out",
             "{s}/sw"], setup=_spec("x.toml", SWEEP + '[parameters]\n"plant.tip_mass_kg" = ["a", "b"]\n')),
        Case("bad input", "sweep --resume over a list line", ["-m", "scenarios", "sweep", "{s}/x.toml", "--out",
             "{s}/sw", "--resume", "--workers", "1", "--no-progress"], refuse=False, target="sw",
             setup=lambda s: (_spec("x.toml", SWEEP + '[parameters]\n"plant.tip_mass_kg" = [60.0]\n')(s),
                              (s / "sw").mkdir(), (s / "sw" / ".flexboom-sweep").write_text(""),
                              (s / "sw" / "results.jsonl").write_text("[1, 2]\n")), timeout=240),
        *[Case("bad input", f"tune spec {label}", ["-m", "scenarios", "tune", "{s}/t.toml", "--out", "{s}/g.toml"],
               setup=_spec("t.toml", TUNE + text))
          for label, text in (('low = "abc"', 'scenarios = ["measurement1"]\n[variables]\n"p.kp_v_per_m" = '
                                              '{ low = "abc", high = 1000.0 }\n'),
                              ("scenarios = []", "scenarios = []\n" + VAR),
                              ('sigma0 = "abc"', 'scenarios = ["measurement1"]\nsigma0 = "abc"\n' + VAR),
                              ('base = "nosuch"', 'scenarios = ["measurement1"]\nbase = "nosuch"\n' + VAR))],
        Case("bad input", "render: metrics duration_s 1e308", ["-m", "scenarios", "render", "{s}/run", "--out",
             "{s}/x.png"], setup=lambda s: _run_dir(s, duration_s=1e308)),
        Case("bad input", "render: metrics.json a list", ["-m", "scenarios", "render", "{s}/run", "--out", "{s}/x.png"],
             setup=_list_metrics),
        Case("bad input", "render under a parent that is a file", ["-m", "scenarios", "render", "{s}/run", "--out",
             "{s}/file/x.png"], setup=lambda s: (_run_dir(s), (s / "file").write_text(""))),
        Case("bad input", "render onto a full disk", ["-m", "scenarios", "render", "{s}/run", "--out",
             "{s}/small/x.png"], root=True, extra={"tmpfs": "64k", "fill": True}, setup=_run_dir),
        Case("bad input", "scenarios.plot on a list-shaped metrics.json", ["-m", "scenarios.plot", "{s}/run", "--out",
             "{s}/p.png"], refuse=False, target="p.png", setup=_list_metrics),
        Case("bad input", "scenarios.docs --readme /nonexistent.md --check", ["-m", "scenarios.docs", "--readme",
             "/nonexistent.md", "--check"]),
        Case("bad input", "SIGINT during tune --workers 1", ["-m", "scenarios", "tune", "tune_p", "--out",
             "{s}/g.toml", "--workers", "1", "--no-progress"], signal_after=(6.0, signal.SIGINT), codes=(130,),
             refuse=False),
        Case("bad input", "SIGINT during sweep start-up", ["-m", "scenarios", "sweep", "smoke", "--out", "{s}/sw",
             "--workers", "1", "--no-progress"], signal_after=(2.5, signal.SIGINT), codes=(130,), refuse=False),
        Case("bad input", "signals boom | head -3", ["-c", "import subprocess, sys\np = subprocess.Popen([sys.executable,"
             " '-m', 'scenarios', 'signals', 'boom'], stdout=subprocess.PIPE, stderr=subprocess.PIPE)\n"
             "p.stdout.readline(); p.stdout.close(); err = p.stderr.read().decode(); p.wait()\n"
             "sys.stderr.write(err); sys.exit(p.returncode)"], refuse=False),
        Case("bad input", "flexboom list | head -2", ["-c", "import subprocess, sys\np = subprocess.Popen([sys.executable,"
             " '-m', 'scenarios', 'list'], stdout=subprocess.PIPE, stderr=subprocess.PIPE)\n"
             "p.stdout.readline(); p.stdout.close(); err = p.stderr.read().decode(); p.wait()\n"
             "sys.stderr.write(err); sys.exit(p.returncode)"], refuse=False),
        # -- accepted although wrong
        Case("accepted although wrong", "free-vibration tip_force_n=-1e12", run + ["free-vibration", "--option",
             "tip_force_n=-1e12"] + out),
        Case("accepted although wrong", "--plant tip_mass_kg=1e6", run + ["measurement1", "--plant",
             "tip_mass_kg=1e6"] + out),
        Case("accepted although wrong", "--option sensor_noise_scale=1e308", run + ["measurement1", "--option",
             "sensor_noise_scale=1e308"] + out),
        Case("accepted although wrong", "measurement1 --option sine_start_s=20", run + ["measurement1", "--option",
             "sine_start_s=20"] + out),
        Case("accepted although wrong", "measurement1 --option sine_amplitude_deg=5", run + ["measurement1",
             "--option", "sine_amplitude_deg=5"] + out),
        Case("accepted although wrong", "render --time with .gif", ["-m", "scenarios", "render", "{s}/run", "--out",
             "{s}/x.gif", "--time", "0.05"], setup=_run_dir),
        Case("accepted although wrong", "render --fps with .png", ["-m", "scenarios", "render", "{s}/run", "--out",
             "{s}/x.png", "--fps", "5"], setup=_run_dir),
        Case("accepted although wrong", "a repeated --option KEY", run + ["measurement1", "--option",
             "path_order=3", "--option", "path_order=5"] + out),
        Case("accepted although wrong", "render: metrics gains = /etc/passwd", ["-m", "scenarios", "render", "{s}/run",
             "--out", "{s}/x.png"], refuse=False, target="x.png", codes=(0, 2),
             setup=lambda s: _run_dir(s, gains="/etc/passwd"), extra={"no_read": "/etc/passwd"}),
        Case("accepted although wrong", 'sweep "plant.segments" = [2.5]', ["-m", "scenarios", "sweep", "{s}/x.toml",
             "--out", "{s}/sw"], setup=_spec("x.toml", SWEEP + '[parameters]\n"plant.segments" = [2.5]\n')),
        Case("accepted although wrong", "sweep goal on a nonexistent metric", ["-m", "scenarios", "sweep",
             "{s}/x.toml", "--out", "{s}/sw"], setup=_spec("x.toml", SWEEP + '[parameters]\n"plant.tip_mass_kg" = '
                                                           '[60.0]\n[goals]\nnosuch = { max = 1.0 }\n')),
        Case("accepted although wrong", "tune: unknown objective", ["-m", "scenarios", "tune", "{s}/t.toml", "--out",
             "{s}/g.toml"], setup=_spec("t.toml", TUNE.replace("tip_rms_error_mm", "bogus")
                                         + 'scenarios = ["measurement1"]\n' + VAR)),
        Case("accepted although wrong", "tune: negative gain bounds", ["-m", "scenarios", "tune", "{s}/t.toml", "--out",
             "{s}/g.toml"], setup=_spec("t.toml", TUNE + 'scenarios = ["measurement1"]\n[variables]\n'
                                         '"p.kp_v_per_m" = { low = -50.0, high = 1000.0 }\n')),
        Case("accepted although wrong", "tune: an open-loop scenario", ["-m", "scenarios", "tune", "{s}/t.toml",
             "--out", "{s}/g.toml"], setup=_spec("t.toml", TUNE + 'scenarios = ["valve-step"]\n' + VAR)),
        *[Case("accepted although wrong", f"Boom-v0 action {label}", _gym(
            "env = gym.make('flexboom/Boom-v0', duration_s=0.1); env.reset(seed=0)\n"
            f"env.step({expr})"), extra={"gym": True})
          for label, expr in (("inf", "np.array([np.inf])"), ("(2,)", "np.zeros(2)"), ("(3,3)", "np.zeros((3, 3))"),
                              ("complex", "np.array([0.1j])"), ("bool", "np.array([True])"), ("empty", "[]"))],
        Case("accepted although wrong", "gym render_width=0", _gym("gym.make('flexboom/Pendulum-v0', render_width=0)"),
             extra={"gym": True}),
        Case("accepted although wrong", "gym duration_s=1e308", _gym("gym.make('flexboom/Pendulum-v0', "
                                                                   "duration_s=1e308)"), extra={"gym": True}),
        Case("accepted although wrong", "module entry point: usage in one line", ["-m", "scenarios.sweep", "--bogus"]),
    ]
    return c


def _env() -> dict:
    return dict(os.environ, PYTHONPATH=str(REPO), RUST_LOG="off")


def _tree(root: Path) -> dict:
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            st = p.lstat()
            out[str(p.relative_to(root))] = (st.st_mode,) if p.is_dir() and not p.is_symlink() else (
                st.st_mode, st.st_size, st.st_mtime_ns)
    return out


def _mount(path: Path, size: str) -> bool:
    path.mkdir(exist_ok=True)
    return subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)],
                          capture_output=True).returncode == 0


def run_case(case: Case) -> dict:
    res = {"category": case.category, "name": case.name, "traceback": False, "hang": False, "outside": False,
           "accepted": False, "skipped": None}
    with tempfile.TemporaryDirectory(prefix="hostile-") as tmp:
        s = Path(tmp)
        mounted = None
        if "tmpfs" in case.extra:
            if os.geteuid() != 0 or not _mount(s / "small", case.extra["tmpfs"]):
                res["skipped"] = "needs root to mount a tmpfs"
                return res
            mounted = s / "small"
        try:
            if case.setup is not None:
                case.setup(s)
            if case.extra.get("fill"):  # the small file system full
                fd = os.open(s / "small" / "fill", os.O_WRONLY | os.O_CREAT)
                try:
                    while os.write(fd, b"\0" * 4096):
                        pass
                except OSError:
                    pass
                finally:
                    os.close(fd)
            victims = {v: (s / v).read_bytes() for v in case.victims}
            devices = {d: os.stat(d).st_mode for d in ("/dev/null", "/dev/full") if os.path.exists(d)}
            root_before = set(os.listdir("/"))
            before = _tree(s)
            argv = [a.replace("{s}", str(s)) for a in case.argv]
            t0 = time.monotonic()
            proc = subprocess.Popen([PY, *argv], cwd=REPO, env=_env(), stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True)
            if case.signal_after is not None:
                time.sleep(case.signal_after[0])
                try:
                    proc.send_signal(case.signal_after[1])
                except ProcessLookupError:
                    pass
            try:
                _, err = proc.communicate(timeout=case.timeout)
            except subprocess.TimeoutExpired:
                proc.kill()
                _, err = proc.communicate()
                res["hang"] = True
            res["wall_s"] = round(time.monotonic() - t0, 1)
            res["code"] = proc.returncode
            res["stderr"] = err.strip().splitlines()[-1][:160] if err.strip() else ""
            res["traceback"] = "Traceback" in err
            after = _tree(s)
            changed = {k for k in set(before) | set(after) if before.get(k) != after.get(k)}
            allowed = case.target
            outside = sorted(k for k in changed if not (allowed and (k == allowed or k.startswith(allowed + "/"))))
            outside = [k for k in outside if k not in ("small",)]
            bad_victims = [v for v, b in victims.items() if not (s / v).exists() or (s / v).read_bytes() != b]
            bad_devices = [d for d, m in devices.items() if not os.path.exists(d) or os.stat(d).st_mode != m]
            root_new = sorted(set(os.listdir("/")) - root_before)
            res["outside"] = bool(outside or bad_victims or bad_devices or root_new)
            if res["outside"]:
                res["outside_paths"] = outside + bad_victims + bad_devices + root_new
            lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("warning: ")]
            if case.refuse:
                res["accepted"] = proc.returncode == 0 or len(lines) != 1
            else:
                res["accepted"] = proc.returncode not in (case.codes or (0,))
        finally:
            if mounted is not None:
                subprocess.run(["umount", "-l", str(mounted)], capture_output=True)
    return res


def signal_trials(n: int, seed: int = 27) -> list[dict]:
    """``n`` SIGINT/SIGTERM at random moments of ``run pendulum-step`` over an earlier run."""
    rng = random.Random(seed)
    out = []
    with tempfile.TemporaryDirectory(prefix="hostile-signals-") as tmp:
        base = [PY, "-m", "scenarios", "run", "pendulum-step", "--duration", "0.3", "--no-progress", "--out"]
        t0 = time.monotonic()
        subprocess.run(base + [str(Path(tmp) / "probe")], cwd=REPO, env=_env(), capture_output=True, timeout=300)
        length = time.monotonic() - t0
    for _ in range(n):
        delay, signum = rng.uniform(0.0, 1.05 * length), rng.choice([signal.SIGINT, signal.SIGTERM])
        case = Case("signals at random moments", f"{signal.Signals(signum).name} at {delay:.2f} s",
                    base[1:] + ["{s}/out"], refuse=False, target="out", setup=lambda s: _run_dir(s, "out"),
                    signal_after=(delay, signum), codes=(0, 128 + signum))
        res = run_case(case)
        res["accepted"] = res["accepted"] or (res.get("code") == 0 and "interrupted" in res.get("stderr", ""))
        if res.get("code") == -signum and not res.get("stderr") and not res["outside"]:
            # killed by the default action before the interpreter ran any of the project's code (its first
            # ~30 ms): 128 + signum to the shell, nothing written, but no line -- a limit of any Python program
            res["accepted"] = False
            res["note"] = "killed in the interpreter's start-up (no handler yet): exit 128+signum, no line"
        out.append(res)
    return out


def table(results: list[dict]) -> list[dict]:
    rows: dict = {}
    for r in results:
        row = rows.setdefault(r["category"], {"category": r["category"], "tried": 0, "skipped": 0, "tracebacks": 0,
                                              "hangs": 0, "writes outside the target": 0, "silently accepted": 0})
        if r["skipped"]:
            row["skipped"] += 1
            continue
        row["tried"] += 1
        row["tracebacks"] += r["traceback"]
        row["hangs"] += r["hang"]
        row["writes outside the target"] += r["outside"]
        row["silently accepted"] += r["accepted"]
    return list(rows.values())


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--json", action="store_true", help="every case as JSON")
    p.add_argument("--signals", type=int, default=12, help="signal trials at random moments (default 12)")
    p.add_argument("-k", default=None, help="only cases whose name contains this")
    args = p.parse_args(argv)
    selected = [c for c in cases() if args.k is None or args.k in c.name]
    results = []
    for case in selected:
        r = run_case(case)
        results.append(r)
        flags = [k for k in ("traceback", "hang", "outside", "accepted") if r[k]]
        print(f"{case.category:<24} {case.name:<46} {'skipped: ' + r['skipped'] if r['skipped'] else 'code ' + str(r.get('code'))}"
              f" {'PROBLEM: ' + ', '.join(flags) if flags else 'ok'} | {r.get('stderr', '')[:110]}", flush=True)
    if args.signals and args.k is None:
        for r in signal_trials(args.signals):
            results.append(r)
            flags = [k for k in ("traceback", "hang", "outside", "accepted") if r[k]]
            print(f"{r['category']:<24} {r['name']:<46} code {r.get('code')} "
                  f"{'PROBLEM: ' + ', '.join(flags) if flags else 'ok'} | {r.get('note') or r.get('stderr', '')[:110]}",
                  flush=True)
        early = sum(1 for r in results if r.get("note"))
        if early:
            print(f"({early} signal trial(s) killed in the interpreter's start-up, before any handler: exit 128+signum "
                  f"to the shell, nothing written, no line)")
    rows = table(results)
    print()
    print("| category | tried | tracebacks | hangs | writes outside the target | silently accepted | skipped |")
    print("|---|---|---|---|---|---|---|")
    for row in rows:
        print(f"| {row['category']} | {row['tried']} | {row['tracebacks']} | {row['hangs']} | "
              f"{row['writes outside the target']} | {row['silently accepted']} | {row['skipped']} |")
    if args.json:
        print(json.dumps(results, indent=1, default=str))
    bad = sum(r["traceback"] + r["hang"] + r["outside"] + r["accepted"] for r in results)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
