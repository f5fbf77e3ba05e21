"""``exactgrasp batch``: certify a catalog of parts (JSONL, folder, glob) on a process pool or Dask."""
from __future__ import annotations

import json
import sys

NAME = "batch"
HELP = "certify a catalog of parts (JSONL of scenes, folder or glob of scene / CAD files): one JSON line per part"
EXAMPLE = """examples:
  exactgrasp batch 'parts/*.dxf' -o results.jsonl --workers 2
  exactgrasp batch catalog.jsonl -o results.jsonl --ops depth --fast --dask-local 2"""


def add_arguments(c) -> None:
    from ._common import add_part_options

    c.add_argument("catalog", help="a JSONL of scenes, a folder or a glob of part files (.json .wkt .geojson .dxf "
                                   ".svg), one part file, or '-' (JSONL on standard input)")
    c.add_argument("-o", "--output", required=True, metavar="OUT.jsonl",
                   help="results, one JSON line per part and pose; resumed if it exists")
    c.add_argument("--ops", default="depth,drop-off", metavar="OPS",
                   help="comma-separated operations per part: layout, depth, drop-off (default depth,drop-off)")
    c.add_argument("--mode", choices=["auto", "exact", "float"], default="auto", help="number field (default auto)")
    back = c.add_mutually_exclusive_group()
    back.add_argument("--workers", type=int, metavar="N", help="local process pool of N workers (default: one per "
                                                              "CPU; 0 runs in this process)")
    back.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on an existing Dask cluster (extra dask)")
    back.add_argument("--dask-local", type=int, metavar="N", help="start a Dask LocalCluster of N workers on "
                                                                  "127.0.0.1 (extra dask)")
    c.add_argument("--budget", type=float, metavar="SECONDS", help="wall-clock budget per part and pose; a part "
                                                                   "over it is a 'budget' line")
    c.add_argument("--memory-limit", type=float, metavar="GIB", help="address-space limit per pool worker (GiB)")
    c.add_argument("--detail", choices=["summary", "full"], default="summary",
                   help="headline numbers per operation (default) or the full single-part JSON reports")
    c.add_argument("--retry-failed", action="store_true", help="on resume, run error and budget lines again")
    c.add_argument("--fast", action="store_true", help="depth by the contour search only (milliseconds; a lower "
                   "bound unless its escape is certified), no escape proof")
    c.add_argument("--stats", action="store_true", help="add the interval filters' counts to each result")
    c.add_argument("--timings", metavar="FILE", help="write seconds, worker and peak memory per part (JSONL)")
    bar = c.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None,
                     help="show the progress bar (default: when stderr is a terminal)")
    bar.add_argument("--no-progress", dest="progress", action="store_false", help="never show the progress bar")
    add_part_options(c, with_format=False)


def cmd_batch(args) -> int:
    from ..io.batch import batch

    progress = sys.stderr.isatty() if args.progress is None else args.progress
    run = batch(args.catalog, [o.strip() for o in args.ops.split(",") if o.strip()], output=args.output,
                mode=args.mode, workers=args.workers, scheduler=args.scheduler, dask_local=args.dask_local,
                budget=args.budget, detail=args.detail, floats=args.round, flatten=args.flatten, stats=args.stats,
                retry_failed=args.retry_failed, progress=progress, fast=args.fast,
                memory_limit=int(args.memory_limit * (1 << 30)) if args.memory_limit else None)
    timings = open(args.timings, "a", encoding="utf-8") if args.timings else None
    try:
        for r in run:
            if timings is not None:
                timings.write(json.dumps({"key": r.key, "status": r.status, "seconds": round(r.seconds, 6),
                                          "worker": r.worker, "peak_rss_kib": r.peak_rss_kib}) + "\n")
                timings.flush()
    finally:
        if timings is not None:
            timings.close()
    print(run.summary())
    if run.failed:
        print(f"exactgrasp: {run.failed} part(s) failed: see the lines with \"status\": \"error\" or \"budget\" "
              f"in {args.output}", file=sys.stderr)
        return 1
    return 0


run = cmd_batch
