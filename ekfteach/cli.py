"""``python -m ekfteach``: the worked example and every figure, from the command line."""
import argparse
import sys

from .example import worked_example
from .report import render


def _example(args):
    ex = worked_example(seed=args.seed)
    sys.stdout.write(render(ex, args.format, args.decimals))
    return 0


def build_parser():
    parser = argparse.ArgumentParser(prog="python -m ekfteach", description=__doc__.split(":", 1)[1].strip())
    sub = parser.add_subparsers(dest="command", required=True)
    ex = sub.add_parser("example", help="print the handout's worked example, or a new one with --seed",
                        description="Print every quantity of the worked example (handout section 2).")
    ex.add_argument("--seed", type=int, default=None,
                    help="draw new control and measurement noise from R and Q (default: the reference case)")
    ex.add_argument("--format", choices=["text", "markdown", "latex", "json"], default="text")
    ex.add_argument("--decimals", type=int, default=4, help="decimals shown (text, markdown, latex); default 4")
    ex.set_defaults(run=_example)
    return parser


def main(argv=None):
    args = build_parser().parse_args(argv)
    return args.run(args)
