"""``exactgrasp vectors``: exact test vectors for other implementations."""
from __future__ import annotations

NAME = "vectors"
HELP = "write exact test vectors (scenes with layout, depth, drop-off)"
EXAMPLE = """examples:
  exactgrasp vectors vectors/              # the bundled examples and 20 generated scenes (needs hypothesis)
  exactgrasp vectors vectors/ --seeds 0    # the bundled examples alone
  exactgrasp vectors vectors/ --seeds 7:9 --no-examples   # generated scenes of seeds 7 and 8 only"""


def seed_range(text: str) -> range:
    """``N`` (seeds ``0..N-1``) or ``A:B`` (seeds ``A..B-1``), as a range; argparse reports a bad value."""
    import argparse

    try:
        if ":" in text:
            a, b = (int(x) for x in text.split(":"))
        else:
            a, b = 0, int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected N or A:B (integers), got {text!r}") from None
    if a < 0 or b < a:
        raise argparse.ArgumentTypeError(f"expected 0 <= A <= B, got {text!r}")
    return range(a, b)


def add_arguments(c) -> None:
    c.add_argument("out_dir", help="the folder to write (created if needed)")
    c.add_argument("--seeds", type=seed_range, default=range(20), metavar="N|A:B",
                   help="generated scenes: hypothesis seeds 0..N-1 (default 20), or A..B-1, beside the bundled "
                        "examples")
    c.add_argument("--no-examples", action="store_true", help="leave out the bundled examples")


def cmd_vectors(args) -> int:
    from ..io.vectors import write_vectors

    paths = write_vectors(args.out_dir, seeds=args.seeds, examples=not args.no_examples)
    print(f"wrote {len(paths)} files to {args.out_dir}")
    return 0


run = cmd_vectors
