"""Same-run wall times of a 12-DOF tolerance study: the release CLI, hb.tolerance on
local threads, and hb.tolerance on a 2-worker Dask LocalCluster(processes=True).

    python python/benches/tolerance_1000.py [--samples 1000] [--grade 6] [--seed 2]
        [--cli PATH] [--only cli,local,dask] [--build] [--record FILE.json]

``--build`` first builds the extension with ``maturin build --release`` (into
``$CARGO_TARGET_DIR``, default ``target``) and installs that wheel into the running
interpreter (use a venv); without it the installed ``herringbone`` is timed. Either
way the run refuses an extension that is not a release build
(``herringbone._native.build_profile``; ``--allow-dev`` times it anyway, saying so).

Each run prints and records its wall time, the CPU time of this process and of its
children (the CLI), for Dask the CPU time of **each worker** process (from the
workers' own ``getrusage``), and the 1-minute load average at the start, at the end
and its mean and maximum over the run (sampled every 2 s: the machine is shared, and
a number means little without it). The studies must give the same statistics; the
script checks that the percentiles agree exactly. Not a test (no timing in tests).
"""

import argparse
import glob
import json
import os
import pathlib
import resource
import shutil
import subprocess
import sys
import threading
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def load() -> float:
    return os.getloadavg()[0]


class LoadSampler:
    """The 1-minute load average every `every` seconds while a run lasts."""

    def __init__(self, every: float = 2.0):
        self.every, self.values = every, []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            self.values.append(load())
            self._stop.wait(self.every)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        self.values.append(load())


def build_release_wheel() -> None:
    """maturin build --release into $CARGO_TARGET_DIR, then pip install the wheel."""
    maturin = shutil.which("maturin") or str(pathlib.Path(sys.executable).parent / "maturin")
    if not os.path.exists(maturin):
        raise SystemExit("--build needs maturin on PATH (pip install maturin)")
    target = os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target"))
    out = pathlib.Path(target) / "wheels-release"
    t0 = time.perf_counter()
    subprocess.run([maturin, "build", "--release", "-m", str(ROOT / "python" / "Cargo.toml"),
                    "--out", str(out)], check=True, env={**os.environ, "CARGO_TARGET_DIR": target})
    wheels = sorted(glob.glob(str(out / "herringbone-*.whl")), key=os.path.getmtime)
    subprocess.run([sys.executable, "-m", "pip", "install", "--force-reinstall", "--no-deps",
                    "-q", wheels[-1]], check=True)
    print(f"built and installed {wheels[-1]} ({time.perf_counter() - t0:.0f} s)", flush=True)


def worker_cpu(client) -> dict:
    """user + system CPU seconds of each Dask worker process, by worker address."""
    def cpu():
        r = resource.getrusage(resource.RUSAGE_SELF)
        return r.ru_utime + r.ru_stime
    return client.run(cpu)


