#!/usr/bin/env python
"""Batch benchmark: a generated catalog through ``exactgrasp batch`` on the pool and on Dask.

Usage::

    python benchmarks/batch.py [--parts 1000] [--min-edges 8] [--max-edges 64] [--ops depth,drop-off]
                               [--noop 2000] [--no-dask] [--out benchmarks/batch-results.json]

The catalog: ``--parts`` seeded basket scenes of :mod:`scenes` (the four families in turn,
edge counts spread over ``[min, max]``), written as JSONL.  The same catalog runs, in one
process of this script, through ``exactgrasp.batch`` (``mode="auto"``, summary lines, results
file as the command writes it) on

* the local process pool with 1 worker and with 2 workers,
* a Dask ``LocalCluster`` of 2 single-threaded worker processes on 127.0.0.1 (started and
  closed inside the timing, as ``--dask-local 2`` does; its start-up is also timed alone).

Reported per run: wall time, parts/s, parts/s per worker, the summed per-part worker time
(``PartResult.seconds``: reading, pose, certification, the line), the worker-busy share, the
peak resident memory of each worker process, and whether the three results files are equal
byte for byte.  The dispatch overhead per task is measured on ``--noop`` empty tasks on the pool
and on the Dask cluster.  From these: how a cluster would scale, ``T ~ c * P / W + d * P``
(per-part cost ``c`` measured on one worker, ``W`` workers, ``d`` the scheduler's per-task
dispatch cost, which a single Dask scheduler pays serially).

The machine is shared and loaded while this runs: compare the ratios of one run, not absolute
times across runs.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))


def make_catalog(path: Path, parts: int, lo: int, hi: int) -> dict:
    import scenes

    sizes = {}
    with open(path, "w") as fh:
        for i in range(parts):
            fam = scenes.FAMILIES[i % len(scenes.FAMILIES)]
            n = lo + (i * 7919) % (hi - lo + 1)
            m = scenes.scene_input(scenes.make_scene(fam, n, seed=i))
            m["id"] = f"{fam}-{n}-{i:05d}"
            fh.write(json.dumps(m) + "\n")
            sizes[n] = sizes.get(n, 0) + 1
    return sizes


def _noop(x):
    return x


def dispatch_overhead(n: int, dask: bool) -> dict:
    """Seconds per empty task: pool (2 workers, as batch submits: one future per task) and Dask."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, wait

    out = {}
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("forkserver")) as ex:
        wait([ex.submit(_noop, i) for i in range(20)])  # start the workers
        t = time.perf_counter()
        wait([ex.submit(_noop, i) for i in range(n)])
        out["pool_seconds_per_task"] = (time.perf_counter() - t) / n
    if dask:
        import logging

        import distributed

        t = time.perf_counter()
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                           dashboard_address=None, silence_logs=logging.CRITICAL)
        client = distributed.Client(cluster)
        out["dask_cluster_start_seconds"] = time.perf_counter() - t
        try:
            client.gather(client.map(_noop, range(20), pure=False))
            t = time.perf_counter()
            client.gather(client.map(_noop, range(n), pure=False))
            out["dask_seconds_per_task"] = (time.perf_counter() - t) / n
        finally:
            client.close()
            t = time.perf_counter()
            cluster.close()
            out["dask_cluster_close_seconds"] = time.perf_counter() - t
    return out


def run_one(label: str, catalog: Path, out: Path, ops, **backend) -> dict:
    import exactgrasp

    t = time.perf_counter()
    run = exactgrasp.batch(str(catalog), ops=ops, output=str(out), mode="auto", **backend)
    per_worker = {}
    busy = 0.0
    seconds = []
    for r in run:
        busy += r.seconds
        seconds.append(r.seconds)
        w = per_worker.setdefault(r.worker, {"parts": 0, "busy_seconds": 0.0, "peak_rss_kib": 0})
        w["parts"] += 1
        w["busy_seconds"] += r.seconds
        w["peak_rss_kib"] = max(w["peak_rss_kib"], r.peak_rss_kib)
    wall = time.perf_counter() - t
    workers = backend.get("workers") or backend.get("dask_local")
    seconds.sort()
    return {"label": label, "backend": run.backend, "workers": workers, "parts": len(seconds), "wall_seconds": wall,
            "parts_per_second": len(seconds) / wall, "parts_per_second_per_worker": len(seconds) / wall / workers,
            "worker_seconds_total": busy, "mean_part_seconds": busy / len(seconds),
            "median_part_seconds": seconds[len(seconds) // 2], "max_part_seconds": seconds[-1],
            "busy_share": busy / (wall * workers), "counts": dict(run.counts),
            "peak_rss_mib_per_worker": sorted(round(w["peak_rss_kib"] / 1024, 1) for w in per_worker.values()),
            "file_bytes": out.stat().st_size}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--parts", type=int, default=1000)
    p.add_argument("--min-edges", type=int, default=8)
    p.add_argument("--max-edges", type=int, default=64)
    p.add_argument("--ops", default="depth,drop-off")
    p.add_argument("--noop", type=int, default=2000)
    p.add_argument("--no-dask", action="store_true")
    p.add_argument("--out", default=str(HERE / "batch-results.json"))
    p.add_argument("--keep", action="store_true", help="keep the catalog and the results files (printed)")
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="exactgrasp-batch-bench-") as d:
        if args.keep:
            d = tempfile.mkdtemp(prefix="exactgrasp-batch-bench-")
            print(f"files in {d}")
        return _bench(args, Path(d))


