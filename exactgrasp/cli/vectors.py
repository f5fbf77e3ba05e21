"""``exactgrasp vectors``: exact test vectors for other implementations."""
from __future__ import annotations

NAME = "vectors"
HELP = "write exact test vectors (scenes with layout, depth, drop-off)"
EXAMPLE = """examples:
  exactgrasp vectors vectors/              # the bundled examples and 20 generated scenes (needs hypothesis)
  exactgrasp vectors vectors/ --seeds 0    # the bundled examples alone"""


def add_arguments(c) -> None:
    c.add_argument("out_dir", help="the folder to write into (created if needed)")
    c.add_argument("--seeds", type=int, default=20, metavar="N",
                   help="how many generated basket scenes (hypothesis seeds 0..N-1; default %(default)s; "
                        "they need hypothesis, the extra 'vectors')")


def cmd_vectors(args) -> int:
    from ..errors import InvalidSceneError
    from ..io.vectors import write_vectors

    if args.seeds < 0:
        raise InvalidSceneError(f"--seeds must be >= 0, got {args.seeds}", field="seeds")
    paths = write_vectors(args.out_dir, seeds=range(args.seeds))
    print(f"wrote {len(paths)} files to {args.out_dir}")
    return 0


run = cmd_vectors
