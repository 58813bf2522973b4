# SPDX-License-Identifier: Apache-2.0
"""python -m velbench.sweep SPEC.yaml [--scheduler tcp://HOST:PORT] [--out DIR] [--workers N] [--metric M]"""
import argparse
import sys

from .runner import EXIT_BAD_INPUT, EXIT_INTERRUPTED, sweep


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="velbench sweep", description="Run a parameter sweep on Dask distributed (docs/sweeps.md)."
    )
    parser.add_argument("spec", help="sweep spec file (YAML)")
    parser.add_argument("--scheduler", help="tcp://HOST:PORT of an existing Dask cluster (default: an embedded one)")
    parser.add_argument("--out", help="Parquet dataset directory (default: SPEC's name + .parquet, here)")
    parser.add_argument("--workers", type=int, help="embedded: worker processes (default: one per core); "
                        "with --scheduler: wait for this many workers")
    parser.add_argument("--metric", help="the metric of the summary and the plot (default: the spec's)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--flush-rows", type=int, default=100, metavar="N",
                        help="write a part file every N rows (default 100) or 5 s, whichever comes first")
    args = parser.parse_args(argv)
    from velbench import ConfigError

    try:
        code, summary = sweep(args.spec, out=args.out, scheduler=args.scheduler, workers=args.workers,
                              metric=args.metric, quiet=args.quiet, flush_rows=args.flush_rows)
    except ConfigError as error:
        print(f"velbench sweep: configuration error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (OSError, ValueError) as error:
        print(f"velbench sweep: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"sweep {args.spec} -> {summary['out']}")
    print("\n".join(summary["lines"]))
    if summary["plot"]:
        print(f"  plot        {summary['plot']}")
    if code == EXIT_INTERRUPTED:
        print(f"velbench sweep: interrupted; {summary['counts']['done']} rows written to {summary['out']}. "
              f"Run the same command again to resume: the points already written are skipped.", file=sys.stderr)
    return code


if __name__ == "__main__":
    sys.exit(main())
