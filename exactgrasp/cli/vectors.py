"""``exactgrasp vectors``: exact test vectors for other implementations."""
from __future__ import annotations

NAME = "vectors"
HELP = "write exact test vectors (scenes with layout, depth, drop-off)"
EXAMPLE = """examples:
  exactgrasp vectors vectors/              # the bundled examples and 20 generated scenes (needs hypothesis)
  exactgrasp vectors vectors/ --seeds 0    # the bundled examples alone"""


def add_arguments(c) -> None:
    c.add_argument("out_dir", help="the folder to write (created if needed)")
    c.add_argument("--seeds", type=int, default=20, metavar="N",
                   help="generated scenes: hypothesis seeds 0..N-1 (default 20), beside the bundled examples")
    c.add_argument("--no-examples", action="store_true", help="leave out the bundled examples")


def cmd_vectors(args) -> int:
    from ..errors import InvalidSceneError
    from ..io.vectors import write_vectors

    paths = write_vectors(args.out_dir, seeds=range(max(0, args.seeds)), examples=not args.no_examples)
    print(f"wrote {len(paths)} files to {args.out_dir}")
    return 0


run = cmd_vectors