def _bench(args, tmp: Path) -> int:
    ops = tuple(args.ops.split(","))
    t = time.perf_counter()
    sizes = make_catalog(tmp / "catalog.jsonl", args.parts, args.min_edges, args.max_edges)
    report_sizes = {str(k): v for k, v in sorted(sizes.items())}
    gen = time.perf_counter() - t
    runs = [run_one("pool x1", tmp / "catalog.jsonl", tmp / "pool1.jsonl", ops, workers=1),
            run_one("pool x2", tmp / "catalog.jsonl", tmp / "pool2.jsonl", ops, workers=2)]
    if not args.no_dask:
        runs.append(run_one("dask LocalCluster x2", tmp / "catalog.jsonl", tmp / "dask2.jsonl", ops, dask_local=2))
    files = [(tmp / f).read_bytes() for f in ("pool1.jsonl", "pool2.jsonl", "dask2.jsonl")
             if (tmp / f).exists()]
    overhead = dispatch_overhead(args.noop, not args.no_dask)
    one, two = runs[0], runs[1]
    report = {
        "meta": {"parts": args.parts, "edges": [args.min_edges, args.max_edges], "ops": list(ops), "mode": "auto",
                 "python": platform.python_version(), "cpus": os.cpu_count(),
                 "load_average_at_end": os.getloadavg(), "catalog_generation_seconds": gen,
                 "parts_by_edges": report_sizes,
                 "note": "shared, loaded machine: compare ratios within this run"},
        "runs": runs, "dispatch": overhead,
        "identical_files": all(f == files[0] for f in files), "files_compared": len(files),
        "speedup_pool2_over_pool1": one["wall_seconds"] / two["wall_seconds"],
    }
    c = one["mean_part_seconds"]
    lines = ["| run | wall s | parts/s | parts/s/worker | mean part s | busy | peak RSS MiB per worker |",
             "|---|---|---|---|---|---|---|"]
    for r in runs:
        lines.append(f"| {r['label']} | {r['wall_seconds']:.1f} | {r['parts_per_second']:.2f} | "
                     f"{r['parts_per_second_per_worker']:.2f} | {r['mean_part_seconds']:.3f} | "
                     f"{r['busy_share']:.0%} | {', '.join(map(str, r['peak_rss_mib_per_worker']))} |")
    lines.append("")
    lines.append(f"pool x2 / pool x1 speed-up: {report['speedup_pool2_over_pool1']:.2f}; "
                 f"result files identical: {report['identical_files']} ({len(files)} compared)")
    lines.append(f"dispatch per empty task: pool {overhead['pool_seconds_per_task'] * 1e3:.2f} ms"
                 + (f", Dask {overhead['dask_seconds_per_task'] * 1e3:.2f} ms; LocalCluster start "
                    f"{overhead['dask_cluster_start_seconds']:.1f} s" if "dask_seconds_per_task" in overhead else ""))
    if len(runs) > 2:
        d = runs[2]
        report["dask_overhead_vs_pool2"] = d["wall_seconds"] / two["wall_seconds"] - 1
        lines.append(f"Dask x2 against pool x2: {report['dask_overhead_vs_pool2']:+.1%} wall time "
                     f"(cluster start and stop included)")
        dd = overhead["dask_seconds_per_task"]
        report["scaling"] = {"per_part_seconds_one_worker": c, "dask_dispatch_seconds_per_task": dd,
                             "example_100k_parts_64_workers_hours": (c * 100_000 / 64 + dd * 100_000) / 3600,
                             "scheduler_bound_workers": c / dd if dd > 0 else None}
        lines.append(f"scaling: T ~ c P / W + d P with c = {c * 1e3:.0f} ms (one worker), d = {dd * 1e3:.2f} ms: "
                     f"100 000 parts on 64 workers ~ {report['scaling']['example_100k_parts_64_workers_hours']:.2f} h; "
                     f"the scheduler saturates near W = c / d ~ {c / dd:.0f} workers")
    text = "\n".join(lines)
    print(text)
    report["table"] = text
    Path(args.out).write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