def timed(name, fn, record):
    c0 = resource.getrusage(resource.RUSAGE_SELF)
    k0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    l0 = load()
    extra = {}
    with LoadSampler() as ls:
        t0 = time.perf_counter()
        out = fn(extra)
        wall = time.perf_counter() - t0
    c1 = resource.getrusage(resource.RUSAGE_SELF)
    k1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)
    kids = (k1.ru_utime - k0.ru_utime) + (k1.ru_stime - k0.ru_stime)
    la = ls.values
    rec = {"wall_s": wall, "cpu_this_process_s": cpu, "cpu_children_s": kids,
           "load_start": l0, "load_end": la[-1], "load_mean": sum(la) / len(la),
           "load_max": max(la), **extra}
    record[name] = rec
    workers = "".join(f", worker {i} CPU {c:.1f} s"
                      for i, c in enumerate(extra.get("cpu_per_worker_s", [])))
    print(f"{name}: wall {wall:.1f} s, CPU (this process) {cpu:.1f} s, children {kids:.1f} s"
          f"{workers}, load {l0:.1f} -> {la[-1]:.1f} (mean {rec['load_mean']:.1f}, "
          f"max {rec['load_max']:.1f})", flush=True)
    return out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--grade", type=int, default=6)
    ap.add_argument("--seed", type=int, default=2)
    ap.add_argument("--case", default=str(EXAMPLES / "paper000_contact_ratio_330.toml"))
    ap.add_argument("--cli", default=None)
    ap.add_argument("--only", default="cli,local,dask")
    ap.add_argument("--build", action="store_true",
                    help="maturin build --release and install the wheel first")
    ap.add_argument("--allow-dev", action="store_true",
                    help="time a dev-profile extension (recorded as such)")
    ap.add_argument("--record", default=None, help="write the numbers to this JSON file")
    a = ap.parse_args()
    if a.build:
        build_release_wheel()
    import herringbone as hb  # after --build: the wheel just installed

    profile = getattr(hb._native, "build_profile", "unknown")
    if profile != "release" and not a.allow_dev:
        raise SystemExit(f"herringbone._native is a {profile!r} build ({hb._native.__file__}): "
                         "rerun with --build (maturin build --release), or --allow-dev")
    only = set(a.only.split(","))
    case = hb.Case.load(a.case)
    results, record = {}, {}
    print(f"{a.samples} samples, grade {a.grade}, seed {a.seed}, {a.case}, "
          f"{os.cpu_count()} CPUs, extension {profile} ({hb._native.__file__})", flush=True)
    if "cli" in only and a.cli:
        def cli(extra):
            p = subprocess.run([a.cli, "tolerance", a.case, "--grade", str(a.grade),
                                "--samples", str(a.samples), "--seed", str(a.seed),
                                "--json", "--quiet"], capture_output=True, text=True)
            if p.returncode != 0:
                print(p.stderr, file=sys.stderr)
            return json.loads(p.stdout)
        results["cli"] = timed("release CLI (rayon, 2 threads)", cli, record)
    if "local" in only:
        results["local"] = timed("hb.tolerance, local threads (max_workers=2)",
                                 lambda extra: hb.tolerance(case, a.grade, a.samples, a.seed,
                                                            max_workers=2).summary, record)
    if "dask" in only:
        import distributed

        def dask(extra):
            cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1,
                                               processes=True, dashboard_address=None)
            try:
                with distributed.Client(cluster) as client:
                    c0 = worker_cpu(client)
                    t0 = time.perf_counter()
                    s = hb.tolerance(case, a.grade, a.samples, a.seed, client=client).summary
                    extra["study_wall_s"] = time.perf_counter() - t0
                    c1 = worker_cpu(client)
                    extra["cpu_per_worker_s"] = [c1[w] - c0.get(w, 0.0) for w in sorted(c1)]
                    return s
            finally:
                cluster.close()
        results["dask"] = timed("hb.tolerance, Dask LocalCluster 2 workers (processes)", dask,
                                record)
    names = list(results)
    for n in names[1:]:
        same = [o["quantiles"] for o in results[n]["outputs"]] == \
               [o["quantiles"] for o in results[names[0]]["outputs"]]
        print(f"{n} percentiles equal {names[0]}'s: {same}")
        record[f"{n}_percentiles_equal_{names[0]}"] = same
    first = results[names[0]]
    for o in first["outputs"]:
        q = {x["p"]: x for x in o["quantiles"]}
        print(f"  {o['key']}: P50 {q[0.5]['estimate']:.4g} [{q[0.5]['ci_low']:.4g}, "
              f"{q[0.5]['ci_high']:.4g}], P95 {q[0.95]['estimate']:.4g} [{q[0.95]['ci_low']:.4g}, "
              f"{q[0.95]['ci_high']:.4g}]")
    print(f"failed: {len(first['failed'])}")
    if a.record:
        meta = {"samples": a.samples, "grade": a.grade, "seed": a.seed, "case": a.case,
                "cpus": os.cpu_count(), "extension": profile,
                "outputs": [o["key"] for o in first["outputs"]],
                "failed": len(first["failed"]), "notes": first.get("notes", []),
                "date_utc": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime())}
        pathlib.Path(a.record).write_text(json.dumps({**meta, "runs": record}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
