"""``exactgrasp vectors``: exact test vectors for other implementations."""
from __future__ import annotations



NAME = "vectors"
HELP = "write exact test vectors (scenes with layout, depth, drop-off)"


def add_arguments(c) -> None:
    c.add_argument("out_dir")


def cmd_vectors(args) -> int:
    from ..io.vectors import write_vectors

    paths = write_vectors(args.out_dir)
    print(f"wrote {len(paths)} files to {args.out_dir}")
    return 0


run = cmd_vectors
